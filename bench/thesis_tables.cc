// Reproduces the thesis's tables: solves each mechanism of data/mechanisms and prints
// our statistics beside the published ones, as markdown.
//
//   thesis_tables [--repeat N] [--threads N] [--hybrid] [--lp] [--lp-threads N] [--lp-only]
//                 [--cyclic] [--elimination] [--max-boxes N] [NAME...]
//
// Variants per case: the trapezoid method with the basic six equations per loop and
// with the redundant ε equation (§5.1), the default (the planner's choice) on one
// thread, and both on --threads workers (2 unless given; the default's row gives its
// whole solve's speed-up, and the planner's share of the total: its race but the
// winner's search and formulation, and the whole solve beside the same with the
// planner's choice given); with --hybrid, the trapezoid method followed by the LP pruner on its solution
// boxes (§4.2.2; slow on motion sets, whose solution boxes number in the thousands);
// with --lp, the LP method alone (slow: the thesis's LP
// column takes 4–65 s per case, C5R 1237 s), on --lp-threads workers (1 unless given),
// and with --lp-only without the trapezoid variants; with --cyclic, the cyclic permutations of §5.2 (of the
// variables, and of all factors). The assemblies of data/assemblies are solved too (the
// 3-RPS platform without its plain variants, which take hours); with
// --elimination, the thesis's hand-chosen eliminations in two phases (Tables 6.1–6.2;
// the row adds both phases' boxes).
//
// Box counts compare across machines; times only side by side on one machine (the
// thesis ran 8 threads on a 4-core 4.2 GHz i7). "search" is Algorithm 3.1 with the
// verification of solution boxes, the quantity of the thesis tables; "total" adds
// the formulation, clustering, refinement and interval certification.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "constraint/io/mechanism_file.h"
#include "constraint/lp/lp_pruner.h"
#include "constraint/search/pruner_registry.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace {

using namespace constraint;

struct Variant {
  std::string label;
  bool redundant = true;
  int threads = 1;
  const Pruner* pruner = nullptr;
  const Pruner* filter = nullptr;
  CyclicPermutations cyclic = CyclicPermutations::kNone;
  bool eliminate = false;  // the hand-chosen elimination of kElimination, if the case has one
  std::string strategy = "plain";  // "auto": the planner's choice (the library's default)
};

// The thesis's hand-chosen eliminations (Tables 6.1, 6.2), until a planner chooses.
const std::map<std::string, std::vector<std::string>> kElimination = {
    {"6r-16-solutions", {"theta1", "theta6"}},
    {"6r-bad-eg0", {"theta4", "theta5", "theta6"}}};

// Cases whose plain search takes hours (thesis Table 6.8: 5 h): only the planner's and
// the hand-chosen eliminations run.
bool PlainTooSlow(const std::string& name) { return name == "3-rps"; }

// The thesis's entry for a data file (the 3-RPS file is named for the robot).
const nlohmann::json* ThesisEntry(const nlohmann::json& thesis, const std::string& name) {
  for (const std::string& key : {name, name + "-parallel"}) {
    if (thesis.contains(key)) return &thesis[key];
  }
  return nullptr;
}

