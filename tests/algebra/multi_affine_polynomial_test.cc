#include "constraint/algebra/multi_affine_polynomial.h"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace constraint {
namespace {

using P = MultiAffinePolynomial;

TEST(MultiAffinePolynomialTest, ProductExpandsAndEvaluates) {
  // (1 + 2 x0)(3 − x1 + x1 x2) evaluated against the factors at a point.
  const P a = P(1.0) + P(2.0) * P::Variable(0);
  const P b = P(3.0) - P::Variable(1) + P::Variable(1) * P::Variable(2);
  const P ab = a * b;
  EXPECT_EQ(ab.terms().size(), 6u);
  EXPECT_DOUBLE_EQ(ab.Coefficient(0b011), -2.0);
  EXPECT_DOUBLE_EQ(ab.Coefficient(0b111), 2.0);
  const double x[] = {0.3, -1.7, 2.5};
  EXPECT_NEAR(ab.Evaluate(x), (1 + 2 * 0.3) * (3 + 1.7 - 1.7 * 2.5), 1e-12);
}

TEST(MultiAffinePolynomialTest, ProductSharingAVariableIsRejected) {
  EXPECT_THROW(P::Variable(0) * (P(1.0) + P::Variable(0)), std::invalid_argument);
  EXPECT_THROW(P::Variable(64), std::invalid_argument);
}

TEST(MultiAffinePolynomialTest, CancellationLeavesNoZeroTerms) {
  const P p = P::Variable(3) + P(2.0) - P::Variable(3);
  EXPECT_EQ(p.terms().size(), 1u);
  EXPECT_EQ(p.variables(), 0u);
  EXPECT_TRUE((P::Variable(1) - P::Variable(1)).IsZero());
}

TEST(MultiAffinePolynomialTest, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  P p;
  for (Monomial m = 0; m < 32; ++m) {
    P term(u(rng));
    for (int i = 0; i < 5; ++i) {
      if (m >> i & 1) term *= P::Variable(i);
    }
    p += term;
  }
  std::vector<double> x = {0.2, -0.4, 0.0, 0.9, -0.1}, g(5);
  const double f = p.EvaluateWithGradient(x, g);
  EXPECT_NEAR(f, p.Evaluate(x), 1e-14);
  for (int i = 0; i < 5; ++i) {
    // Exact for an affine dependence: f(x_i = 1) − f(x_i = 0).
    std::vector<double> one = x, zero = x;
    one[i] = 1;
    zero[i] = 0;
    EXPECT_NEAR(g[i], p.Evaluate(one) - p.Evaluate(zero), 1e-12);
    EXPECT_NEAR(g[i], p.Derivative(i).Evaluate(x), 1e-12);
  }
}

TEST(MultiAffinePolynomialTest, FlipChartSwapsHalvesWithSign) {
  // f = f0 + f1 t with f0 = 2 + x1, f1 = 3 x1: in the far chart f1 − f0 t'.
  const P t = P::Variable(0), x1 = P::Variable(1);
  const P f = (P(2.0) + x1) + P(3.0) * x1 * t;
  const P g = f.FlipChart(0);
  const P expected = P(3.0) * x1 - (P(2.0) + x1) * t;
  EXPECT_EQ(g, expected);
  EXPECT_EQ(g.FlipChart(0), -f);  // two flips: multiplying by k twice is −1
}

}  // namespace
}  // namespace constraint
