#include "constraint/system/loop_closure.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

#include "constraint/algebra/interval.h"

namespace constraint {
namespace {

template <typename T>
DualQuaternion<T> Cast(const DualQuaternion<double>& g) {
  return {{T(g.real.w), T(g.real.x), T(g.real.y), T(g.real.z)},
          {T(g.dual.w), T(g.dual.x), T(g.dual.y), T(g.dual.z)}};
}

DualQuaternion<double> Abs(const DualQuaternion<double>& g) {
  return {{std::abs(g.real.w), std::abs(g.real.x), std::abs(g.real.y), std::abs(g.real.z)},
          {std::abs(g.dual.w), std::abs(g.dual.x), std::abs(g.dual.y), std::abs(g.dual.z)}};
}

using P = MultiAffinePolynomial;


// The constant of factor f as T: for Interval, every value within its radius.
template <typename T>
DualQuaternion<T> ConstantAs(const LoopFactor& f) {
  if constexpr (std::is_same_v<T, Interval>) {
    auto enclose = [](double c, double r) {
      return r == 0 ? Interval(c) : Interval(c) + Interval(-r, r);  // outward rounded
    };
    const DualQuaternion<double>& c = f.constant;
    const DualQuaternion<double>& r = f.radius;
    return {{enclose(c.real.w, r.real.w), enclose(c.real.x, r.real.x), enclose(c.real.y, r.real.y),
             enclose(c.real.z, r.real.z)},
            {enclose(c.dual.w, r.dual.w), enclose(c.dual.x, r.dual.x), enclose(c.dual.y, r.dual.y),
             enclose(c.dual.z, r.dual.z)}};
  } else {
    return Cast<T>(f.constant);
  }
}

// Hamilton's product with every sign made +: on non-negative operands, a bound on the
// sum of magnitudes of the products that form each component of a * b.
Quaternion<double> MagnitudeProduct(const Quaternion<double>& a, const Quaternion<double>& b) {
  return {a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z + a.z * b.y,
          a.w * b.y + a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y + a.y * b.x + a.z * b.w};
}

// The product r' of r = (w, x, y, z) and a joint's factor 1 + t k, where t is a variable
// new to the product (bit `b` of the dense index): r + t (r k) = (w − t z, x + t y,
// y − t x, z + t w); in magnitudes (every sign +) (w + t z, x + t y, y + t x, z + t w).
// Coefficients only move into the monomials with t, so nothing is rounded.
// Calls f(m) for every dense index m whose bits all lie in `used` (0 first): the only
// entries a product of the factors of those bits' variables can have set.
template <typename F>
void ForEachSubset(size_t used, F&& f) {
  size_t m = 0;
  do {
    f(m);
    m = (m - used) & used;
  } while (m != 0);
}

void MultiplyByRotation(std::array<std::vector<double>, 4>& q, size_t b, size_t used, bool magnitudes) {
  const double sign = magnitudes ? 1.0 : -1.0;
  std::vector<double>& w = q[0];
  std::vector<double>& x = q[1];
  std::vector<double>& y = q[2];
  std::vector<double>& z = q[3];
  ForEachSubset(used, [&](size_t m) {
    w[m | b] = sign * z[m];
    x[m | b] = y[m];
    y[m | b] = sign * x[m];
    z[m | b] = w[m];
  });
}

// `gamma` is LoopClosure::ExpansionRounding, by which a constant's radius is divided
// in the magnitudes.
//
// The expansion runs on dense coefficients over the loop's own variables (entry Σ 2^a
// holds the coefficient of the monomial of the loop's a-th variables, in increasing
// index order, so the entries are in monomial order too). Each coefficient goes through
// the same roundings, in the same order, as in the product of the sparse polynomials
// (a joint's factor only moves coefficients, a constant's sums the same products left
// to right, and a missing term is an exact zero there): the result is the same, bit for
// bit, without a polynomial allocated per product (about a tenth of the instructions).
DualQuaternion<P> ExpandFactors(const std::vector<LoopFactor>& factors, bool magnitudes,
                                double gamma) {
  std::array<int, kMaxVariables> bit{};
  int count = 0;
  Monomial loop_variables = 0;
  for (const LoopFactor& f : factors) {
    if (f.kind != LoopFactor::Kind::kConstant) loop_variables |= Monomial{1} << f.variable;
  }
  std::vector<int> variable_of;
  for (Monomial m = loop_variables; m != 0; m &= m - 1) {
    bit[static_cast<size_t>(std::countr_zero(m))] = count++;
    variable_of.push_back(std::countr_zero(m));
  }
  const size_t size = size_t{1} << count;
  std::array<std::vector<double>, 4> real, dual;
  for (int c = 0; c < 4; ++c) {
    real[c].assign(size, 0.0);
    dual[c].assign(size, 0.0);
  }
  real[0][0] = 1.0;
  // The bits of the variables multiplied in so far: every other entry is still an exact
  // zero, and stays one under a constant factor, so only these are visited (a 6R loop's
  // first constants have 1 or 2 entries of 64 set).
  size_t used = 0;
  for (const LoopFactor& f : factors) {
    switch (f.kind) {
      case LoopFactor::Kind::kConstant: {
        const DualQuaternion<double> g =
            magnitudes ? ConstantMagnitude(f.constant, f.radius, gamma) : f.constant;
        ForEachSubset(used, [&](size_t m) {
          const DualQuaternion<double> a{{real[0][m], real[1][m], real[2][m], real[3][m]},
                                         {dual[0][m], dual[1][m], dual[2][m], dual[3][m]}};
          const DualQuaternion<double> r =
              magnitudes ? DualQuaternion<double>{MagnitudeProduct(a.real, g.real),
                                                  MagnitudeProduct(a.real, g.dual) + MagnitudeProduct(a.dual, g.real)}
                         : a * g;
          for (int c = 0; c < 4; ++c) {
            real[c][m] = r.component(c);
            dual[c][m] = r.component(4 + c);
          }
        });
        break;
      }
      case LoopFactor::Kind::kRotationZ: {
        const size_t b = size_t{1} << bit[static_cast<size_t>(f.variable)];
        MultiplyByRotation(real, b, used, magnitudes);
        MultiplyByRotation(dual, b, used, magnitudes);
        used |= b;
        break;
      }
      case LoopFactor::Kind::kTranslationZ: {
        // (r, d) (1 + ε (v/2) k) = (r, d + (v/2) r k), with r k = (−z, y, −x, w) (every
        // sign + in magnitudes): halves of r's coefficients in the monomials with v.
        const size_t b = size_t{1} << bit[static_cast<size_t>(f.variable)];
        const double sign = magnitudes ? 1.0 : -1.0;
        ForEachSubset(used, [&](size_t m) {
          dual[0][m | b] = sign * (real[3][m] * 0.5);
          dual[1][m | b] = real[2][m] * 0.5;
          dual[2][m | b] = sign * (real[1][m] * 0.5);
          dual[3][m | b] = real[0][m] * 0.5;
        });
        used |= b;
        break;
      }
    }
  }
  // Back to sparse polynomials: the nonzero coefficients, already in monomial order.
  auto sparse = [&](const std::vector<double>& dense) {
    std::vector<P::Term> terms;
    for (size_t m = 0; m < size; ++m) {
      if (dense[m] == 0.0) continue;
      Monomial monomial = 0;
      for (size_t a = 0; a < variable_of.size(); ++a) {
        if (m >> a & 1) monomial |= Monomial{1} << variable_of[a];
      }
      terms.push_back({monomial, dense[m]});
    }
    return P::FromTerms(std::move(terms));
  };
  return {{sparse(real[0]), sparse(real[1]), sparse(real[2]), sparse(real[3])},
          {sparse(dual[0]), sparse(dual[1]), sparse(dual[2]), sparse(dual[3])}};
}

}  // namespace

LoopClosure::LoopClosure(std::vector<LoopFactor> factors) : factors_(std::move(factors)) {
  for (const LoopFactor& f : factors_) {
    if (f.kind == LoopFactor::Kind::kConstant) continue;
    if (f.variable < 0 || f.variable >= kMaxVariables) {
      throw std::invalid_argument("LoopClosure: variable index out of 0..63");
    }
    const Monomial bit = Monomial{1} << f.variable;
    if (variables_ & bit) {
      throw std::invalid_argument("LoopClosure: variable " + std::to_string(f.variable) +
                                  " occurs in two factors; the closure would not be "
                                  "multi-affine");
    }
    variables_ |= bit;
  }
}

namespace {

// Factor f with its variable (if any) at the value v.
template <typename T>
DualQuaternion<T> FactorAt(const LoopFactor& f, const T& v, Monomial far_charts) {
  DualQuaternion<T> g{{T(1.0), T(0.0), T(0.0), T(0.0)}, {T(0.0), T(0.0), T(0.0), T(0.0)}};
  switch (f.kind) {
    case LoopFactor::Kind::kConstant:
      g = ConstantAs<T>(f);
      break;
    case LoopFactor::Kind::kRotationZ:
      if (far_charts & (Monomial{1} << f.variable)) {
        g.real = {T(0.0) - v, T(0.0), T(0.0), T(1.0)};  // (1 + t k) k = k − t
      } else {
        g.real = {T(1.0), T(0.0), T(0.0), v};
      }
      break;
    case LoopFactor::Kind::kTranslationZ:
      g.dual.z = T(0.5) * v;
      break;
  }
  return g;
}

}  // namespace

template <typename T>
DualQuaternion<T> LoopClosure::Evaluate(std::span<const T> x, Monomial far_charts) const {
  DualQuaternion<T> product{{T(1.0), T(0.0), T(0.0), T(0.0)}, {}};
  for (const LoopFactor& f : factors_) {
    product = product * FactorAt(f, f.variable >= 0 ? x[f.variable] : T(0.0), far_charts);
  }
  return product;
}

namespace {

template <typename Q>
struct CornerProduct {
  Q product;
  int corner;  // bits of the loop variables at hi
};

// The products of factors [begin, end) at every corner of their variables, breadth first,
// for a product type Q (DualQuaternion<T>, NormBoundedProduct): `factor_at(f, side)` is
// factor f as Q, a constant's with side −1, a joint's at its lo (0) or hi (1) end. A run
// of constants is multiplied out once and folded into the next variable's two factors,
// so no partial product is multiplied by a constant except by the run after the last
// variable.
template <typename Q, typename FactorAt>
std::vector<CornerProduct<Q>> CornersOfRun(std::span<const LoopFactor> factors, Monomial loop_variables,
                                           const Q& one, const FactorAt& factor_at) {
  int run_variables = 0;
  for (const LoopFactor& f : factors) run_variables += f.kind != LoopFactor::Kind::kConstant;
  // Each variable doubles the products in place, from the back: entry i becomes 2i (lo)
  // and 2i + 1 (hi), which only overwrites entries already read.
  std::vector<CornerProduct<Q>> partial(size_t{1} << run_variables);
  partial[0] = {one, 0};
  size_t count = 1;
  Q constants = one;
  bool pending = false;
  for (const LoopFactor& f : factors) {
    if (f.kind == LoopFactor::Kind::kConstant) {
      constants = pending ? constants * factor_at(f, -1) : factor_at(f, -1);
      pending = true;
      continue;
    }
    // The corner bit of a variable is its rank among the loop's variables.
    const int bit = std::popcount(loop_variables & ((Monomial{1} << f.variable) - 1));
    Q at_lo = factor_at(f, 0);
    Q at_hi = factor_at(f, 1);
    if (pending) {
      at_lo = constants * at_lo;
      at_hi = constants * at_hi;
      pending = false;
    }
    for (size_t i = count; i-- > 0;) {
      const CornerProduct<Q> p = partial[i];
      partial[2 * i + 1] = {p.product * at_hi, p.corner | 1 << bit};
      partial[2 * i] = {p.product * at_lo, p.corner};
    }
    count *= 2;
  }
  if (pending) {
    for (CornerProduct<Q>& p : partial) p.product = p.product * constants;
  }
  return partial;
}

// The loop's products at every corner (as LoopClosure::EvaluateCorners) for a product
// type Q. Split in the middle of the variables: each half's 2^(n/2) corner products, then
// one product per corner, instead of the constants after the middle applied to every
// corner of the first half. Interval products enclose the exact one in any grouping, and
// a NormBoundedProduct bounds its own error in any grouping.
// Each corner's product goes to emit(corner, product), in no particular order of corners.
template <typename Q, typename FactorAt, typename Emit>
void ForEachCornerProduct(const std::vector<LoopFactor>& factors, Monomial variables, const Q& one,
                          const FactorAt& factor_at, const Emit& emit) {
  const int n = std::popcount(variables);
  size_t split = 0;
  for (int seen = 0; split < factors.size(); ++split) {
    if (factors[split].kind == LoopFactor::Kind::kConstant) continue;
    if (seen++ == n / 2) break;
  }
  const std::span<const LoopFactor> all(factors);
  const std::vector<CornerProduct<Q>> left = CornersOfRun(all.first(split), variables, one, factor_at);
  const std::vector<CornerProduct<Q>> right = CornersOfRun(all.subspan(split), variables, one, factor_at);
  for (const CornerProduct<Q>& a : left) {
    for (const CornerProduct<Q>& b : right) emit(static_cast<size_t>(a.corner | b.corner), a.product * b.product);
  }
}

template <typename Q, typename FactorAt>
std::vector<Q> CornerProducts(const std::vector<LoopFactor>& factors, Monomial variables, const Q& one,
                              const FactorAt& factor_at) {
  std::vector<Q> corners(size_t{1} << std::popcount(variables));
  ForEachCornerProduct(factors, variables, one, factor_at, [&](size_t c, const Q& q) { corners[c] = q; });
  return corners;
}

// A bound on the 2-norm of (w, x, y, z) computed in double: the sum of squares rounds
// down by at most γ₄ and the square root by u, which (1 + 8u) outweighs; 2⁻⁵⁰⁰ covers
// squares that underflow.
double NormUp(const Quaternion<double>& q) {
  return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z) * (1 + 8 * kUnitRoundoff) + 0x1p-500;
}

// A dual quaternion computed in double, with bounds on the 2-norms of the exact value's
// parts and of their distance from the computed ones. Quaternion norms multiply
// (‖pq‖ = ‖p‖‖q‖), so the bounds follow a product without the growth of componentwise
// magnitudes, and each component's error is at most its part's error norm
// (ARCHITECTURE.md, "Rounding").
struct NormBoundedProduct {
  DualQuaternion<double> value;
  double real_norm = 0.0, dual_norm = 0.0;    // ≥ ‖exact.real‖, ‖exact.dual‖
  double real_error = 0.0, dual_error = 0.0;  // ≥ ‖value.real − exact.real‖, dual alike

