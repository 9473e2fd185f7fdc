#include "constraint/algebra/dense_multi_affine.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace constraint {
namespace {

using P = MultiAffinePolynomial;

// A random polynomial in the variables of `vars` (indices into 0..n-1), with about half
// of the possible terms, so the dense table has gaps the fold must treat as zeros.
P RandomPolynomial(const std::vector<int>& vars, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-2, 2);
  P p(u(*rng));
  for (Monomial m = 1; m < (Monomial{1} << vars.size()); ++m) {
    if ((*rng)() % 2) continue;
    P term(u(*rng));
    for (size_t a = 0; a < vars.size(); ++a) {
      if (m >> a & 1) term *= P::Variable(vars[a]);
    }
    p += term;
  }
  return p;
}

// The value at x and the gradient from exact affine differences, f(x_i=1) − f(x_i=0),
// on the term-by-term evaluation.
void ExpectSameAsTerms(const P& p, const std::vector<double>& x) {
  const DenseMultiAffine dense(p);
  std::vector<double> g(x.size(), 7.0);  // stale entries must be overwritten
  const double f = dense.EvaluateWithGradient(x, g);
  const double scale = 1.0 + p.MaxAbsCoefficient() * std::pow(2.0, 12);
  EXPECT_NEAR(f, p.Evaluate(x), 1e-13 * scale);
  EXPECT_NEAR(dense.Evaluate(x), p.Evaluate(x), 1e-13 * scale);
  for (size_t i = 0; i < x.size(); ++i) {
    std::vector<double> one = x, zero = x;
    one[i] = 1;
    zero[i] = 0;
    EXPECT_NEAR(g[i], p.Evaluate(one) - p.Evaluate(zero), 1e-12 * scale) << "variable " << i;
  }
}

TEST(DenseMultiAffineTest, MatchesTheTermByTermValueAndGradient) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 10);
    // A random subset of the n variables, in a random order of indices.
    std::vector<int> vars;
    for (int i = 0; i < n; ++i) {
      if (rng() % 3) vars.push_back(i);
    }
    const P p = RandomPolynomial(vars, &rng);
    std::vector<double> x(n);
    for (double& xi : x) xi = u(rng);
    ExpectSameAsTerms(p, x);
  }
}

TEST(DenseMultiAffineTest, ConstantsAndSingleVariables) {
  ExpectSameAsTerms(P(3.5), {0.25, -2.0});
  ExpectSameAsTerms(P(), {0.25});
  ExpectSameAsTerms(P(2.0) * P::Variable(1), {0.25, -2.0, 4.0});
}

TEST(DenseMultiAffineTest, ManyVariablesFallBackToTheTerms) {
  // More variables than the dense table takes: the result must still be right.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = DenseMultiAffine::kMaxDenseVariables + 3;
  P p(1.0);
  for (int i = 0; i < n; ++i) p *= P(u(rng)) + P(u(rng)) * P::Variable(i);
  std::vector<double> x(n);
  for (double& xi : x) xi = u(rng);
  ExpectSameAsTerms(p, x);
}

}  // namespace
}  // namespace constraint
