// The LP pruner's statistics beside the thesis's LP column: Table 4.1 (the spherical
// wrist) and Table 4.5 (the 6R with 16 solutions). Usage: lp_thesis_tables [FILE…]
// (defaults to the two mechanisms of those tables).
#include <cstdio>
#include <string>
#include <vector>

#include "constraint/formulate/dh_closure.h"
#include "constraint/io/mechanism_file.h"
#include "constraint/lp/lp_pruner.h"
#include "constraint/solve/branch_and_prune.h"

int main(int argc, char** argv) {
  using namespace constraint;
  std::vector<std::string> files(argv + 1, argv + argc);
  if (files.empty()) {
    files = {std::string(CONSTRAINT_DATA_DIR) + "/mechanisms/spherical-wrist.json",
             std::string(CONSTRAINT_DATA_DIR) + "/mechanisms/6r-16-solutions.json"};
  }
  std::printf("thesis LP column: spherical-wrist 20 processed, 2 solution boxes, 0.004 s (Table 4.1);\n"
              "                  6r-16-solutions 8644 processed, 16 solution boxes, 15 s (Table 4.5)\n");
  const LpPruner lp;
  for (const std::string& path : files) {
    StatusOr<MechanismFile> file = ReadMechanismFile(path);
    if (!file.ok()) {
      std::fprintf(stderr, "%s\n", file.status().message().c_str());
      return 1;
    }
    const EquationSystem system = BuildDhSystem(file->chain, file->formulation);
    const SearchResult result = Solve(system, file->solver, &lp);
    std::printf("%s: %s\n%s\n", file->name.c_str(), result.summary.BriefReport().c_str(),
                result.summary.FullReport().c_str());
  }
  return 0;
}
