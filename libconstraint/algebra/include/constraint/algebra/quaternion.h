#ifndef CONSTRAINT_ALGEBRA_QUATERNION_H_
#define CONSTRAINT_ALGEBRA_QUATERNION_H_

namespace constraint {

/// A quaternion w + x i + y j + z k over a commutative ring T (double, Interval,
/// MultiAffinePolynomial). Hamilton's product: i² = j² = k² = ijk = -1.
/// Copyable value type; not necessarily of unit norm.
template <typename T>
struct Quaternion {
  T w{}, x{}, y{}, z{};

  friend Quaternion operator+(const Quaternion& a, const Quaternion& b) {
    return {a.w + b.w, a.x + b.x, a.y + b.y, a.z + b.z};
  }
  friend Quaternion operator-(const Quaternion& a, const Quaternion& b) {
    return {a.w - b.w, a.x - b.x, a.y - b.y, a.z - b.z};
  }
  friend Quaternion operator*(const Quaternion& a, const Quaternion& b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
  }
  Quaternion Conjugate() const { return {w, -x, -y, -z}; }
};

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_QUATERNION_H_
