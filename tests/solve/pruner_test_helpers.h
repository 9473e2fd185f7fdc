#ifndef CONSTRAINT_TESTS_SOLVE_PRUNER_TEST_HELPERS_H_
#define CONSTRAINT_TESTS_SOLVE_PRUNER_TEST_HELPERS_H_

#include <random>

#include <gtest/gtest.h>

#include "constraint/solve/corner_tables.h"
#include "constraint/solve/pruner.h"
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
  std::vector<MultiAffinePolynomial> eqs, mags;
  for (const Equation& e : system.equations()) {
    eqs.push_back(e.polynomial);
    mags.push_back(e.magnitudes);
  }
  InitializeTables(system, eqs, mags, box);
  for (int pass = 0; pass < 20; ++pass) {
    ASSERT_EQ(pruner.Prune(box), PruneOutcome::kReduced) << pruner.name() << " emptied a box with a root";
    for (int i = 0; i < n; ++i) {
      ASSERT_LE(box.lo()[i], root[i]) << pruner.name() << " cut the root on axis " << i;
      ASSERT_GE(box.hi()[i], root[i]) << pruner.name() << " cut the root on axis " << i;
    }
  }
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_SOLVE_PRUNER_TEST_HELPERS_H_
