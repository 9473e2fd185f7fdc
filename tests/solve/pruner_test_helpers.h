#ifndef CONSTRAINT_TESTS_SOLVE_PRUNER_TEST_HELPERS_H_
#define CONSTRAINT_TESTS_SOLVE_PRUNER_TEST_HELPERS_H_

#include <random>

#include <gtest/gtest.h>

#include "constraint/search/branch_and_prune.h"
#include "constraint/search/corner_tables.h"
#include "constraint/search/pruner.h"
#include "solve/random_systems.h"

namespace constraint::testing {

/// For pruner authors: random systems with a planted root, pruned repeatedly on
/// random boxes around the root (some with the root on a face or a corner), must keep
/// the root in the box every time.
inline void ExpectPrunerKeepsPlantedRoots(const Pruner& pruner, std::mt19937& rng, int m, int n) {
  std::uniform_real_distribution<double> u(-0.8, 0.8), w(0.0, 1.0);
  std::vector<double> root(n);
  for (double& r : root) r = u(rng);
  const EquationSystem system = PlantedSystem(rng, m, n, root);
  const CornerTableLayout layout(system);
  std::vector<double> block(layout.block_size());
  BoxView box(layout, block.data());
  for (int i = 0; i < n; ++i) {
    // Around the root; every third axis puts the root exactly on a face.
    box.lo()[i] = i % 3 == 0 ? root[i] : root[i] - 0.2 * w(rng);
    box.hi()[i] = root[i] + 0.2 * w(rng);
  }
  InitializeTables(system, box);
  for (int pass = 0; pass < 20; ++pass) {
    ASSERT_EQ(pruner.Prune(box), PruneOutcome::kReduced) << pruner.name() << " emptied a box with a root";
    for (int i = 0; i < n; ++i) {
      ASSERT_LE(box.lo()[i], root[i]) << pruner.name() << " cut the root on axis " << i;
      ASSERT_GE(box.hi()[i], root[i]) << pruner.name() << " cut the root on axis " << i;
    }
  }
}

/// For pruner authors: a full search with `pruner` on random square systems with a
/// planted root must end complete with the root in a solution box, and its counts
/// must add up (every processed box is empty, a solution box or bisected).
inline void ExpectSearchFindsPlantedRoots(const Pruner& pruner, std::mt19937& rng, int trials) {
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int trial = 0; trial < trials; ++trial) {
    const std::vector<double> root = {u(rng), u(rng), u(rng)};
    const EquationSystem system = PlantedSystem(rng, 3, 3, root);
    SolverOptions options;
    options.sigma = 1e-6;
    const SearchResult result = Solve(system, options, &pruner);
    ASSERT_TRUE(result.summary.complete());
    bool found = false;
    for (const SolutionBox& b : result.solution_boxes) found |= b.box.Contains(root);
    EXPECT_TRUE(found) << pruner.name() << ", trial " << trial;
    EXPECT_EQ(result.summary.processed_boxes,
              result.summary.empty_boxes + result.summary.solution_boxes + result.summary.bisections);
  }
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_SOLVE_PRUNER_TEST_HELPERS_H_
