#include "constraint/lp/lp_pruner.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/search/pruner_registry.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/search/trapezoid_pruner.h"
#include "solve/pruner_test_helpers.h"
#include "solve/random_systems.h"

namespace constraint {
namespace {

#define SKIP_WITHOUT_CLP() \
  if (!LpPrunerAvailable()) GTEST_SKIP() << "built without CoinOR Clp"

// A box block of a planted system with exact corner tables for [lo, hi].
struct TestBox {
  TestBox(const EquationSystem& system, const std::vector<double>& lo, const std::vector<double>& hi)
      : layout(system), block(layout.block_size()) {
    BoxView box = view();
    std::copy(lo.begin(), lo.end(), box.lo());
    std::copy(hi.begin(), hi.end(), box.hi());
    InitializeTables(system, box);
  }
  BoxView view() { return BoxView(layout, block.data()); }
  CornerTableLayout layout;
  std::vector<double> block;
};

// Each equation's trapezoid clip from the tables of the same box, intersected: the
// projection of each equation's convex hull (Eqs. 3.23–3.26). The LP relaxation
// intersects these hulls, so its bounds lie inside. (TrapezoidPruner itself clips
// equation j on the box already narrowed by equations < j, with re-interpolated
// tables, so it can be tighter on some axis than any one-box relaxation.)
bool JacobiTrapezoid(BoxView box, std::vector<double>* lo, std::vector<double>* hi) {
  const int n = box.num_variables();
  lo->assign(box.lo(), box.lo() + n);
  hi->assign(box.hi(), box.hi() + n);
  for (int j = 0; j < box.num_equations(); ++j) {
    box.Refresh(j);
    const CornerTable t = box.table(j);
    const int nj = static_cast<int>(t.variables.size());
    for (int k = 0; k < nj; ++k) {
      const int v = t.variables[k];
      double l = box.lo()[v], h = box.hi()[v];
      if (!ClipTrapezoid(ComputeFaceBounds(t.values, nj, k), box.ErrorBound(j), &l, &h)) return false;
      (*lo)[v] = std::max((*lo)[v], l);
      (*hi)[v] = std::min((*hi)[v], h);
      if ((*lo)[v] > (*hi)[v]) return false;
    }
  }
  return true;
}

TEST(LpPrunerTest, NeverRemovesAPlantedRoot) {
  SKIP_WITHOUT_CLP();
  const LpPruner pruner;
  std::mt19937 rng(41);
  for (int trial = 0; trial < 30; ++trial) {
    testing::ExpectPrunerKeepsPlantedRoots(pruner, rng, /*equations=*/4, /*variables=*/4);
  }
  for (int trial = 0; trial < 10; ++trial) {
    testing::ExpectPrunerKeepsPlantedRoots(pruner, rng, /*equations=*/3, /*variables=*/5);
    testing::ExpectPrunerKeepsPlantedRoots(pruner, rng, /*equations=*/6, /*variables=*/3);
  }
}

TEST(LpPrunerTest, PrunesAtLeastAsMuchAsTheTrapezoidProjections) {
  SKIP_WITHOUT_CLP();
  const LpPruner lp;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-0.8, 0.8), w(0.0, 1.0);
  int lp_empty = 0, trapezoid_empty = 0, lp_strictly_smaller = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 3, m = n + trial % 2;
    std::vector<double> root(n);
    for (double& r : root) r = u(rng);
    const EquationSystem system = testing::PlantedSystem(rng, m, n, root);
    // Boxes near the root, some without it (so emptiness is exercised too).
    std::vector<double> lo(n), hi(n);
    for (int i = 0; i < n; ++i) {
      const double centre = root[i] + 0.3 * (w(rng) - 0.5);
      const double half = 0.02 + 0.2 * w(rng);
      lo[i] = std::max(-1.0, centre - half);
      hi[i] = std::min(1.0, centre + half);
    }
    TestBox lp_box(system, lo, hi), trapezoid_box(system, lo, hi);
    std::vector<double> t_lo, t_hi;
    const bool trapezoid_kept = JacobiTrapezoid(trapezoid_box.view(), &t_lo, &t_hi);
    BoxView box = lp_box.view();
    const bool lp_kept = lp.Prune(box) == PruneOutcome::kReduced;
    trapezoid_empty += !trapezoid_kept;
    lp_empty += !lp_kept;
    if (!trapezoid_kept) {
      // Emptiness by one trapezoid is emptiness of the relaxation; the LP proves it.
      EXPECT_FALSE(lp_kept) << "trial " << trial << ": the LP kept a box a trapezoid emptied";
      continue;
    }
    if (!lp_kept) continue;
    double lp_volume = 1, trapezoid_volume = 1;
    for (int i = 0; i < n; ++i) {
      // The LP's margin (kRelativeMargin) plus Clp's dual tolerance in the bound.
      const double slack = 2 * LpPruner::kRelativeMargin * (2 + std::abs(t_lo[i]) + std::abs(t_hi[i])) +
                           1e-6 * (hi[i] - lo[i]);
      EXPECT_GE(box.lo()[i], t_lo[i] - slack) << "trial " << trial << " axis " << i;
      EXPECT_LE(box.hi()[i], t_hi[i] + slack) << "trial " << trial << " axis " << i;
      lp_volume *= box.hi()[i] - box.lo()[i];
      trapezoid_volume *= t_hi[i] - t_lo[i];
    }
    lp_strictly_smaller += lp_volume < 0.99 * trapezoid_volume;
  }
  EXPECT_GE(lp_empty, trapezoid_empty);
  // The joint relaxation is strictly tighter than the separate projections on many boxes.
  EXPECT_GT(lp_strictly_smaller, 10);
}

