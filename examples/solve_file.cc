// Solves the mechanism file named on the command line and prints a short summary:
//
//   solve_file data/mechanisms/spherical-wrist.json
//
// Bad input goes to stderr with exit status 2, as with the `constraint` program.
#include <cstdio>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>  // fmt::join

#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/solve_mechanism.h"

int main(int argc, char** argv) {
  using namespace constraint;
  if (argc != 2) {
    fmt::print(stderr, "usage: solve_file MECHANISM.json\n");
    return 2;
  }
  const StatusOr<Problem> mechanism = ReadMechanismFile(argv[1]);
  if (!mechanism.ok()) {
    fmt::print(stderr, "solve_file: {}\n", mechanism.status().message());
    return 2;
  }
  for (const std::string& warning : mechanism->warnings) {
    fmt::print(stderr, "solve_file: warning: {}\n", warning);
  }
  // The settings the file asks for (its "options"), else the thesis's defaults.
  const StatusOr<SolveReport> report = SolveMechanism(*mechanism, mechanism->solver);
  if (!report.ok()) {
    fmt::print(stderr, "solve_file: {}\n", report.status().message());
    return 2;
  }

  const SolutionSet& set = report->solutions;
  fmt::print("{}: {}\n", argv[1], report->summary.BriefReport());
  fmt::print("variables: {}\n", fmt::join(report->variables, ", "));
  if (set.dimension < 0) {
    fmt::print("no solution{}\n", report->summary.complete() ? "" : " in the searched part");
  } else if (set.dimension > 0) {
    fmt::print("a solution set of estimated dimension {}: {} boxes in {} clusters\n",
               set.dimension, set.boxes.size(), set.clusters);
  } else {
    fmt::print("{} isolated solutions, {} certified\n", set.solutions.size(), set.certified());
    for (const Solution& s : set.solutions) {
      fmt::print("  [{:9.5f}]  {}  residual {:.1e}\n", fmt::join(s.values, " "),
                 s.certified ? "certified" : "unproven ", s.residual);
    }
  }
  return 0;
}
