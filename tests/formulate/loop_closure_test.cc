#include "constraint/system/loop_closure.h"

#include <array>
#include <cmath>
#include <algorithm>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/algebra/interval.h"

namespace constraint {
namespace {

using LongQuaternion = Quaternion<long double>;
using LongDualQuaternion = DualQuaternion<long double>;

// Many constants merged into one factor (AppendConstant) must still hold the exact
// product of the exact constants: cos and sin of the given angles, computed here in
// long double, and the translations as given. Without the radii the merged product is
// a point tens of ulps from the exact one, beyond the widening of one interval product.
TEST(LoopClosureTest, MergedConstantsEncloseTheExactProduct) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), length(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<LoopFactor> factors;
    LongDualQuaternion exact{LongQuaternion{1, 0, 0, 0}, LongQuaternion{0, 0, 0, 0}};
    for (int k = 0; k < 24; ++k) {
      const double theta = angle(rng);
      const long double h = static_cast<long double>(theta) / 2;
      if (k % 3 == 2) {
        const double a = length(rng);
        AppendConstant(&factors, ConstantTranslation(a, 0, 0));
        exact = exact * LongDualQuaternion{LongQuaternion{1, 0, 0, 0},
                                           LongQuaternion{0, static_cast<long double>(a) / 2, 0, 0}};
      } else if (k % 3 == 1) {
        const DualQuaternion<double> g = ConstantRotationX(theta);
        AppendConstant(&factors, g, RoundingRadius(g, 2));
        exact = exact * LongDualQuaternion{LongQuaternion{std::cos(h), std::sin(h), 0, 0}, {}};
      } else {
        const DualQuaternion<double> g = ConstantRotationZ(theta);
        AppendConstant(&factors, g, RoundingRadius(g, 2));
        exact = exact * LongDualQuaternion{LongQuaternion{std::cos(h), 0, 0, std::sin(h)}, {}};
      }
    }
    ASSERT_EQ(factors.size(), 1u);  // one merged constant
    const LoopClosure loop(factors);
    const std::vector<Interval> none;
    const DualQuaternion<Interval> enclosure = loop.Evaluate<Interval>(none, 0);
    for (int c = 0; c < 8; ++c) {
      const long double e = exact.component(c);
      const long double slack = 1e-18L * (1 + std::abs(e));  // the long double product's own error
      EXPECT_LE(static_cast<long double>(enclosure.component(c).lo()), e + slack)
          << "trial " << trial << " component " << c;
      EXPECT_GE(static_cast<long double>(enclosure.component(c).hi()), e - slack)
          << "trial " << trial << " component " << c;
      // Interval products widen a little with each merge (wrapping); a loop merges
      // a handful, this one 24.
      EXPECT_LT(enclosure.component(c).radius(), 1e-11);
    }
  }
}

