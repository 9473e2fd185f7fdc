#include "constraint/analyze/solution_set.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "constraint/formulate/dh_closure.h"
#include "constraint/search/branch_and_prune.h"
#include "test_support.h"

namespace constraint {
namespace {

// A cluster whose refined points have a rank-deficient Jacobian (a singular root, or a
// piece of a curve) must not hide the regular roots of the same system: each component
// is judged by its own dimension. The spherical wrist's two regular solutions are
// searched for real; beside them sits a cluster of nine touching boxes whose refined
// points claim rank 1, more boxes than the real solutions have, so that the median rank
// over all boxes is 1.
TEST(SolutionSetTest, ARankDeficientClusterDoesNotHideRegularRoots) {
  const Problem file = testing::LoadMechanism("spherical-wrist");
  const EquationSystem system = BuildDhSystem(file.chain);
  SearchResult search = Solve(system, SolverOptions{});
  ASSERT_TRUE(search.summary.complete());
  const size_t real_boxes = search.solution_boxes.size();
  ASSERT_LE(real_boxes, 8u);
  for (int k = 0; k < 9; ++k) {
    SolutionBox b;
    b.box.lo = {0.5 + 1e-5 * k, 0.5, 0.5};
    b.box.hi = {0.5 + 1e-5 * (k + 1), 0.50001, 0.50001};
    b.refined = true;
    b.refined_point = {0.5 + 1e-5 * (k + 0.5), 0.500005, 0.500005};
    b.jacobian_rank = 1;
    search.solution_boxes.push_back(b);
  }
  const SolutionSet set = AnalyzeSolutions(system, search);
  EXPECT_GT(set.dimension, 0);  // the majority of the refined boxes says so
  int curve_components = 0;
  for (const Component& c : set.components) curve_components += c.dimension > 0;
  EXPECT_EQ(curve_components, 1);
  // The two regular solutions (t1, t2, t3) and (t1 + π, −t2, t3 + π) of the file.
  ASSERT_EQ(set.solutions.size(), 2u);
  EXPECT_EQ(set.certified(), 2);
  const double kPi = std::numbers::pi;
  for (const Solution& s : set.solutions) {
    const bool first = std::abs(std::remainder(s.values[0] - 0.7, 2 * kPi)) < 1e-9;
    const bool second = std::abs(std::remainder(s.values[0] - 0.7 - kPi, 2 * kPi)) < 1e-9;
    EXPECT_TRUE(first || second) << s.values[0];
  }
}

}  // namespace
}  // namespace constraint