  friend NormBoundedProduct operator*(const NormBoundedProduct& a, const NormBoundedProduct& b) {
    // A component of a real part sums 4 products (γ₄ of their magnitudes, which sum to
    // at most ‖a.real‖‖b.real‖ by Cauchy–Schwarz), of a dual part 8 (γ₅); over the 4
    // components the 2-norm is at most twice that. The computed operands' norms are at
    // most the exact ones' plus their errors. The bounds' own roundings: each formula
    // below rounds a term at most 12 times, and (1 + 16u) outweighs that and its own
    // rounding. An underflowed result is off by at most 2⁻¹⁰⁷⁵ absolute, and a product
    // has fewer than 128 operations: 2⁻¹⁰⁰⁰ covers them, and keeps the bounds normal.
    constexpr double gamma4 = 4 * kUnitRoundoff / (1 - 4 * kUnitRoundoff);
    constexpr double gamma5 = 5 * kUnitRoundoff / (1 - 5 * kUnitRoundoff);
    constexpr double up = 1 + 16 * kUnitRoundoff, underflow = 0x1p-1000;
    const double ar = a.real_norm + a.real_error, ad = a.dual_norm + a.dual_error;
    const double br = b.real_norm + b.real_error, bd = b.dual_norm + b.dual_error;
    NormBoundedProduct p;
    p.value = a.value * b.value;
    p.real_norm = a.real_norm * b.real_norm * up;
    p.dual_norm = (a.real_norm * b.dual_norm + a.dual_norm * b.real_norm) * up;
    p.real_error = (a.real_error * br + a.real_norm * b.real_error + 2 * gamma4 * ar * br) * up + underflow;
    p.dual_error = (a.real_error * bd + a.real_norm * b.dual_error + a.dual_error * br + a.dual_norm * b.real_error +
                    2 * gamma5 * (ar * bd + ad * br)) * up + underflow;
    return p;
  }
};

// Factor f as a NormBoundedProduct: a constant within its radius (whose 1-norm bounds the
// 2-norm of its error), a joint at `v` exactly.
NormBoundedProduct BoundedFactor(const LoopFactor& f, double v, Monomial far_charts) {
  NormBoundedProduct g;
  g.value = FactorAt(f, v, far_charts);
  if (f.kind == LoopFactor::Kind::kConstant) {
    const Quaternion<double>& rr = f.radius.real;
    const Quaternion<double>& rd = f.radius.dual;
    g.real_error = (rr.w + rr.x + rr.y + rr.z) * (1 + 4 * kUnitRoundoff);
    g.dual_error = (rd.w + rd.x + rd.y + rd.z) * (1 + 4 * kUnitRoundoff);
  }
  g.real_norm = NormUp(g.value.real) + g.real_error;
  g.dual_norm = NormUp(g.value.dual) + g.dual_error;
  return g;
}

}  // namespace

