// Planted-root property check at scale: generates DH chains posed at known joint values
// (tests/cases/planted_roots.h), solves each with the library's pipeline and reports,
// per family, how many planted roots were found and certified, found unproven, found
// only inside a solution box, or missed, with a mechanism file for every failure.
//
//   planted_roots [--cases N] [--seed S] [--max-boxes N] [--family NAME]... [--verbose]
//
// --cases is the total, shared evenly by the selected families (default 900, all
// families); --family keeps the families whose name contains NAME. Exit status 1 if any
// case fails: a root missed (or not certified where it must be), a search stopped at the
// box limit, a pipeline error, or a certified solution whose 4×4 closure residual is
// above 1e-8 relative to the lengths. Status 2 on a bad argument.
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cases/planted_roots.h"

namespace {

using namespace constraint::planted;

struct Tally {
  int cases = 0, certified = 0, unproven = 0, in_box = 0, missed = 0, capped = 0, errors = 0;
  int failed = 0, spurious = 0, weakened = 0;
  double seconds = 0, slowest = 0;
};

int Usage(const std::string& why) {
  fmt::print(stderr,
             "planted_roots: {}\nusage: planted_roots [--cases N] [--seed S] [--max-boxes N] "
             "[--family NAME]... [--verbose]\n",
             why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  int cases = 900;
  std::uint64_t seed = 1;
  std::int64_t max_boxes = kDefaultMaxBoxes;
  bool verbose = false;
  std::vector<std::string> wanted;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--cases" && has_value) {
      cases = std::atoi(argv[++i]);
    } else if (a == "--seed" && has_value) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--max-boxes" && has_value) {
      max_boxes = std::atoll(argv[++i]);
    } else if (a == "--family" && has_value) {
      wanted.push_back(argv[++i]);
    } else if (a == "--verbose") {
      verbose = true;
    } else {
      return Usage("unknown or incomplete argument '" + a + "'");
    }
  }
  if (cases <= 0) return Usage("--cases must be a positive number");
  if (max_boxes <= 0) return Usage("--max-boxes must be positive (every search is capped)");

  std::vector<Family> families;
  for (const Family& f : Families()) {
    bool keep = wanted.empty();
    for (const std::string& w : wanted) keep = keep || std::string(f.name).find(w) != std::string::npos;
    if (keep) families.push_back(f);
  }
  if (families.empty()) return Usage("no family matches --family");

  fmt::print("planted_roots: {} cases, seed {}, max_boxes {}\n\n", cases, seed, max_boxes);
  std::map<std::string, Tally> tallies;
  std::vector<std::string> failures;
  const int per_family = (cases + static_cast<int>(families.size()) - 1) / static_cast<int>(families.size());
  for (const Family& family : families) {
    Tally& t = tallies[family.name];
    for (int index = 0; index < per_family; ++index) {
      const PlantedCase c = MakeCase(family, seed, index);
      const CaseResult r = CheckPlantedCase(c, max_boxes);
      ++t.cases;
      t.seconds += r.seconds;
      t.slowest = std::max(t.slowest, r.seconds);
      t.weakened += r.expect != c.expect;
      switch (r.outcome) {
        case Outcome::kCertified: ++t.certified; break;
        case Outcome::kUnproven: ++t.unproven; break;
        case Outcome::kInBox: ++t.in_box; break;
        case Outcome::kMissed: ++t.missed; break;
        case Outcome::kCapped: ++t.capped; break;
        case Outcome::kError: ++t.errors; break;
      }
      t.spurious += r.spurious > 0;
      if (verbose) {
        fmt::print("{:<40} {:<17} {}{:.2f} s{}\n", c.label, OutcomeName(r.outcome),
                   r.passed ? "" : "FAIL ", r.seconds, c.note.empty() ? "" : "  (" + c.note + ")");
      }
      if (!r.passed) {
        ++t.failed;
        failures.push_back(fmt::format("FAIL {} [{}{}{}]: {}\n  expected: {}{}\n  {}\n", c.label,
                                       OutcomeName(r.outcome), r.spurious ? ", spurious" : "",
                                       c.note.empty() ? "" : "; " + c.note, r.reason,
                                       ExpectName(r.expect),
                                       r.expect != c.expect ? " (singular Jacobian at the root)" : "",
                                       MechanismJson(c, max_boxes)));
      }
    }
  }

  for (const std::string& f : failures) fmt::print("{}\n", f);
  fmt::print("| family | cases | found+certified | found, unproven | in box only | MISSED | "
             "capped | errors | spurious | failed | singular at root | time [s] | slowest [s] |\n");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  Tally all;
  for (const Family& family : families) {
    const Tally& t = tallies[family.name];
    fmt::print("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1f} | {:.2f} |\n",
               family.name, t.cases, t.certified, t.unproven, t.in_box, t.missed, t.capped,
               t.errors, t.spurious, t.failed, t.weakened, t.seconds, t.slowest);
    all.cases += t.cases, all.certified += t.certified, all.unproven += t.unproven;
    all.in_box += t.in_box, all.missed += t.missed, all.capped += t.capped, all.errors += t.errors;
    all.spurious += t.spurious, all.failed += t.failed, all.weakened += t.weakened;
    all.seconds += t.seconds, all.slowest = std::max(all.slowest, t.slowest);
  }
  fmt::print("| all | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1f} | {:.2f} |\n", all.cases,
             all.certified, all.unproven, all.in_box, all.missed, all.capped, all.errors,
             all.spurious, all.failed, all.weakened, all.seconds, all.slowest);
  return all.failed > 0 ? 1 : 0;
}
