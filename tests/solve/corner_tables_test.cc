#include "constraint/search/corner_tables.h"

#include <cmath>
#include <random>
#include <span>

#include <gtest/gtest.h>

#include "constraint/algebra/dense_multi_affine.h"
#include "constraint/formulate/dh_closure.h"
#include "solve/random_systems.h"
#include "test_support.h"

namespace constraint {
namespace {

TEST(CornerTablesTest, AxisUpdatesMatchDirectEvaluation) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 5;
  const std::vector<double> root(n, 0.1);
  const EquationSystem system = testing::PlantedSystem(rng, 3, n, root);
  const CornerTableLayout layout(system);
  std::vector<double> block(layout.block_size());
  BoxView box(layout, block.data());
  std::vector<MultiAffinePolynomial> eqs;
  for (const Equation& e : system.equations()) eqs.push_back(e.polynomial);
  for (int i = 0; i < n; ++i) {
    box.lo()[i] = -1;
    box.hi()[i] = 1;
  }
  InitializeTables(system, box);
  for (int step = 0; step < 40; ++step) {
    // Shrink a random side to a random sub-interval, then compare every corner.
    const int i = static_cast<int>(u(rng) * n) % n;
    const double w = box.hi()[i] - box.lo()[i];
    const double a = box.lo()[i] + u(rng) * w * 0.3, b = box.hi()[i] - u(rng) * w * 0.3;
    box.lo()[i] = a;
    box.hi()[i] = b;
    for (int j = 0; j < box.num_equations(); ++j) {
      box.Refresh(j);
      const CornerTable t = box.table(j);
      for (int c = 0; c < t.size(); ++c) {
        std::vector<double> x(n);
        for (int k = 0; k < n; ++k) x[t.variables[k]] = (c >> k & 1) ? box.hi()[t.variables[k]] : box.lo()[t.variables[k]];
        const double exact = eqs[j].Evaluate(x);
        EXPECT_NEAR(t.values[c], exact, 1e-13) << "step " << step;
        // The tracked error bound covers the observed error.
        EXPECT_LE(std::abs(t.values[c] - exact), box.ErrorBound(j) + 1e-15);
      }
    }
  }
}

// Root tables in far charts come from flipping dense coefficients; the reference is
// EquationSystem::ChartPolynomial (MultiAffinePolynomial::FlipChart) evaluated at every
// corner, within the table's own error bound.
TEST(CornerTablesTest, FarChartTablesMatchTheChartPolynomials) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  const int n = system.num_variables();
  const CornerTableLayout layout(system);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> block(layout.block_size());
    BoxView box(layout, block.data());
    const Monomial far = static_cast<Monomial>(rng()) & ((Monomial{1} << n) - 1);
    box.set_far_charts(far);
    for (int i = 0; i < n; ++i) {
      const double a = u(rng), b = u(rng);
      box.lo()[i] = std::min(a, b);
      box.hi()[i] = std::max(a, b);
    }
    InitializeTables(system, box);
    for (int j = 0; j < box.num_equations(); ++j) {
      const MultiAffinePolynomial chart = system.ChartPolynomial(j, far);
      const CornerTable t = box.table(j);
      for (int c = 0; c < t.size(); ++c) {
        std::vector<double> x(box.lo(), box.lo() + n);
        for (size_t k = 0; k < t.variables.size(); ++k) {
          if (c >> k & 1) x[t.variables[k]] = box.hi()[t.variables[k]];
        }
        EXPECT_NEAR(t.values[c], chart.Evaluate(x), box.ErrorBound(j) + 1e-15)
            << "trial " << trial << ", equation " << j << ", corner " << c;
      }
    }
  }
}

