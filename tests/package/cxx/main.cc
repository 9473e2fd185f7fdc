// Solves a mechanism file through the installed umbrella header, with the LP plugin as
// the filter when it has Clp; expects SOLUTIONS certified solutions.
// Usage: cxx_consumer MECHANISM.json SOLUTIONS
#include <cstdio>
#include <cstdlib>

#include "constraint/constraint.h"
#include "constraint/asmt/asmt_file.h"
#include "constraint/lp/lp_pruner.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: cxx_consumer MECHANISM.json SOLUTIONS\n");
    return 2;
  }
  const int expected = std::atoi(argv[2]);
  const constraint::StatusOr<constraint::Problem> file = constraint::ReadMechanismFile(argv[1]);
  if (!file.ok()) {
    std::fprintf(stderr, "%s\n", file.status().message().c_str());
    return 1;
  }
  constraint::PrunerRegistry registry;
  constraint::RegisterBuiltinPruners(&registry);
  constraint::RegisterLpPruner(&registry);
  if (registry.available("lp") != constraint::LpPrunerAvailable()) {
    std::fprintf(stderr, "the registry and the LP plugin disagree\n");
    return 1;
  }
  constraint::SolveStrategy strategy;
  const constraint::LpPruner lp;
  if (constraint::LpPrunerAvailable()) strategy.filter = &lp;
  const constraint::StatusOr<constraint::SolveReport> report =
      constraint::SolveMechanism(file.value(), file.value().solver, strategy);
  if (!report.ok()) {
    std::fprintf(stderr, "%s\n", report.status().message().c_str());
    return 1;
  }
  const auto& solutions = report.value().solutions;
  const int found = static_cast<int>(solutions.solutions.size());
  std::printf("%d solutions, %d certified\n", found, solutions.certified());
  return found == expected && solutions.certified() == expected ? 0 : 1;
}
