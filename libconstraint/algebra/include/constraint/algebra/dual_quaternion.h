#ifndef CONSTRAINT_ALGEBRA_DUAL_QUATERNION_H_
#define CONSTRAINT_ALGEBRA_DUAL_QUATERNION_H_

#include <Eigen/Core>

#include "constraint/algebra/quaternion.h"

namespace constraint {

/// A dual quaternion q₁ + ε q₂ (ε² = 0) over a commutative ring T.
///
/// A rigid transform x ↦ R x + p with rotation quaternion r is represented, up to a
/// non-zero real factor, by r + ε ½ p r (thesis §2.1; r need not be unit, Eq. 2.2).
/// The product composes transforms in the order of 4×4 matrices: g₁ g₂ ↔ T₁ T₂.
/// Components are indexed 0..7 as 1, i, j, k, ε, εi, εj, εk.
template <typename T>
struct DualQuaternion {
  Quaternion<T> real, dual;

  friend DualQuaternion operator*(const DualQuaternion& a, const DualQuaternion& b) {
    return {a.real * b.real, a.real * b.dual + a.dual * b.real};
  }
  /// Quaternion conjugate of both parts, so g g* is real when g is on the Study quadric.
  DualQuaternion Conjugate() const { return {real.Conjugate(), dual.Conjugate()}; }

  const T& component(int index) const {
    const Quaternion<T>& q = index < 4 ? real : dual;
    switch (index % 4) {
      case 0: return q.w;
      case 1: return q.x;
      case 2: return q.y;
      default: return q.z;
    }
  }
  T& component(int index) {
    return const_cast<T&>(static_cast<const DualQuaternion&>(*this).component(index));
  }
};

/// The dual quaternion r + ε ½ p r of a 4×4 homogeneous transform, with r unit and
/// w ≥ 0. @pre the rotation block is orthonormal with determinant +1.
DualQuaternion<double> DualQuaternionFromTransform(const Eigen::Matrix4d& transform);

/// The same, with `radius` set to a bound on the rounding of each component: zero for
/// the real part r, which is taken to define the rotation (no double matrix is exactly
/// orthonormal; r's rotation is within rounding of the given block), and the rounding
/// of ½ p r for the dual part, so that the translation is the given one exactly.
DualQuaternion<double> DualQuaternionFromTransform(const Eigen::Matrix4d& transform,
                                                   DualQuaternion<double>* radius);

/// The 4×4 transform of a (possibly non-unit) dual quaternion on the Study quadric.
Eigen::Matrix4d TransformFromDualQuaternion(const DualQuaternion<double>& g);

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_DUAL_QUATERNION_H_