// Newton's equations in a chart combination are built from the layout's dense
// coefficients (ChartCoefficients); they must be the chart polynomials, coefficient for
// coefficient (a flip only swaps and negates), and evaluate as they do.
TEST(CornerTablesTest, ChartCoefficientsAreTheChartPolynomials) {
  for (const char* name : {"6r-16-solutions", "puma560-ik"}) {
    const Problem m = testing::LoadMechanism(name);
    const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
    const int n = system.num_variables();
    const CornerTableLayout layout(system);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int trial = 0; trial < 20; ++trial) {
      const Monomial far = static_cast<Monomial>(rng()) & ((Monomial{1} << n) - 1);
      std::vector<double> x(n);
      for (double& v : x) v = u(rng);
      for (int j = 0; j < system.num_equations(); ++j) {
        const MultiAffinePolynomial chart = system.ChartPolynomial(j, far);
        const std::span<const int> vars = layout.variables(j);
        const std::vector<double> dense = ChartCoefficients(system, layout, j, far);
        ASSERT_EQ(dense.size(), size_t{1} << vars.size());
        for (size_t c = 0; c < dense.size(); ++c) {
          Monomial monomial = 0;
          for (size_t a = 0; a < vars.size(); ++a) {
            if (c >> a & 1) monomial |= Monomial{1} << vars[a];
          }
          EXPECT_EQ(dense[c], chart.Coefficient(monomial)) << name << " equation " << j << " entry " << c;
        }
        const DenseMultiAffine newton(std::vector<int>(vars.begin(), vars.end()), dense);
        const double expected = chart.Evaluate(x);
        EXPECT_NEAR(newton.Evaluate(x), expected, 1e-12 * (1 + std::abs(expected))) << name << " equation " << j;
      }
    }
  }
}

TEST(CornerTablesTest, AllFaceBoundsMatchOneAxisAtATime) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 1; n <= 9; ++n) {
    std::vector<double> values(1 << n), scratch(1 << n);
    for (double& v : values) v = u(rng);
    std::vector<FaceBounds> all(n);
    ComputeAllFaceBounds(values.data(), n, all.data(), scratch.data());
    for (int k = 0; k < n; ++k) {
      FaceBounds brute{1e9, -1e9, 1e9, -1e9};
      for (int c = 0; c < (1 << n); ++c) {
        if (c >> k & 1) {
          brute.hi_min = std::min(brute.hi_min, values[c]);
          brute.hi_max = std::max(brute.hi_max, values[c]);
        } else {
          brute.lo_min = std::min(brute.lo_min, values[c]);
          brute.lo_max = std::max(brute.lo_max, values[c]);
        }
      }
      const FaceBounds one = ComputeFaceBounds(values.data(), n, k);
      for (const FaceBounds& f : {all[k], one}) {
        EXPECT_EQ(f.lo_min, brute.lo_min) << n << " " << k;
        EXPECT_EQ(f.lo_max, brute.lo_max) << n << " " << k;
        EXPECT_EQ(f.hi_min, brute.hi_min) << n << " " << k;
        EXPECT_EQ(f.hi_max, brute.hi_max) << n << " " << k;
      }
    }
  }
}

TEST(CornerTablesTest, InterpolationKernelsAgreeWithScalarFormula) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 1; n <= 7; ++n) {
    for (int k = 0; k < n; ++k) {
      std::vector<double> values(1 << n);
      for (double& v : values) v = u(rng);
      std::vector<double> expected = values;
      const double s_lo = 0.25, s_hi = 0.625;  // new interval [-0.5, 0.25] of [-1, 1]
      for (int c = 0; c < (1 << n); ++c) {
        if (c >> k & 1) continue;
        const double f0 = values[c], d = values[c | 1 << k] - values[c];
        expected[c] = f0 + s_lo * d;
        expected[c | 1 << k] = f0 + s_hi * d;
      }
      InterpolateAxis(values.data(), n, k, -1.0, 1.0, -0.5, 0.25);
      for (int c = 0; c < (1 << n); ++c) EXPECT_DOUBLE_EQ(values[c], expected[c]) << n << k << c;
    }
  }
}

}  // namespace
}  // namespace constraint