template <typename T>
std::vector<DualQuaternion<T>> LoopClosure::EvaluateCorners(std::span<const T> lo,
                                                            std::span<const T> hi,
                                                            Monomial far_charts) const {
  const DualQuaternion<T> one{{T(1.0), T(0.0), T(0.0), T(0.0)}, {T(0.0), T(0.0), T(0.0), T(0.0)}};
  return CornerProducts(factors_, variables_, one, [&](const LoopFactor& f, int side) {
    return side < 0 ? ConstantAs<T>(f) : FactorAt(f, side ? hi[f.variable] : lo[f.variable], far_charts);
  });
}

namespace {

// The identity, exact.
NormBoundedProduct BoundedOne() {
  NormBoundedProduct one;
  one.value = {{1, 0, 0, 0}, {0, 0, 0, 0}};
  one.real_norm = 1;
  return one;
}

// A part's error-norm bound bounds each of its four components.
LoopClosure::BoundedProduct PerComponent(const NormBoundedProduct& p) {
  LoopClosure::BoundedProduct out{p.value, {}};
  for (int c = 0; c < 8; ++c) out.error.component(c) = c < 4 ? p.real_error : p.dual_error;
  return out;
}

}  // namespace

LoopClosure::BoundedProduct LoopClosure::EvaluateBounded(std::span<const double> x, Monomial far_charts) const {
  NormBoundedProduct product = BoundedOne();
  for (const LoopFactor& f : factors_) {
    product = product * BoundedFactor(f, f.variable >= 0 ? x[f.variable] : 0.0, far_charts);
  }
  return PerComponent(product);
}