// EvaluateCornersBounded against the exact product at each corner, formed here in long
// double from the exact constants: each constant is taken at its nominal value or at an
// end of its radius, each variable at the corner's end in its chart. The exact product
// must lie within the bound of the value, and the value must be the plain double
// evaluation's. A third of the loops have exact constants (radius 0), so that only the
// evaluation's own rounding is bounded; the others carry radii from rounding's size to
// 10⁻⁷ relative.
TEST(LoopClosureTest, BoundedCornersHoldTheExactProduct) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), length(-2, 2), unit(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int variables = 2 + trial % 5;
    std::vector<LoopFactor> factors;
    std::vector<LongDualQuaternion> exact_constants;  // per factor; unused for variables
    std::vector<double> lo(variables), hi(variables);
    Monomial far = 0;
    double widest = 0;  // the largest planted radius, relative
    for (int v = 0; v < variables; ++v) {
      // A constant: a rotation about x and a translation, its radius planted.
      const DualQuaternion<double> g =
          ConstantRotationX(angle(rng)) * ConstantTranslation(length(rng), length(rng), length(rng));
      const bool exact_constants_only = trial % 3 == 0;
      DualQuaternion<double> radius = exact_constants_only ? DualQuaternion<double>{} : RoundingRadius(g, 2);
      LongDualQuaternion exact{};
      const double planted = exact_constants_only ? 0.0 : std::pow(10.0, -7.0 - 8 * unit(rng));
      widest = std::max(widest, planted);
      for (int c = 0; c < 8; ++c) {
        radius.component(c) += planted * std::abs(g.component(c));
        const int side = static_cast<int>(rng() % 3) - 1;
        exact.component(c) = static_cast<long double>(g.component(c)) +
                             side * static_cast<long double>(radius.component(c));
      }
      factors.push_back({LoopFactor::Kind::kConstant, g, -1, radius});
      exact_constants.push_back(exact);
      const bool translation = v % 3 == 2;
      factors.push_back({translation ? LoopFactor::Kind::kTranslationZ : LoopFactor::Kind::kRotationZ, {}, v, {}});
      exact_constants.push_back({});
      if (!translation && rng() % 2) far |= Monomial{1} << v;
      const double scale = translation ? 5.0 : 1.5;
      const double a = scale * (2 * unit(rng) - 1), b = scale * (2 * unit(rng) - 1);
      lo[v] = std::min(a, b);
      hi[v] = std::max(a, b);
    }
    const LoopClosure loop(factors);
    const std::vector<LoopClosure::BoundedProduct> bounded = loop.EvaluateCornersBounded(lo, hi, far);
    const std::vector<DualQuaternion<double>> plain = loop.EvaluateCorners<double>(lo, hi, far);
    ASSERT_EQ(bounded.size(), size_t{1} << variables);
    for (size_t corner = 0; corner < bounded.size(); ++corner) {
      LongDualQuaternion exact{LongQuaternion{1, 0, 0, 0}, LongQuaternion{0, 0, 0, 0}};
      for (size_t k = 0; k < factors.size(); ++k) {
        const LoopFactor& f = factors[k];
        if (f.kind == LoopFactor::Kind::kConstant) {
          exact = exact * exact_constants[k];
          continue;
        }
        const long double t = (corner >> f.variable & 1) ? hi[f.variable] : lo[f.variable];
        LongDualQuaternion g{LongQuaternion{1, 0, 0, 0}, LongQuaternion{0, 0, 0, 0}};
        if (f.kind == LoopFactor::Kind::kTranslationZ) {
          g.dual.z = t / 2;
        } else if (far >> f.variable & 1) {
          g.real = {-t, 0, 0, 1};
        } else {
          g.real = {1, 0, 0, t};
        }
        exact = exact * g;
      }
      for (int c = 0; c < 8; ++c) {
        const double value = bounded[corner].value.component(c);
        const double error = bounded[corner].error.component(c);
        EXPECT_EQ(value, plain[corner].component(c));
        // The long double product's own error is below a thousandth of the bound.
        EXPECT_LE(std::abs(static_cast<long double>(value) - exact.component(c)), 1.001L * error)
            << "trial " << trial << " corner " << corner << " component " << c;
        // Linear in the radii, so tight enough to certify with.
        EXPECT_LT(error, 1e4 * (widest + 1e-12));
      }
    }
  }
}

// The product of the loop's factors as sparse polynomials, one factor at a time: the
// reference the dense expansion must reproduce. In magnitudes every sign of Hamilton's
// product is +, and a constant is its ConstantMagnitude.
Quaternion<MultiAffinePolynomial> MagnitudeProductOf(const Quaternion<MultiAffinePolynomial>& a,
                                                     const Quaternion<MultiAffinePolynomial>& b) {
  return {a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z + a.z * b.y,
          a.w * b.y + a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y + a.y * b.x + a.z * b.w};
}

