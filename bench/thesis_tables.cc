// Reproduces the thesis's tables: solves each mechanism of data/mechanisms single-
// threaded and prints our statistics beside the published ones, as markdown.
//
//   thesis_tables [--repeat N] [--max-boxes N] [NAME-SUBSTRING...]
//
// Box counts compare across machines; times only side by side on one machine (the
// thesis ran 8 threads on a 4.2 GHz i7). Time is the search (Algorithm 3.1 with the
// Miranda/Newton verification of solution boxes, as in the thesis); "total" adds the
// clustering, Newton refinement and interval certification of the solutions.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "constraint/io/mechanism_file.h"
#include "constraint/solve_mechanism.h"

namespace {

using namespace constraint;

struct Row {
  std::string variant;
  std::int64_t processed, reductions, bisected, empty, solution_boxes, verified;
  std::string solutions;
  double time_ms;
  double total_ms;
};

std::string Cell(const nlohmann::json& stats, const char* key) {
  if (!stats.contains(key)) return "–";
  const auto& v = stats[key];
  if (v.is_number_float()) return fmt::format("{:g}", v.get<double>() * 1000);
  return fmt::format("{}", v.get<std::int64_t>());
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5;
  std::int64_t max_boxes = 0;
  std::vector<std::string> filters;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--max-boxes" && i + 1 < argc) {
      max_boxes = std::atoll(argv[++i]);
    } else if (a == "--help" || a == "-h") {
      fmt::print("usage: thesis_tables [--repeat N] [--max-boxes N] [NAME-SUBSTRING...]\n");
      return 0;
    } else {
      filters.push_back(a);
    }
  }
  const std::string data = CONSTRAINT_DATA_DIR;
  nlohmann::json thesis;
  if (std::ifstream in(data + "/thesis-statistics.json"); in) thesis = nlohmann::json::parse(in)["cases"];

  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(data + "/mechanisms")) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());

  fmt::print("| case | variant | processed | reductions | bisected | empty | solution boxes | "
             "verified | solutions (certified) | time [ms] | total [ms] |\n");
  fmt::print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& path : files) {
    const std::string name = path.stem().string();
    if (!filters.empty() && std::none_of(filters.begin(), filters.end(), [&](const std::string& f) {
          return name.find(f) != std::string::npos;
        })) {
      continue;
    }
    StatusOr<MechanismFile> file = ReadMechanismFile(path.string());
    if (!file.ok()) {
      fmt::print(stderr, "{}\n", file.status().message());
      continue;
    }
    for (bool redundant : {false, true}) {
      MechanismFile m = file.value();
      m.formulation.redundant_equation = redundant;
      SolverOptions options = m.solver;
      if (max_boxes > 0) options.max_boxes = max_boxes;
      Row row{};
      row.variant = redundant ? "ours, + ε equation" : "ours, basic";
      row.time_ms = row.total_ms = 1e300;
      for (int r = 0; r < repeat; ++r) {
        const auto start = std::chrono::steady_clock::now();
        StatusOr<SolveReport> report = SolveMechanism(m, options);
        const double total =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (!report.ok()) {
          fmt::print(stderr, "{}\n", report.status().message());
          break;
        }
        const SolverSummary& s = report->summary;
        row.processed = s.processed_boxes;
        row.reductions = s.box_reductions;
        row.bisected = s.bisections;
        row.empty = s.empty_boxes;
        row.solution_boxes = s.solution_boxes;
        row.verified = s.verified_boxes;
        const SolutionSet& set = report->solutions;
        row.solutions = set.dimension > 0
                            ? fmt::format("dim {} ({} clusters)", set.dimension, set.clusters)
                            : fmt::format("{} ({})", set.solutions.size(), set.certified());
        if (!s.complete()) row.solutions += " incomplete";
        row.time_ms = std::min(row.time_ms, 1000 * s.time_s);
        row.total_ms = std::min(row.total_ms, total);
      }
      fmt::print("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.3f} | {:.3f} |\n", name,
                 row.variant, row.processed, row.reductions, row.bisected, row.empty,
                 row.solution_boxes, row.verified, row.solutions, row.time_ms, row.total_ms);
    }
    if (thesis.contains(name)) {
      for (const char* key : {"trapezoid", "trapezoid_redundant_equation"}) {
        if (!thesis[name].contains(key)) continue;
        const auto& t = thesis[name][key];
        fmt::print("| {} | thesis{} | {} | {} | {} | {} | {} | {} | | {} (8 threads) | |\n", name,
                   std::string(key) == "trapezoid" ? ", basic" : ", + ε equation", Cell(t, "processed"),
                   Cell(t, "reductions"), Cell(t, "bisected"), Cell(t, "empty"),
                   Cell(t, "solution_boxes"), Cell(t, "verified"), Cell(t, "time_s"));
      }
    }
  }
  return 0;
}
