// Inverse kinematics of a 6R arm: build the chain in code, pose it at known joint
// angles, then ask the solver for every joint configuration that reaches that pose.
// Exits with status 1 if the known angles are not among the solutions found.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>  // fmt::join

#include "constraint/analyze/solution_set.h"
#include "constraint/system/angle_chart.h"
#include "constraint/formulate/dh_closure.h"
#include "constraint/model/dh_chain.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/search/solver_options.h"

int main() {
  using namespace constraint;
  constexpr double kHalfPi = std::numbers::pi / 2;

  // The DH parameters (d, alpha, a) of the 6R loop of the thesis's Table 4.4.
  DhChain chain;
  chain.links = {DhLink::Revolute(0.0, kHalfPi, 0.3), DhLink::Revolute(0.0, 0.017, 1.0),
                 DhLink::Revolute(0.2, kHalfPi, 0.0), DhLink::Revolute(0.0, 0.017, 1.5),
                 DhLink::Revolute(0.0, kHalfPi, 0.0), DhLink::Revolute(0.0, 0.017, 0.0)};
  const std::vector<double> known = {0.4, -1.1, 2.0, 0.7, -0.3, 1.3};
  chain.target = ForwardKinematics(chain, known);

  const EquationSystem system = BuildDhSystem(chain);
  SolverOptions options;  // sigma = 1e-4, rho = 0.5: the thesis's settings.
  const SearchResult search = Solve(system, options);
  if (!search.summary.complete()) {
    fmt::print(stderr, "inverse_kinematics: {}\n", search.summary.BriefReport());
    return 1;
  }

  AnalysisOptions analysis;
  analysis.closure_residual = [&](std::span<const double> values) {
    return ClosureResidual(chain, values);
  };
  const SolutionSet set = AnalyzeSolutions(system, search, analysis);

  fmt::print("{}\n", search.summary.BriefReport());
  fmt::print("{} solutions ({} certified), angles in radians:\n", set.solutions.size(),
             set.certified());
  bool found = false;
  for (size_t i = 0; i < set.solutions.size(); ++i) {
    const Solution& s = set.solutions[i];
    double distance = 0.0;  // Largest joint difference to the known angles, modulo 2π.
    for (size_t j = 0; j < known.size(); ++j) {
      distance = std::max(distance, std::abs(WrapAngle(s.values[j] - known[j])));
    }
    const bool is_known = distance < 1e-6;
    found = found || is_known;
    fmt::print("{:>3}  {:<9}  [{:9.5f}]  closure residual {:.1e}{}\n", i + 1,
               s.certified ? "certified" : "unproven", fmt::join(s.values, " "),
               ClosureResidual(chain, s.values), is_known ? "  <- the known angles" : "");
  }
  if (!found) {
    fmt::print(stderr, "inverse_kinematics: the known angles [{}] are not among the solutions\n",
               fmt::join(known, ", "));
    return 1;
  }
  fmt::print("The known angles are among the solutions.\n");
  return 0;
}
