// The thesis's hybrid strategy (§4.2.2): the LP pruner on the trapezoid method's
// solution boxes only.
#include <gtest/gtest.h>

#include "constraint/lp/lp_pruner.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "test_support.h"

namespace constraint {
namespace {

TEST(HybridTest, ClustersOfBadEg0CollapseToItsEightSolutions) {
  if (!LpPrunerAvailable()) GTEST_SKIP() << "built without CoinOR Clp";
  // The plain system: the planner's wrist elimination leaves 8 clusters already.
  Problem m = testing::LoadMechanism("6r-bad-eg0");
  m.strategy = "plain";
  const LpPruner lp;
  const StatusOr<SolveReport> plain = SolveMechanism(m, m.solver);
  const StatusOr<SolveReport> hybrid = SolveMechanism(m, m.solver, {nullptr, &lp});
  ASSERT_TRUE(plain.ok() && hybrid.ok());
  EXPECT_GT(plain->solutions.clusters, 8);  // the trapezoid method alone clusters (thesis: 656 boxes)
  EXPECT_EQ(hybrid->solutions.clusters, 8);
  EXPECT_EQ(hybrid->solutions.unresolved_clusters, 0);
  EXPECT_EQ(hybrid->solutions.solutions.size(), 8u);
  EXPECT_EQ(hybrid->solutions.certified(), 8);
  EXPECT_LE(hybrid->filter_summary.solution_boxes, 16);
  EXPECT_TRUE(hybrid->filter_summary.complete());
}

}  // namespace
}  // namespace constraint
