#include "constraint/system/loop_closure.h"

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

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;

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
Quaternion<P> MagnitudeProduct(const Quaternion<P>& a, const Quaternion<P>& b) {
  return {a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z,
          a.w * b.x + a.x * b.w + a.y * b.z + a.z * b.y,
          a.w * b.y + a.x * b.z + a.y * b.w + a.z * b.x,
          a.w * b.z + a.x * b.y + a.y * b.x + a.z * b.w};
}

DualQuaternion<P> MagnitudeProduct(const DualQuaternion<P>& a, const DualQuaternion<P>& b) {
  return {MagnitudeProduct(a.real, b.real),
          MagnitudeProduct(a.real, b.dual) + MagnitudeProduct(a.dual, b.real)};
}

// `gamma` is LoopClosure::ExpansionRounding, by which a constant's radius is divided
// in the magnitudes.
DualQuaternion<P> ExpandFactors(const std::vector<LoopFactor>& factors, bool magnitudes,
                                double gamma) {
  DualQuaternion<P> product{{P(1.0), P(), P(), P()}, {}};
  for (const LoopFactor& f : factors) {
    DualQuaternion<P> g;
    switch (f.kind) {
      case LoopFactor::Kind::kConstant:
        if (magnitudes) {
          g = Cast<P>(ConstantMagnitude(f.constant, f.radius, gamma));
        } else {
          g = Cast<P>(f.constant);
        }
        break;
      case LoopFactor::Kind::kRotationZ:
        g.real = {P(1.0), P(), P(), P::Variable(f.variable)};
        break;
      case LoopFactor::Kind::kTranslationZ:
        g.real = {P(1.0), P(), P(), P()};
        g.dual = {P(), P(), P(), P(0.5) * P::Variable(f.variable)};
        break;
    }
    product = magnitudes ? MagnitudeProduct(product, g) : product * g;
  }
  return product;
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

template <typename T>
struct CornerProduct {
  DualQuaternion<T> product;
  int corner;  // bits of the loop variables at hi
};

// The products of factors [begin, end) at every corner of their variables, breadth first.
// A run of constants is multiplied out once and folded into the next variable's two
// factors, so no partial product is multiplied by a constant except by the run after
// the last variable.
template <typename T>
std::vector<CornerProduct<T>> CornersOfRun(std::span<const LoopFactor> factors, Monomial loop_variables,
                                           std::span<const T> lo, std::span<const T> hi,
                                           Monomial far_charts) {
  const DualQuaternion<T> one{{T(1.0), T(0.0), T(0.0), T(0.0)}, {T(0.0), T(0.0), T(0.0), T(0.0)}};
  std::vector<CornerProduct<T>> partial = {{one, 0}};
  std::vector<CornerProduct<T>> next;
  DualQuaternion<T> constants = one;
  bool pending = false;
  for (const LoopFactor& f : factors) {
    if (f.kind == LoopFactor::Kind::kConstant) {
      constants = pending ? constants * ConstantAs<T>(f) : ConstantAs<T>(f);
      pending = true;
      continue;
    }
    // The corner bit of a variable is its rank among the loop's variables.
    const int bit = std::popcount(loop_variables & ((Monomial{1} << f.variable) - 1));
    DualQuaternion<T> at_lo = FactorAt(f, lo[f.variable], far_charts);
    DualQuaternion<T> at_hi = FactorAt(f, hi[f.variable], far_charts);
    if (pending) {
      at_lo = constants * at_lo;
      at_hi = constants * at_hi;
      pending = false;
    }
    next.clear();
    for (const CornerProduct<T>& p : partial) {
      next.push_back({p.product * at_lo, p.corner});
      next.push_back({p.product * at_hi, p.corner | 1 << bit});
    }
    partial.swap(next);
  }
  if (pending) {
    for (CornerProduct<T>& p : partial) p.product = p.product * constants;
  }
  return partial;
}

}  // namespace

template <typename T>
std::vector<DualQuaternion<T>> LoopClosure::EvaluateCorners(std::span<const T> lo,
                                                            std::span<const T> hi,
                                                            Monomial far_charts) const {
  // Split in the middle of the variables: each half's 2^(n/2) corner products, then one
  // product per corner, instead of the constants after the middle applied to every
  // corner of the first half. With Interval every product encloses the exact one, so
  // grouping the factors otherwise keeps the enclosure.
  const int n = std::popcount(variables_);
  size_t split = 0;
  for (int seen = 0; split < factors_.size(); ++split) {
    if (factors_[split].kind == LoopFactor::Kind::kConstant) continue;
    if (seen++ == n / 2) break;
  }
  const std::span<const LoopFactor> all(factors_);
  const std::vector<CornerProduct<T>> left =
      CornersOfRun<T>(all.first(split), variables_, lo, hi, far_charts);
  const std::vector<CornerProduct<T>> right =
      CornersOfRun<T>(all.subspan(split), variables_, lo, hi, far_charts);
  std::vector<DualQuaternion<T>> corners(left.size() * right.size());
  for (const CornerProduct<T>& a : left) {
    for (const CornerProduct<T>& b : right) {
      corners[static_cast<size_t>(a.corner | b.corner)] = a.product * b.product;
    }
  }
  return corners;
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