std::vector<LoopClosure::BoundedProduct> LoopClosure::EvaluateCornersBounded(std::span<const double> lo,
                                                                              std::span<const double> hi,
                                                                              Monomial far_charts) const {
  std::vector<BoundedProduct> out(size_t{1} << std::popcount(variables_));
  ForEachCornerProduct(
      factors_, variables_, BoundedOne(),
      [&](const LoopFactor& f, int side) {
        return BoundedFactor(f, side < 0 ? 0.0 : side ? hi[f.variable] : lo[f.variable], far_charts);
      },
      [&](size_t c, const NormBoundedProduct& p) { out[c] = PerComponent(p); });
  return out;
}

void LoopClosure::EvaluateWithGradient(std::span<const double> x, Monomial far_charts,
                                       DualQuaternion<double>* value,
                                       std::vector<DualQuaternion<double>>* gradient) const {
  const DualQuaternion<double> one{{1, 0, 0, 0}, {0, 0, 0, 0}};
  const size_t n = factors_.size();
  std::vector<DualQuaternion<double>> at(n), suffix(n + 1);
  for (size_t i = 0; i < n; ++i) {
    at[i] = FactorAt(factors_[i], factors_[i].variable >= 0 ? x[factors_[i].variable] : 0.0, far_charts);
  }
  suffix[n] = one;
  for (size_t i = n; i-- > 0;) suffix[i] = at[i] * suffix[i + 1];
  if (value) *value = suffix[0];
  gradient->assign(x.size(), DualQuaternion<double>{{0, 0, 0, 0}, {0, 0, 0, 0}});
  DualQuaternion<double> prefix = one;
  for (size_t i = 0; i < n; ++i) {
    const LoopFactor& f = factors_[i];
    if (f.kind != LoopFactor::Kind::kConstant) {
      // The factor is affine in its variable: its derivative is the factor at 1 minus at 0.
      const DualQuaternion<double> a1 = FactorAt(f, 1.0, far_charts), a0 = FactorAt(f, 0.0, far_charts);
      const DualQuaternion<double> d{a1.real - a0.real, a1.dual - a0.dual};
      (*gradient)[static_cast<size_t>(f.variable)] = prefix * d * suffix[i + 1];
    }
    prefix = prefix * at[i];
  }
}

