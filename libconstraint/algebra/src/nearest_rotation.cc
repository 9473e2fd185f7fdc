#include "constraint/algebra/nearest_rotation.h"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace constraint {

Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Eigen::Matrix4d NearestRigidTransform(const Eigen::Matrix4d& transform, double* change) {
  Eigen::Matrix4d out = transform;
  out.topLeftCorner<3, 3>() = NearestRotation(transform.topLeftCorner<3, 3>());
  out.row(3) << 0, 0, 0, 1;
  if (change) *change = (out - transform).cwiseAbs().maxCoeff();
  return out;
}

}  // namespace constraint