DualQuaternion<MultiAffinePolynomial> SparseProduct(const std::vector<LoopFactor>& factors, bool magnitudes,
                                                    double gamma) {
  using P = MultiAffinePolynomial;
  DualQuaternion<P> product{{P(1.0), P(), P(), P()}, {}};
  for (const LoopFactor& f : factors) {
    DualQuaternion<P> g;
    if (f.kind == LoopFactor::Kind::kConstant) {
      const DualQuaternion<double> c = magnitudes ? ConstantMagnitude(f.constant, f.radius, gamma) : f.constant;
      for (int k = 0; k < 8; ++k) g.component(k) = P(c.component(k));
    } else if (f.kind == LoopFactor::Kind::kRotationZ) {
      g.real = {P(1.0), P(), P(), P::Variable(f.variable)};
    } else {
      g.real = {P(1.0), P(), P(), P()};
      g.dual = {P(), P(), P(), P(0.5) * P::Variable(f.variable)};
    }
    product = magnitudes ? DualQuaternion<P>{MagnitudeProductOf(product.real, g.real),
                                             MagnitudeProductOf(product.real, g.dual) +
                                                 MagnitudeProductOf(product.dual, g.real)}
                         : product * g;
  }
  return product;
}

// The expansion and its magnitudes are the products of the sparse polynomials bit for
// bit (the same roundings in the same order), on random loops of revolute and prismatic
// joints with variables in any order, constants with radii, constants of every scale
// (and exact zeros), and joints next to each other.
// A random loop as above: a constant (rotation about x and a translation, with a planted
// radius) before each variable, a third of them lengths, some angles in the far chart;
// `exact` gets each constant at its nominal value or an end of its radius.
struct RandomLoop {
  std::vector<LoopFactor> factors;
  std::vector<LongDualQuaternion> exact;  // per factor; unused for variables
  std::vector<double> lo, hi;
  Monomial far = 0;
};

RandomLoop MakeRandomLoop(std::mt19937& rng, int variables, bool exact_constants_only) {
  std::uniform_real_distribution<double> angle(-3.1, 3.1), length(-2, 2), unit(0, 1);
  RandomLoop out;
  out.lo.resize(variables);
  out.hi.resize(variables);
  for (int v = 0; v < variables; ++v) {
    const DualQuaternion<double> g =
        ConstantRotationX(angle(rng)) * ConstantTranslation(length(rng), length(rng), length(rng));
    DualQuaternion<double> radius = exact_constants_only ? DualQuaternion<double>{} : RoundingRadius(g, 2);
    LongDualQuaternion exact{};
    const double planted = exact_constants_only ? 0.0 : std::pow(10.0, -7.0 - 8 * unit(rng));
    for (int c = 0; c < 8; ++c) {
      radius.component(c) += planted * std::abs(g.component(c));
      const int side = static_cast<int>(rng() % 3) - 1;
      exact.component(c) = static_cast<long double>(g.component(c)) + side * static_cast<long double>(radius.component(c));
    }
    out.factors.push_back({LoopFactor::Kind::kConstant, g, -1, radius});
    out.exact.push_back(exact);
    const bool translation = v % 3 == 2;
    out.factors.push_back({translation ? LoopFactor::Kind::kTranslationZ : LoopFactor::Kind::kRotationZ, {}, v, {}});
    out.exact.push_back({});
    if (!translation && rng() % 2) out.far |= Monomial{1} << v;
    const double scale = translation ? 5.0 : 1.5;
    const double a = scale * (2 * unit(rng) - 1), b = scale * (2 * unit(rng) - 1);
    out.lo[v] = std::min(a, b);
    out.hi[v] = std::max(a, b);
  }
  return out;
}

// The exact product in long double at x, with the factors of the variables in `derive`
// replaced by their derivatives (the product's partial derivative by them).
LongDualQuaternion ExactProduct(const RandomLoop& loop, const std::vector<long double>& x, Monomial derive) {
  LongDualQuaternion exact{LongQuaternion{1, 0, 0, 0}, LongQuaternion{0, 0, 0, 0}};
  for (size_t k = 0; k < loop.factors.size(); ++k) {
    const LoopFactor& f = loop.factors[k];
    if (f.kind == LoopFactor::Kind::kConstant) {
      exact = exact * loop.exact[k];
      continue;
    }
    const bool derived = derive >> f.variable & 1;
    const long double t = x[static_cast<size_t>(f.variable)];
    LongDualQuaternion g{LongQuaternion{derived ? 0.0L : 1.0L, 0, 0, 0}, LongQuaternion{0, 0, 0, 0}};
    if (f.kind == LoopFactor::Kind::kTranslationZ) {
      g.dual.z = derived ? 0.5L : t / 2;
    } else if (loop.far >> f.variable & 1) {
      g.real = derived ? LongQuaternion{-1, 0, 0, 0} : LongQuaternion{-t, 0, 0, 1};
    } else {
      g.real = derived ? LongQuaternion{0, 0, 0, 1} : LongQuaternion{1, 0, 0, t};
    }
    exact = exact * g;
  }
  return exact;
}