void LoopClosure::EvaluateGradientBounded(std::span<const double> x, Monomial far_charts, BoundedProduct* value,
                                          std::vector<BoundedProduct>* gradient) const {
  const size_t n = factors_.size();
  // Reused per thread: Krawczyk's test evaluates this per phase-2 box and certificate.
  thread_local std::vector<NormBoundedProduct> at, suffix;
  at.resize(n);
  suffix.resize(n + 1);
  for (size_t i = 0; i < n; ++i) {
    at[i] = BoundedFactor(factors_[i], factors_[i].variable >= 0 ? x[factors_[i].variable] : 0.0, far_charts);
  }
  suffix[n] = BoundedOne();
  for (size_t i = n; i-- > 0;) suffix[i] = at[i] * suffix[i + 1];
  if (value) *value = PerComponent(suffix[0]);
  gradient->assign(x.size(), BoundedProduct{});
  NormBoundedProduct prefix = BoundedOne();
  for (size_t i = 0; i < n; ++i) {
    const LoopFactor& f = factors_[i];
    if (f.kind != LoopFactor::Kind::kConstant) {
      // The factor is affine in its variable; its derivative (the factor at 1 minus at 0:
      // k, −1 or ε k / 2) is exact.
      const DualQuaternion<double> a1 = FactorAt(f, 1.0, far_charts), a0 = FactorAt(f, 0.0, far_charts);
      NormBoundedProduct d;
      d.value = {a1.real - a0.real, a1.dual - a0.dual};
      d.real_norm = NormUp(d.value.real);
      d.dual_norm = NormUp(d.value.dual);
      (*gradient)[static_cast<size_t>(f.variable)] = PerComponent(prefix * d * suffix[i + 1]);
    }
    prefix = prefix * at[i];
  }
}

