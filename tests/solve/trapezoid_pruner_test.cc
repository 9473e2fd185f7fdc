#include "constraint/search/trapezoid_pruner.h"

#include <random>

#include <gtest/gtest.h>

#include "constraint/search/branch_and_prune.h"
#include "solve/pruner_test_helpers.h"
#include "solve/random_systems.h"

namespace constraint {
namespace {

TEST(TrapezoidPrunerTest, ClipKeepsOnlyTheTrapezoidsZeroCrossing) {
  // f from 1..2 at x = 0 to −3..−1 at x = 1: zero is crossed for x in [1/4, 2/3].
  double lo = 0, hi = 1;
  ASSERT_TRUE(ClipTrapezoid({1, 2, -3, -1}, 0.0, &lo, &hi));
  EXPECT_NEAR(lo, 0.25, 1e-15);
  EXPECT_NEAR(hi, 2.0 / 3.0, 1e-15);
  EXPECT_LE(lo, 0.25);  // rounded outward
  EXPECT_GE(hi, 2.0 / 3.0);
  lo = 0, hi = 1;
  EXPECT_FALSE(ClipTrapezoid({1, 2, 0.5, 3}, 0.0, &lo, &hi));  // positive everywhere
  lo = 0, hi = 1;
  EXPECT_TRUE(ClipTrapezoid({1, 2, 0.5, 3}, 0.6, &lo, &hi));  // within the error band
}

TEST(TrapezoidPrunerTest, NeverRemovesAPlantedRoot) {
  const TrapezoidPruner pruner;
  std::mt19937 rng(31);
  for (int trial = 0; trial < 30; ++trial) {
    testing::ExpectPrunerKeepsPlantedRoots(pruner, rng, /*equations=*/4, /*variables=*/4);
  }
}

TEST(TrapezoidPrunerTest, SearchFindsPlantedRoots) {
  const TrapezoidPruner pruner;
  std::mt19937 rng(32);
  testing::ExpectSearchFindsPlantedRoots(pruner, rng, 10);
}

TEST(TrapezoidPrunerTest, SolveRejectsInvalidOptionsWithoutThrowing) {
  std::mt19937 rng(33);
  const EquationSystem system = testing::PlantedSystem(rng, 2, 2, {0.0, 0.0});
  SolverOptions options;
  options.rho = 1.5;
  const SearchResult result = Solve(system, options);
  EXPECT_EQ(result.summary.termination, Termination::kInvalidOptions);
  EXPECT_NE(result.summary.message.find("rho"), std::string::npos);
}

}  // namespace
}  // namespace constraint