long double PartNorm(const LongQuaternion& q) { return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }

// EvaluateGradientBounded against the exact derivatives at random points, formed in long
// double from the exact constants: each must lie within its bound, and the values must be
// EvaluateWithGradient's.
TEST(LoopClosureTest, BoundedGradientHoldsTheExactDerivatives) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int variables = 2 + trial % 6;
    const RandomLoop random = MakeRandomLoop(rng, variables, trial % 3 == 0);
    const LoopClosure loop(random.factors);
    std::vector<double> x(static_cast<size_t>(variables) + 1, 0.0);  // one more variable, not in the loop
    std::vector<long double> exact_x(x.size());
    for (int v = 0; v < variables; ++v) {
      x[v] = random.lo[v] + unit(rng) * (random.hi[v] - random.lo[v]);
      exact_x[v] = x[v];
    }
    LoopClosure::BoundedProduct value;
    std::vector<LoopClosure::BoundedProduct> gradient;
    loop.EvaluateGradientBounded(x, random.far, &value, &gradient);
    DualQuaternion<double> plain_value;
    std::vector<DualQuaternion<double>> plain;
    loop.EvaluateWithGradient(x, random.far, &plain_value, &plain);
    ASSERT_EQ(gradient.size(), x.size());
    const LongDualQuaternion exact_value = ExactProduct(random, exact_x, 0);
    for (int c = 0; c < 8; ++c) {
      EXPECT_LE(std::abs(static_cast<long double>(value.value.component(c)) - exact_value.component(c)),
                1.001L * value.error.component(c));
    }
    for (size_t v = 0; v < x.size(); ++v) {
      if (static_cast<int>(v) == variables) {  // not the loop's: exactly zero
        for (int c = 0; c < 8; ++c) EXPECT_EQ(gradient[v].value.component(c), 0.0);
        continue;
      }
      const LongDualQuaternion exact = ExactProduct(random, exact_x, Monomial{1} << v);
      for (int c = 0; c < 8; ++c) {
        const double d = gradient[v].value.component(c), error = gradient[v].error.component(c);
        EXPECT_EQ(d, plain[v].component(c));
        EXPECT_LE(std::abs(static_cast<long double>(d) - exact.component(c)), 1.001L * error)
            << "trial " << trial << " variable " << v << " component " << c;
        EXPECT_LT(error, 1e-3);
      }
    }
  }
}

// SecondDerivativeBounds against the exact second derivatives at the corners and at
// random points of the box, each constant at its nominal value or an end of its radius:
// each part's norm must lie within its bound, which is zero on the diagonal. The bound
// is also compared with the largest norm found, so that it stays useful.
TEST(LoopClosureTest, SecondDerivativeBoundsHoldAcrossTheBox) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 100; ++trial) {
    const int variables = 2 + trial % 5;
    const RandomLoop random = MakeRandomLoop(rng, variables, trial % 3 == 0);
    const LoopClosure loop(random.factors);
    const std::vector<std::array<double, 2>> bound = loop.SecondDerivativeBounds(random.lo, random.hi, random.far);
    const size_t n = random.lo.size();
    ASSERT_EQ(bound.size(), n * n);
    std::vector<std::array<long double, 2>> largest(n * n, {0.0L, 0.0L});
    for (int point = 0; point < (1 << variables) + 20; ++point) {
      std::vector<long double> x(n);
      for (size_t v = 0; v < n; ++v) {
        const double s = point < (1 << variables) ? ((point >> v) & 1) : unit(rng);
        x[v] = random.lo[v] + s * (random.hi[v] - random.lo[v]);
      }
      for (size_t i = 0; i < n; ++i) {
        for (size_t j = 0; j < n; ++j) {
          if (i == j) continue;
          const LongDualQuaternion d = ExactProduct(random, x, (Monomial{1} << i) | (Monomial{1} << j));
          largest[i * n + j][0] = std::max(largest[i * n + j][0], PartNorm(d.real));
          largest[i * n + j][1] = std::max(largest[i * n + j][1], PartNorm(d.dual));
        }
      }
    }
    for (size_t i = 0; i < n; ++i) {
      EXPECT_EQ(bound[i * n + i][0], 0.0);
      EXPECT_EQ(bound[i * n + i][1], 0.0);
      for (size_t j = 0; j < n; ++j) {
        if (i == j) continue;
        for (size_t part = 0; part < 2; ++part) {
          const long double found = largest[i * n + j][part];
          EXPECT_LE(found, static_cast<long double>(bound[i * n + j][part]) * (1 + 1e-15L))
              << "trial " << trial << " pair " << i << ", " << j << " part " << part;
          // Norms multiply, so only the dual part's sum of terms can be loose; the
          // magnitude grows along the chain no more than a few times.
          EXPECT_LE(bound[i * n + j][part], 1e3L * found + 1e-300L)
              << "trial " << trial << " pair " << i << ", " << j << " part " << part;
        }
      }
    }
  }
}