namespace {

// Bounds on the 2-norms of a dual quaternion's real and dual parts. Norms multiply, so
// the product of bounds bounds the product: ‖(ab)_real‖ ≤ ‖a_r‖‖b_r‖ and ‖(ab)_dual‖ ≤
// ‖a_r‖‖b_d‖ + ‖a_d‖‖b_r‖, whatever the order of the factors. Computed in double on
// nonnegative numbers: three roundings at most, which (1 + 8u) outweighs; 2⁻¹⁰⁰⁰ covers
// underflow.
struct NormPair {
  double real = 0.0, dual = 0.0;
  friend NormPair operator*(NormPair a, NormPair b) {
    constexpr double up = 1 + 8 * kUnitRoundoff, underflow = 0x1p-1000;
    return {a.real * b.real * up + underflow, (a.real * b.dual + a.dual * b.real) * up + underflow};
  }
};

}  // namespace

std::vector<std::array<double, 2>> LoopClosure::SecondDerivativeBounds(std::span<const double> lo,
                                                                       std::span<const double> hi,
                                                                       Monomial far_charts) const {
  const size_t size = lo.size();
  std::vector<std::array<double, 2>> out(size * size, {0.0, 0.0});
  const size_t n = factors_.size();
  // Each factor's norms anywhere in the box, and its derivative's (exact; zero for a
  // constant). Reused per thread, as in EvaluateGradientBounded.
  thread_local std::vector<NormPair> factor, derivative, suffix;
  factor.assign(n, NormPair{});
  derivative.assign(n, NormPair{});
  for (size_t i = 0; i < n; ++i) {
    const LoopFactor& f = factors_[i];
    switch (f.kind) {
      case LoopFactor::Kind::kConstant: {
        const NormBoundedProduct g = BoundedFactor(f, 0.0, far_charts);  // its norms include the radius
        factor[i] = {g.real_norm, g.dual_norm};
        break;
      }
      case LoopFactor::Kind::kRotationZ: {  // 1 + t k or k − t: norm √(1 + t²); derivative k or −1
        const double m = std::max(std::abs(lo[f.variable]), std::abs(hi[f.variable]));
        factor[i] = {NormUp({1.0, 0.0, 0.0, m}), 0.0};
        derivative[i] = {1.0, 0.0};
        break;
      }
      case LoopFactor::Kind::kTranslationZ: {  // 1 + ε (d/2) k; derivative ε k / 2
        const double m = std::max(std::abs(lo[f.variable]), std::abs(hi[f.variable]));
        factor[i] = {1.0, 0.5 * m * (1 + kUnitRoundoff) + 0x1p-1000};
        derivative[i] = {0.0, 0.5};
        break;
      }
    }
  }
  suffix.resize(n + 1);
  suffix[n] = {1.0, 0.0};
  for (size_t i = n; i-- > 0;) suffix[i] = factor[i] * suffix[i + 1];
  NormPair prefix{1.0, 0.0};
  for (size_t p = 0; p < n; ++p) {
    const LoopFactor& f = factors_[p];
    if (f.kind != LoopFactor::Kind::kConstant) {
      // ∂²P/∂x_p∂x_q: both factors replaced by their derivatives.
      NormPair run = prefix * derivative[p];
      for (size_t q = p + 1; q < n; ++q) {
        const LoopFactor& g = factors_[q];
        if (g.kind != LoopFactor::Kind::kConstant) {
          const NormPair b = run * derivative[q] * suffix[q + 1];
          const size_t i = static_cast<size_t>(f.variable), j = static_cast<size_t>(g.variable);
          out[i * size + j] = out[j * size + i] = {b.real, b.dual};
        }
        run = run * factor[q];
      }
    }
    prefix = prefix * factor[p];
  }
  return out;
}

