#include "constraint/model/frame.h"

#include <cmath>

#include <Eigen/Geometry>

namespace constraint {

Eigen::Matrix4d Frame::Transform() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 1>(0, 0) = x;
  m.block<3, 1>(0, 1) = z.cross(x);
  m.block<3, 1>(0, 2) = z;
  m.block<3, 1>(0, 3) = origin;
  return m;
}

Frame Frame::FromTransform(const Eigen::Matrix4d& transform) {
  Frame f;
  f.x = transform.block<3, 1>(0, 0);
  f.z = transform.block<3, 1>(0, 2);
  f.origin = transform.block<3, 1>(0, 3);
  return f;
}

std::optional<std::string> FrameDefect(const Frame& frame) {
  if (!frame.origin.allFinite()) return "origin: expected finite numbers";
  if (!frame.x.allFinite()) return "x: expected finite numbers";
  if (!frame.z.allFinite()) return "z: expected finite numbers";
  // stableNorm: the squared norm of a finite axis may overflow or underflow a double.
  const double nz = frame.z.stableNorm(), nx = frame.x.stableNorm();
  if (nz == 0.0) return "z: the axis is zero";
  if (nx == 0.0) return "x: the axis is zero";
  const double cosine = (frame.x / nx).dot(frame.z / nz);
  if (std::abs(cosine) > 1e-6) return "x: not orthogonal to z";
  return std::nullopt;
}

Eigen::Vector3d PerpendicularTo(const Eigen::Vector3d& z) {
  const Eigen::Vector3d n = z / z.stableNorm();
  Eigen::Index least = 0;
  n.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d axis = Eigen::Vector3d::Unit(least);
  return (axis - axis.dot(n) * n).normalized();
}

Frame Normalized(const Frame& frame) {
  Frame f = frame;
  f.z /= f.z.stableNorm();
  f.x /= f.x.stableNorm();
  f.x = (f.x - f.x.dot(f.z) * f.z).normalized();
  return f;
}

}  // namespace constraint