std::string Cell(const nlohmann::json& stats, const char* key) {
  if (!stats.contains(key)) return "–";
  const auto& v = stats[key];
  if (std::string(key) == "time_s") return fmt::format("{:g}", v.get<double>() * 1000);  // in ms
  return fmt::format("{}", v.get<std::int64_t>());
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  int threads = 2;
  bool with_lp = false;
  bool with_hybrid = false;
  bool lp_only = false;
  int lp_threads = 1;
  bool with_cyclic = false;
  bool with_elimination = false;
  std::int64_t max_boxes = 0;
  std::vector<std::string> filters;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--max-boxes" && i + 1 < argc) {
      max_boxes = std::atoll(argv[++i]);
    } else if (a == "--lp") {
      with_lp = true;
    } else if (a == "--lp-threads" && i + 1 < argc) {
      lp_threads = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--lp-only") {
      lp_only = true;
    } else if (a == "--hybrid") {
      with_hybrid = true;
    } else if (a == "--cyclic") {
      with_cyclic = true;
    } else if (a == "--elimination") {
      with_elimination = true;
    } else if (a == "--help" || a == "-h") {
      fmt::print("usage: thesis_tables [--repeat N] [--threads N] [--hybrid] [--lp] "
                 "[--lp-threads N] [--lp-only] [--cyclic] [--elimination] [--max-boxes N] "
                 "[NAME-SUBSTRING...]\n");
      return 0;
    } else {
      filters.push_back(a);
    }
  }
  const std::string data = CONSTRAINT_DATA_DIR;
  nlohmann::json thesis;
  if (std::ifstream in(data + "/thesis-statistics.json"); in) thesis = nlohmann::json::parse(in)["cases"];

  PrunerRegistry registry;
  RegisterBuiltinPruners(&registry);
  RegisterLpPruner(&registry);
  std::unique_ptr<Pruner> lp;
  if (StatusOr<std::unique_ptr<Pruner>> made = registry.Create("lp"); made.ok()) {
    lp = std::move(made).value();
  } else {
    fmt::print(stderr, "note: {}; LP variants skipped\n", made.status().message());
  }
  std::vector<Variant> variants = {{"trapezoid, basic", false},
                                   {"trapezoid, + ε eq.", true}};
  {
    Variant planner{"default: planner", true};
    planner.strategy = "auto";
    variants.push_back(planner);
  }
  if (threads > 1) {
    variants.push_back({fmt::format("trapezoid, + ε eq., {} threads", threads), true, threads});
    Variant planner{fmt::format("default: planner, {} threads", threads), true, threads};
    planner.strategy = "auto";
    variants.push_back(planner);
  }
  if (lp_only) variants.clear();
  const std::string on_lp_threads = lp_threads > 1 ? fmt::format(", {} threads", lp_threads) : "";
  if (lp && with_hybrid) {
    variants.push_back({"hybrid: trapezoid + LP filter" + on_lp_threads, true, lp_threads, nullptr,
                        lp.get()});
  }
  if (lp && with_lp) variants.push_back({"LP" + on_lp_threads, true, lp_threads, lp.get()});
  if (with_cyclic) {
    variants.push_back({"+ cyclic perm. (variables)", true, 1, nullptr, nullptr,
                        CyclicPermutations::kVariables});
    variants.push_back({"+ cyclic perm. (all)", true, 1, nullptr, nullptr, CyclicPermutations::kAll});
  }
  if (with_elimination) {
    variants.push_back({"elimination (thesis's choice), two phases", true, 1, nullptr, nullptr,
                        CyclicPermutations::kNone, true});
  }

  std::vector<std::filesystem::path> files;
  for (const char* dir : {"/mechanisms", "/assemblies"}) {
    for (const auto& e : std::filesystem::directory_iterator(data + dir)) {
      if (e.path().extension() == ".json") files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());

  fmt::print("| case | variant | processed | reductions | bisected | empty | solution boxes | "
             "verified | solutions (certified) | search [ms] | total [ms] | boxes/s/thread | "
             "ns/reduction |\n");
  fmt::print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& path : files) {
    const std::string name = path.stem().string();
    double default_total = 0.0;  // the default's whole solve on one thread, for the speed-up
    const bool named = std::any_of(filters.begin(), filters.end(), [&](const std::string& f) {
      return name.find(f) != std::string::npos;
    });
    if (!filters.empty() && !named) continue;
    StatusOr<Problem> file = ReadMechanismFile(path.string());
    if (!file.ok()) {
      fmt::print(stderr, "{}\n", file.status().message());
      continue;
    }
    for (const Variant& v : variants) {
      if (v.eliminate && !kElimination.count(name)) continue;
      if (PlainTooSlow(name) && v.strategy == "plain" && !v.eliminate) continue;
      Problem m = file.value();
      m.strategy = v.strategy;
      if (v.eliminate) m.eliminate = kElimination.at(name);
      m.formulation.redundant_equation = v.redundant;
      m.formulation.cyclic_permutations = v.cyclic;
      m.assembly_formulation.redundant_equation = v.redundant;
      m.assembly_formulation.cyclic_permutations = v.cyclic;
      SolverOptions options = m.solver;
      options.threads = v.threads;
      if (max_boxes > 0) options.max_boxes = max_boxes;
      double best_search = 1e300, best_total = 1e300;
      std::optional<SolveReport> last;
      // The planner's cost beside the same solve with its choice given (the eliminated
      // variables, or the plain system), run after each of its own: what choosing
      // costs, formulating the chosen reduction being part of both. A loop's pairs at
      // once cannot be given.
      std::optional<Problem> given;
      double best_given = 1e300;
      std::int64_t given_boxes = 0;
      for (int r = 0; r < repeat; ++r) {
        const auto start = std::chrono::steady_clock::now();
        StatusOr<SolveReport> report = SolveMechanism(m, options, {v.pruner, v.filter});
        const double total =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!report.ok()) {
          fmt::print(stderr, "{}\n", report.status().message());
          break;
        }
        if (v.strategy == "auto" && r == 0 && (!report->two_phase() || !report->eliminated.empty())) {
          given = m;
          given->strategy = "plain";
          if (report->two_phase()) given->eliminate = report->eliminated;
        }
        if (given) {
          const auto given_start = std::chrono::steady_clock::now();
          StatusOr<SolveReport> plain = SolveMechanism(*given, options, {v.pruner, v.filter});
          const double given_total =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - given_start).count();
          if (plain.ok()) {
            best_given = std::min(best_given, given_total);
            given_boxes = plain->summary.processed_boxes + plain->reduced_summary.processed_boxes;
          }
        }
        double search = report->summary.time_s;
        if (v.filter) search += report->filter_summary.time_s;
        if (report->two_phase()) search += report->reduced_summary.time_s;  // both phases
        best_search = std::min(best_search, search);
        best_total = std::min(best_total, total);
        last = std::move(report).value();
        if (v.pruner && search > 5.0) break;  // a slow LP-only run: once is enough
      }
      if (!last) continue;
      // With a filter, the boxes are the filter's and the counts the sum of both passes.
      SolverSummary s = last->summary;
      if (v.filter) {
        const SolverSummary& f = last->filter_summary;
        s.processed_boxes += f.processed_boxes;
        s.box_reductions += f.box_reductions;
        s.bisections += f.bisections;
        s.empty_boxes += f.empty_boxes;
        s.solution_boxes = f.solution_boxes;
        s.verified_boxes = f.verified_boxes;
      }
      if (last->two_phase()) {  // both phases, as the thesis's Tables 6.1–6.2 add them
        const SolverSummary& p = last->reduced_summary;
        s.processed_boxes += p.processed_boxes;
        s.box_reductions += p.box_reductions;
        s.bisections += p.bisections;
        s.empty_boxes += p.empty_boxes;
      }
      const SolutionSet& set = last->solutions;
      std::string solutions = set.dimension > 0
                                  ? fmt::format("dim {} ({} clusters)", set.dimension, set.clusters)
                                  : fmt::format("{} ({})", set.solutions.size(), set.certified());
      if (!last->summary.complete()) solutions += ", incomplete";
      const double main_time = last->summary.time_s;
      std::string label = v.label;
      if (v.strategy == "auto") {
        label += !last->two_phase()
                     ? " (plain"
                     : fmt::format(" ({}; phase 1 {} + phase 2 {} boxes",
                                   last->eliminated.empty()
                                       ? std::string("pairs from cyclic permutations")
                                       : fmt::format("eliminates {}", fmt::join(last->eliminated, ", ")),
                                   last->reduced_summary.processed_boxes,
                                   last->summary.processed_boxes);
        // The planner's own cost: its race but for the winner's search and formulation,
        // which the solve would run anyway (phase 1, or the plain search; the loops'
        // reductions).
        const double winner = (last->two_phase() ? last->reduced_summary.time_s : last->summary.time_s) +
                              last->planner_formulation_time_s;
        label += fmt::format("; race {} boxes, {:.2f} ms; planner {:.0f} % of the total", last->planner_boxes,
                             1000 * last->planner_time_s,
                             100 * std::max(0.0, last->planner_time_s - winner) / best_total);
        if (best_given < 1e300) {
          // The same boxes, or the given plan is not the planner's choice.
          const std::int64_t boxes = last->summary.processed_boxes + last->reduced_summary.processed_boxes;
          label += fmt::format(", {:.0f} % beside its choice given ({:.2f} ms{})",
                               100 * (best_total - best_given) / best_total, 1000 * best_given,
                               given_boxes == boxes ? "" : fmt::format(", {} boxes", given_boxes));
        }
        if (v.threads == 1) default_total = best_total;
        if (v.threads > 1 && default_total > 0) {
          label += fmt::format("; whole solve {:.2f}x one thread's", default_total / best_total);
        }
        label += ")";
      }
      fmt::print("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.2f} | {:.2f} | {:.3g} | {:.0f} |\n",
                 name, label, s.processed_boxes, s.box_reductions, s.bisections, s.empty_boxes,
                 s.solution_boxes, s.verified_boxes, solutions, 1000 * best_search,
                 1000 * best_total,
                 last->summary.processed_boxes / main_time / v.threads,
                 1e9 * main_time * v.threads / std::max<std::int64_t>(1, last->summary.box_reductions));
      std::fflush(stdout);  // rows appear as they are measured
    }
    if (const nlohmann::json* entry = ThesisEntry(thesis, name)) {
      const auto& t = *entry;
      for (const auto& [key, label] : {std::pair{"trapezoid", "thesis: trapezoid, basic"},
                                       std::pair{"trapezoid_redundant_equation", "thesis: + ε eq."},
                                       std::pair{"trapezoid_cyclic_variables", "thesis: cyclic perm. (variables)"},
                                       std::pair{"trapezoid_cyclic_all", "thesis: cyclic perm. (all)"},
                                       std::pair{"trapezoid_elimination_t1_t6", "thesis: elimination t1, t6"},
                                       std::pair{"lp", "thesis: LP"}}) {
        if (!t.contains(key)) continue;
        const auto& st = t[key];
        fmt::print("| {} | {} | {} | {} | {} | {} | {} | {} | | {} (8 threads) | | | |\n", name, label,
                   Cell(st, "processed"), Cell(st, "reductions"), Cell(st, "bisected"),
                   Cell(st, "empty"), Cell(st, "solution_boxes"), Cell(st, "verified"),
                   Cell(st, "time_s"));
      }
      for (const char* key : {"trapezoid_elimination_wrist_two_phase", "trapezoid_elimination_two_phase"}) {
        if (!t.contains(key)) continue;
        const auto& p1 = t[key]["phase1"];
        const auto& p2 = t[key]["phase2"];
        fmt::print("| {} | thesis: elimination, two phases ({} + {} boxes) | {} | | | | {} | {} | | {:g} + {:g} (8 threads) | | | |\n",
                   name, Cell(p1, "processed"), Cell(p2, "processed"),
                   p1["processed"].get<std::int64_t>() + p2["processed"].get<std::int64_t>(),
                   Cell(p2, "solution_boxes"), Cell(p2, "verified"),
                   1000 * p1["time_s"].get<double>(), 1000 * p2["time_s"].get<double>());
      }
      if (t.contains("hybrid_time_s")) {
        fmt::print("| {} | thesis: hybrid | | | | | {} | | | {:g} (8 threads) | | | |\n", name,
                   Cell(t, "hybrid_solution_boxes"), 1000 * t["hybrid_time_s"].get<double>());
      }
    }
  }
  return 0;
}