template DualQuaternion<double> LoopClosure::Evaluate(std::span<const double>, Monomial) const;
template DualQuaternion<Interval> LoopClosure::Evaluate(std::span<const Interval>,
                                                        Monomial) const;
template std::vector<DualQuaternion<double>> LoopClosure::EvaluateCorners(
    std::span<const double>, std::span<const double>, Monomial) const;
template std::vector<DualQuaternion<Interval>> LoopClosure::EvaluateCorners(
    std::span<const Interval>, std::span<const Interval>, Monomial) const;

DualQuaternion<double> ConstantMagnitude(const DualQuaternion<double>& constant, const DualQuaternion<double>& radius,
                                         double gamma) {
  DualQuaternion<double> m = Abs(constant);
  for (int c = 0; c < 8; ++c) {
    const double r = radius.component(c);
    if (r > 0) m.component(c) += r / gamma * (1 + 4 * kUnitRoundoff);
  }
  return m;
}

DualQuaternion<MultiAffinePolynomial> LoopClosure::Expand() const {
  return ExpandFactors(factors_, false, 1.0);
}

double LoopClosure::ExpansionRounding() const {
  const double k = 17.0 * static_cast<double>(factors_.size()) + 4;
  return 1.01 * k * kUnitRoundoff / (1 - k * kUnitRoundoff);
}

