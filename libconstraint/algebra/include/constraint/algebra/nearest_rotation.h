#ifndef CONSTRAINT_ALGEBRA_NEAREST_ROTATION_H_
#define CONSTRAINT_ALGEBRA_NEAREST_ROTATION_H_

#include <Eigen/Core>

namespace constraint {

/// The rotation nearest to `m` in the Frobenius norm (polar decomposition by SVD,
/// with the sign fixed so the determinant is +1).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m);

/// `transform` with its rotation block replaced by the nearest rotation and its last
/// row set to (0, 0, 0, 1); `*change` (if given) receives the largest entry change.
Eigen::Matrix4d NearestRigidTransform(const Eigen::Matrix4d& transform, double* change = nullptr);

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_NEAREST_ROTATION_H_
