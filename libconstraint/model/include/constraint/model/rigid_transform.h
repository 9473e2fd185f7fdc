#ifndef CONSTRAINT_MODEL_RIGID_TRANSFORM_H_
#define CONSTRAINT_MODEL_RIGID_TRANSFORM_H_

#include <Eigen/Core>

namespace constraint {

/// The inverse of a rigid transform [R t; 0 1]: [Rᵀ −Rᵀt; 0 1], exact up to rounding
/// and cheaper than a general inverse. @pre the rotation block is orthonormal.
inline Eigen::Matrix4d RigidInverse(const Eigen::Matrix4d& m) {
  Eigen::Matrix4d inv = Eigen::Matrix4d::Identity();
  inv.topLeftCorner<3, 3>() = m.topLeftCorner<3, 3>().transpose();
  inv.topRightCorner<3, 1>() = -m.topLeftCorner<3, 3>().transpose() * m.topRightCorner<3, 1>();
  return inv;
}

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_RIGID_TRANSFORM_H_