TEST(LoopClosureTest, ExpansionIsTheProductOfTheFactorsBitForBit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), length(-2, 2), exponent(-30, 30);
  for (int trial = 0; trial < 60; ++trial) {
    const int joints = 1 + trial % 9;
    std::vector<int> variables;
    for (int v = 0; v < joints; ++v) variables.push_back(3 * v + trial % 3);
    std::shuffle(variables.begin(), variables.end(), rng);
    std::vector<LoopFactor> factors;
    for (int k = 0; k < joints; ++k) {
      if (rng() % 4 != 0) {  // a constant between the joints (not always)
        const double scale = std::ldexp(1.0, static_cast<int>(exponent(rng)));
        const DualQuaternion<double> g = ConstantRotationX(angle(rng)) *
                                         ConstantTranslation(scale * length(rng), rng() % 2 ? 0.0 : length(rng), 0) *
                                         ConstantRotationZ(rng() % 5 == 0 ? 0.0 : angle(rng));
        AppendConstant(&factors, g, RoundingRadius(g, 2));
      }
      LoopFactor joint;
      joint.kind = rng() % 3 == 0 ? LoopFactor::Kind::kTranslationZ : LoopFactor::Kind::kRotationZ;
      joint.variable = variables[static_cast<size_t>(k)];
      factors.push_back(joint);
    }
    if (trial % 2) AppendConstant(&factors, ConstantRotationZ(angle(rng)) * ConstantTranslation(length(rng), 0, 1));
    const LoopClosure loop(factors);
    const DualQuaternion<MultiAffinePolynomial> values = loop.Expand(), magnitudes = loop.ExpandMagnitudes();
    const DualQuaternion<MultiAffinePolynomial> want_values = SparseProduct(factors, false, 1.0);
    const DualQuaternion<MultiAffinePolynomial> want_magnitudes =
        SparseProduct(factors, true, loop.ExpansionRounding());
    for (int c = 0; c < 8; ++c) {
      EXPECT_EQ(values.component(c), want_values.component(c)) << "trial " << trial << ", component " << c;
      EXPECT_EQ(magnitudes.component(c), want_magnitudes.component(c)) << "trial " << trial << ", component " << c;
    }
  }
}

// The radius of a computed constant covers `ulps` units in the last place of each
// component, and an exact zero stays exact.
TEST(LoopClosureTest, RoundingRadiusIsInUnitsInTheLastPlace) {
  const DualQuaternion<double> g{{1.0, 0.0, -0.5, 3.0}, {0.0, 0.0, 0.0, 1e-300}};
  const DualQuaternion<double> r = RoundingRadius(g, 2);
  EXPECT_EQ(r.component(0), 2 * (std::nextafter(1.0, 2.0) - 1.0));
  EXPECT_EQ(r.component(1), 0.0);
  EXPECT_EQ(r.component(2), 2 * (std::nextafter(0.5, 1.0) - 0.5));
  EXPECT_GT(r.component(7), 0.0);
}

}  // namespace
}  // namespace constraint