TEST(LpPrunerTest, EmptiesBoxesFarFromEveryRoot) {
  SKIP_WITHOUT_CLP();
  // x0 − 0.5 = 0 and x1 + 0.25 = 0 have no root in [−1, 0] × [0, 1].
  std::vector<Variable> variables = {{"x0", VariableKind::kLength, {-1.0, 1.0}},
                                     {"x1", VariableKind::kLength, {-1.0, 1.0}}};
  const MultiAffinePolynomial f0 = MultiAffinePolynomial::Variable(0) - MultiAffinePolynomial(0.5);
  const MultiAffinePolynomial f1 = MultiAffinePolynomial::Variable(1) + MultiAffinePolynomial(0.25);
  std::vector<Equation> equations = {{f0, f0.Abs(), 0, 1, false}, {f1, f1.Abs(), 0, 1, false}};
  const EquationSystem system(std::move(variables), {LoopClosure()}, std::move(equations));
  TestBox far(system, {-1.0, 0.0}, {0.0, 1.0});
  EXPECT_EQ(LpPruner().Prune(far.view()), PruneOutcome::kEmpty);
  // With the root inside, the box shrinks to it (up to the margin).
  TestBox near(system, {-1.0, -1.0}, {1.0, 1.0});
  BoxView box = near.view();
  ASSERT_EQ(LpPruner().Prune(box), PruneOutcome::kReduced);
  EXPECT_NEAR(box.lo()[0], 0.5, 1e-6);
  EXPECT_NEAR(box.hi()[0], 0.5, 1e-6);
  EXPECT_LE(box.lo()[0], 0.5);
  EXPECT_GE(box.hi()[0], 0.5);
  EXPECT_LE(box.lo()[1], -0.25);
  EXPECT_GE(box.hi()[1], -0.25);
}

TEST(LpPrunerTest, SearchFindsPlantedRoots) {
  SKIP_WITHOUT_CLP();
  const LpPruner lp;
  std::mt19937 rng(43);
  testing::ExpectSearchFindsPlantedRoots(lp, rng, 5);
}

TEST(LpPrunerTest, RegistersAsLp) {
  PrunerRegistry registry;
  RegisterBuiltinPruners(&registry);
  RegisterLpPruner(&registry);
  EXPECT_EQ(registry.available("lp"), LpPrunerAvailable());
  StatusOr<std::unique_ptr<Pruner>> created = registry.Create("lp");
  if (!LpPrunerAvailable()) {
    ASSERT_FALSE(created.ok());
    EXPECT_NE(created.status().message().find("CoinOR Clp"), std::string::npos);
    GTEST_SKIP() << "built without CoinOR Clp";
  }
  ASSERT_TRUE(created.ok()) << created.status().message();
  EXPECT_EQ((*created)->name(), "lp");
}

}  // namespace
}  // namespace constraint
