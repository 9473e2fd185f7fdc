#ifndef CONSTRAINT_TESTS_MODEL_MOTION_MATRICES_H_
#define CONSTRAINT_TESTS_MODEL_MOTION_MATRICES_H_

// Plain 4×4 matrices of the joint definitions (README, "Assembly form"), written out with cos and sin,
// for tests to compare the model and the formulation against. Nothing here calls the
// code under test.

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "constraint/model/joint.h"

namespace constraint::testing {

using Mat4 = Eigen::Matrix4d;

/// A frame at (x, y, z) with its body's own axes.
inline Frame At(double x, double y = 0, double z = 0) {
  Frame f;
  f.origin = {x, y, z};
  return f;
}

inline Mat4 RotX(double a) {
  Mat4 m = Mat4::Identity();
  m(1, 1) = std::cos(a), m(1, 2) = -std::sin(a);
  m(2, 1) = std::sin(a), m(2, 2) = std::cos(a);
  return m;
}
inline Mat4 RotY(double a) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = std::cos(a), m(0, 2) = std::sin(a);
  m(2, 0) = -std::sin(a), m(2, 2) = std::cos(a);
  return m;
}
inline Mat4 RotZ(double a) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = std::cos(a), m(0, 1) = -std::sin(a);
  m(1, 0) = std::sin(a), m(1, 1) = std::cos(a);
  return m;
}
inline Mat4 Trans(double x, double y, double z) {
  Mat4 m = Mat4::Identity();
  m(0, 3) = x, m(1, 3) = y, m(2, 3) = z;
  return m;
}

/// The inverse of a rigid transform.
inline Mat4 RigidInverse(const Mat4& m) {
  Mat4 inv = Mat4::Identity();
  inv.topLeftCorner<3, 3>() = m.topLeftCorner<3, 3>().transpose();
  inv.topRightCorner<3, 1>() = -m.topLeftCorner<3, 3>().transpose() * m.topRightCorner<3, 1>();
  return inv;
}

/// Number of variables of each joint type (README, "Assembly form").
inline int VariableCount(JointType type) {
  switch (type) {
    case JointType::kRevolute: return 1;
    case JointType::kPrismatic: return 1;
    case JointType::kCylindrical: return 2;
    case JointType::kUniversal: return 2;
    case JointType::kSpherical: return 3;
    case JointType::kPlanar: return 3;
    case JointType::kFixed: return 0;
  }
  return -1;
}

/// Whether variable i of a joint type is a length (otherwise an angle).
inline bool IsLength(JointType type, int i) {
  return type == JointType::kPrismatic || (type == JointType::kCylindrical && i == 1) ||
         (type == JointType::kPlanar && i > 0);
}

/// M(q): Rz(θ) revolute, Tz(d) prismatic, Rz(θ)Tz(d) cylindrical, Rz(θ1)Ry(θ2) universal,
/// Rz(θ1)Ry(θ2)Rx(θ3) spherical, Rz(θ)T(x, y, 0) planar, identity fixed.
inline Mat4 Motion(JointType type, const std::vector<double>& q) {
  if (static_cast<int>(q.size()) != VariableCount(type)) throw std::logic_error("test: bad q");
  switch (type) {
    case JointType::kRevolute: return RotZ(q[0]);
    case JointType::kPrismatic: return Trans(0, 0, q[0]);
    case JointType::kCylindrical: return RotZ(q[0]) * Trans(0, 0, q[1]);
    case JointType::kUniversal: return RotZ(q[0]) * RotY(q[1]);
    case JointType::kSpherical: return RotZ(q[0]) * RotY(q[1]) * RotX(q[2]);
    case JointType::kPlanar: return RotZ(q[0]) * Trans(q[1], q[2], 0);
    case JointType::kFixed: return Mat4::Identity();
  }
  return Mat4::Identity();
}

/// A uniformly random rotation with a random translation in [-1, 1]³.
inline Mat4 RandomRigid(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  Mat4 m = Mat4::Identity();
  m.topLeftCorner<3, 3>() = q.toRotationMatrix();
  m.topRightCorner<3, 1>() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return m;
}

inline double MaxAbsDifference(const Mat4& a, const Mat4& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_MODEL_MOTION_MATRICES_H_