DualQuaternion<MultiAffinePolynomial> LoopClosure::ExpandMagnitudes() const {
  return ExpandFactors(factors_, true, ExpansionRounding());
}

DualQuaternion<double> ConstantRotationZ(double theta) {
  return {{std::cos(theta / 2), 0, 0, std::sin(theta / 2)}, {}};
}

DualQuaternion<double> ConstantRotationX(double alpha) {
  return {{std::cos(alpha / 2), std::sin(alpha / 2), 0, 0}, {}};
}

DualQuaternion<double> ConstantTranslation(double x, double y, double z) {
  return {{1, 0, 0, 0}, {0, x / 2, y / 2, z / 2}};
}

}  // namespace constraint

namespace constraint {

bool VanishesWithinRounding(const MultiAffinePolynomial& p, const MultiAffinePolynomial& magnitudes,
                            double gamma) {
  for (const auto& term : p.terms()) {
    if (std::abs(term.coefficient) > gamma * std::abs(magnitudes.Coefficient(term.monomial))) {
      return false;
    }
  }
  return true;
}

DualQuaternion<double> RoundingRadius(const DualQuaternion<double>& g, double ulps) {
  DualQuaternion<double> r;
  for (int c = 0; c < 8; ++c) {
    const double v = std::abs(g.component(c));
    r.component(c) = v == 0 ? 0.0 : ulps * (std::nextafter(v, INFINITY) - v);
  }
  return r;
}

void AppendConstant(std::vector<LoopFactor>* factors, const DualQuaternion<double>& g,
                    const DualQuaternion<double>& radius) {
  if (factors->empty() || factors->back().kind != LoopFactor::Kind::kConstant) {
    factors->push_back({LoopFactor::Kind::kConstant, g, -1, radius});
    return;
  }
  LoopFactor& last = factors->back();
  LoopFactor next{LoopFactor::Kind::kConstant, g, -1, radius};
  const DualQuaternion<Interval> product = ConstantAs<Interval>(last) * ConstantAs<Interval>(next);
  for (int c = 0; c < 8; ++c) {
    const Interval& v = product.component(c);
    const double mid = v.lo() + (v.hi() - v.lo()) / 2;
    last.constant.component(c) = mid;
    const double r = std::max(v.hi() - mid, mid - v.lo());
    last.radius.component(c) = r == 0 ? 0.0 : std::nextafter(r, INFINITY);
  }
}

}  // namespace constraint
