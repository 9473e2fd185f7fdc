#ifndef CONSTRAINT_ALGEBRA_INTERVAL_H_
#define CONSTRAINT_ALGEBRA_INTERVAL_H_

#include <algorithm>
#include <cmath>
#include <limits>

namespace constraint {

/// The unit roundoff of double, u = 2⁻⁵³: a correctly rounded operation's relative error
/// is at most u. The rounding bounds computed outside interval arithmetic (γ_k =
/// k u / (1 − k u), docs/ARCHITECTURE.md, "Rounding") are written in it.
inline constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;

/// A closed interval [lo, hi] of reals with outward-rounded arithmetic.
///
/// Every operation returns an interval that contains the exact result of the
/// operation applied to any members of its operands: each computed bound is moved
/// about two units in the last place outward, which covers the (at most half-ulp)
/// error of a correctly rounded IEEE operation without changing the rounding mode. This is
/// what makes a sign decision on an interval a proof (Krawczyk's test, the closed forms
/// of phase 2).
/// Copyable value type.
class Interval {
 public:
  constexpr Interval() = default;
  constexpr Interval(double value) : lo_(value), hi_(value) {}  // NOLINT: exact point
  constexpr Interval(double lo, double hi) : lo_(lo), hi_(hi) {}

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  double mid() const { return 0.5 * (lo_ + hi_); }
  double radius() const { return 0.5 * (hi_ - lo_); }
  double mag() const { return std::max(std::abs(lo_), std::abs(hi_)); }
  bool Contains(double x) const { return lo_ <= x && x <= hi_; }
  bool IsPositive() const { return lo_ > 0.0; }
  bool IsNegative() const { return hi_ < 0.0; }
  bool IsExactZero() const { return lo_ == 0.0 && hi_ == 0.0; }

  // Adding an exact zero is exact (so structural zeros stay zero through sums).
  friend Interval operator+(Interval a, Interval b) {
    if (a.IsExactZero()) return b;
    if (b.IsExactZero()) return a;
    return {Down(a.lo_ + b.lo_), Up(a.hi_ + b.hi_)};
  }
  friend Interval operator-(Interval a, Interval b) {
    if (b.IsExactZero()) return a;
    if (a.IsExactZero()) return -b;
    return {Down(a.lo_ - b.hi_), Up(a.hi_ - b.lo_)};
  }
  friend Interval operator-(Interval a) { return {-a.hi_, -a.lo_}; }
  friend Interval operator*(Interval a, Interval b) {
    // An exact zero annihilates exactly (structural zeros of the formulation stay zero).
    if ((a.lo_ == 0.0 && a.hi_ == 0.0) || (b.lo_ == 0.0 && b.hi_ == 0.0)) return Interval(0.0);
    const double p1 = a.lo_ * b.lo_, p2 = a.lo_ * b.hi_, p3 = a.hi_ * b.lo_, p4 = a.hi_ * b.hi_;
    return {Down(std::min({p1, p2, p3, p4})), Up(std::max({p1, p2, p3, p4}))};
  }
  /// @pre b excludes 0 (the caller checks b.IsPositive() || b.IsNegative()).
  friend Interval operator/(Interval a, Interval b) {
    const double q1 = a.lo_ / b.lo_, q2 = a.lo_ / b.hi_, q3 = a.hi_ / b.lo_, q4 = a.hi_ / b.hi_;
    return {Down(std::min({q1, q2, q3, q4})), Up(std::max({q1, q2, q3, q4}))};
  }
  /// The square root of the interval's nonnegative part (sqrt is correctly rounded).
  /// @pre hi ≥ 0.
  friend Interval Sqrt(Interval a) {
    return {std::max(0.0, Down(std::sqrt(std::max(0.0, a.lo_)))), Up(std::sqrt(a.hi_))};
  }
  Interval& operator+=(Interval b) { return *this = *this + b; }
  Interval& operator-=(Interval b) { return *this = *this - b; }
  Interval& operator*=(Interval b) { return *this = *this * b; }

 private:
  // Outward rounding without changing the rounding mode: for a correctly rounded
  // result x of an exact value X, |X − x| ≤ 2⁻⁵³|x| (plus 2⁻¹⁰⁷⁵ when subnormal).
  // Moving x by 2⁻⁵¹|x| + 2⁻¹⁰⁷³ and rounding once more still lands beyond X: the
  // second rounding gives back at most 2⁻⁵³ of the 2⁻⁵¹ moved (about two ulps).
  static constexpr double kWiden = 0x1p-51;
  static constexpr double kTiny = 0x1p-1073;
  static double Down(double x) { return x - (std::abs(x) * kWiden + kTiny); }
  static double Up(double x) { return x + (std::abs(x) * kWiden + kTiny); }

  double lo_ = 0.0;
  double hi_ = 0.0;
};

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_INTERVAL_H_
