#ifndef CONSTRAINT_ALGEBRA_RANGE_H_
#define CONSTRAINT_ALGEBRA_RANGE_H_

namespace constraint {

/// A closed range [lo, hi] of a joint variable (radians or length units).
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  double width() const { return hi - lo; }
  bool Contains(double x) const { return lo <= x && x <= hi; }
};

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_RANGE_H_
