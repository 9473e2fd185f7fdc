#ifndef CONSTRAINT_TESTS_MODEL_COMPOUND_CONSTRAINTS_H_
#define CONSTRAINT_TESTS_MODEL_COMPOUND_CONSTRAINTS_H_

// What each compound joint constrains (README, "Assembly form", compound joints), written
// out on plain 4×4 matrices, and relative placements that satisfy it built by hand:
// what the tests compare the model's chains and the solver's poses against. Nothing here
// calls the code under test.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "constraint/model/compound_joint.h"
#include "motion_matrices.h"

namespace constraint::testing {

struct CompoundCase {
  CompoundJointType type;
  double distance = 0.0, offset = 0.0, angle = 0.0;
};

// The distance from point o to the line through c along unit u.
inline double LineDistance(const Eigen::Vector3d& o, const Eigen::Vector3d& c, const Eigen::Vector3d& u) {
  const Eigen::Vector3d d = o - c;
  return (d - d.dot(u) * u).norm();
}

/// The largest violation of the constraint between world frames wi (frame I, without the
/// offset) and wj (frame J), lengths divided by `size`.
inline double ConstraintResidual(const CompoundCase& c, const Mat4& wi, const Mat4& wj, double size) {
  const Eigen::Vector3d oi = wi.block<3, 1>(0, 3), oj = wj.block<3, 1>(0, 3);
  const Eigen::Vector3d zi = wi.block<3, 1>(0, 2), zj = wj.block<3, 1>(0, 2);
  const double along = (oj - oi).dot(zi);
  const double axis_parallel = zi.cross(zj).norm();  // 0 when z_J = ±z_I
  const double r = LineDistance(oj, oi, zi);
  double e = 0.0;
  auto len = [&](double v) { e = std::max(e, std::abs(v) / size); };
  auto ang = [&](double v) { e = std::max(e, std::abs(v)); };
  switch (c.type) {
    case CompoundJointType::kRevRev: ang(axis_parallel), len(r - c.distance), len(along); break;
    case CompoundJointType::kRevCyl: ang(axis_parallel), len(r - c.distance); break;
    case CompoundJointType::kCylSph: len(r - c.distance); break;
    case CompoundJointType::kSphSph: len((oj - oi).norm() - c.distance); break;
    case CompoundJointType::kPointInLine: len(r); break;
    case CompoundJointType::kPointInPlane: len(along - c.offset); break;
    case CompoundJointType::kLineInPlane: len(along - c.offset), ang(zi.dot(zj)); break;
    case CompoundJointType::kPlanarOffset: len(along - c.offset), ang(axis_parallel); break;
    case CompoundJointType::kParallelAxes: ang(axis_parallel); break;
    case CompoundJointType::kPerpendicular: ang(zi.dot(zj)); break;
    case CompoundJointType::kAngle: ang(zi.dot(zj) - std::cos(c.angle)); break;
    case CompoundJointType::kNoRotation: {
      // R_Iᵀ R_J is the identity or a half turn about one of I's axes: diagonal ±1.
      const Eigen::Matrix3d r3 = wi.topLeftCorner<3, 3>().transpose() * wj.topLeftCorner<3, 3>();
      for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) ang(i == k ? std::abs(r3(i, k)) - 1.0 : r3(i, k));
      }
      ang(r3.determinant() - 1.0);
      break;
    }
    case CompoundJointType::kConstantVelocity:  // OndselSolver's ConstantVelocityJoint
      len((oj - oi).norm());
      ang(wi.block<3, 1>(0, 0).dot(wj.block<3, 1>(0, 1)) + wi.block<3, 1>(0, 1).dot(wj.block<3, 1>(0, 0)));
      break;
  }
  return e;
}

inline Mat4 RandomRotation(std::mt19937& rng) {
  Mat4 m = RandomRigid(rng);
  m.topRightCorner<3, 1>().setZero();
  return m;
}

/// Frame J in frame I on the constant-velocity set: Rz(α)·Rx(β)·Rz(γ) with γ = α, or
/// γ = α + π (the other sheet). β = π is the straight position (z_J = −z_I).
inline Mat4 ConstantVelocityRelative(double alpha, double beta, bool other_sheet) {
  return RotZ(alpha) * RotX(beta) * RotZ(alpha + (other_sheet ? std::numbers::pi : 0.0));
}

/// A placement of frame J in frame I (without the offset) that satisfies the
/// constraint, built from the constraint's own description, lengths in units of `size`.
inline Mat4 SatisfyingRelative(const CompoundCase& c, std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> u(-1, 1), turn(-std::numbers::pi, std::numbers::pi);
  const double x = size * u(rng), y = size * u(rng), z = size * u(rng);
  const Mat4 flip = u(rng) < 0 ? RotX(std::numbers::pi) : Mat4::Identity();
  switch (c.type) {
    case CompoundJointType::kRevRev: return RotZ(turn(rng)) * Trans(c.distance, 0, 0) * RotZ(turn(rng)) * flip;
    case CompoundJointType::kRevCyl: return RotZ(turn(rng)) * Trans(c.distance, 0, z) * RotZ(turn(rng)) * flip;
    case CompoundJointType::kCylSph: return RotZ(turn(rng)) * Trans(c.distance, 0, z) * RandomRotation(rng);
    case CompoundJointType::kSphSph: {
      Eigen::Vector3d d(u(rng), u(rng), u(rng));
      d = c.distance * d.normalized();
      return Trans(d.x(), d.y(), d.z()) * RandomRotation(rng);
    }
    case CompoundJointType::kPointInLine: return Trans(0, 0, z) * RandomRotation(rng);
    case CompoundJointType::kPointInPlane: return Trans(x, y, c.offset) * RandomRotation(rng);
    case CompoundJointType::kLineInPlane:
      return Trans(x, y, c.offset) * RotZ(turn(rng)) * RotX(std::numbers::pi / 2) * RotZ(turn(rng));
    case CompoundJointType::kPlanarOffset: return Trans(x, y, c.offset) * RotZ(turn(rng)) * flip;
    case CompoundJointType::kParallelAxes: return Trans(x, y, z) * RotZ(turn(rng)) * flip;
    case CompoundJointType::kPerpendicular:
      return Trans(x, y, z) * RotZ(turn(rng)) * RotX(std::numbers::pi / 2) * RotZ(turn(rng));
    case CompoundJointType::kAngle:
      return Trans(x, y, z) * RotZ(turn(rng)) * RotX(c.angle) * RotZ(turn(rng));
    case CompoundJointType::kNoRotation: {
      const int axis = static_cast<int>(std::floor(2 * (u(rng) + 1))) % 4;  // 0..3
      const Mat4 half = axis == 0 ? Mat4::Identity() : axis == 1 ? RotX(std::numbers::pi)
                                                     : axis == 2 ? RotY(std::numbers::pi)
                                                                 : RotZ(std::numbers::pi);
      return Trans(x, y, z) * half;
    }
    case CompoundJointType::kConstantVelocity:
      // A01 + A10 of Rz(α)·Rx(β)·Rz(γ) is (1 − cos β)·sin(α − γ): γ = α or α + π.
      return ConstantVelocityRelative(turn(rng), turn(rng), u(rng) < 0);
  }
  return Mat4::Identity();
}

/// The degrees of freedom each compound leaves (README table), counted by hand:
/// 6 minus the independent scalar conditions of its definition.
inline int ExpectedFreedoms(const CompoundCase& c) {
  switch (c.type) {
    case CompoundJointType::kRevRev: return c.distance == 0 ? 1 : 2;      // 2 axis + 1 radius + 1 plane
    case CompoundJointType::kRevCyl: return c.distance == 0 ? 2 : 3;      // 2 axis + 1 radius
    case CompoundJointType::kCylSph: return c.distance == 0 ? 4 : 5;      // 1 radius (a line: 2)
    case CompoundJointType::kSphSph: return c.distance == 0 ? 3 : 5;      // 1 distance (a point: 3)
    case CompoundJointType::kPointInLine: return 4;
    case CompoundJointType::kPointInPlane: return 5;
    case CompoundJointType::kLineInPlane: return 4;
    case CompoundJointType::kPlanarOffset: return 3;
    case CompoundJointType::kParallelAxes: return 4;
    case CompoundJointType::kPerpendicular: return 5;
    case CompoundJointType::kAngle: return c.angle == 0 || c.angle == std::numbers::pi ? 4 : 5;
    case CompoundJointType::kNoRotation: return 3;
    case CompoundJointType::kConstantVelocity: return 2;  // 3 at a point + 1 on the axes
  }
  return -1;
}

/// One case per type, lengths in units of `size`, and the angles 0, 90°, 180° and a
/// random one for kAngle.
inline std::vector<CompoundCase> AllCases(double size, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 1.0), a(0.05, std::numbers::pi - 0.05);
  return {
      {CompoundJointType::kRevRev, size * u(rng)},
      {CompoundJointType::kRevCyl, size * u(rng)},
      {CompoundJointType::kCylSph, size * u(rng)},
      {CompoundJointType::kSphSph, size * u(rng)},
      {CompoundJointType::kSphSph, 0.0},
      {CompoundJointType::kPointInLine},
      {CompoundJointType::kPointInPlane, 0.0, -size * u(rng)},
      {CompoundJointType::kLineInPlane, 0.0, size * u(rng)},
      {CompoundJointType::kPlanarOffset, 0.0, size * u(rng)},
      {CompoundJointType::kParallelAxes},
      {CompoundJointType::kPerpendicular},
      {CompoundJointType::kAngle, 0.0, 0.0, 0.0},
      {CompoundJointType::kAngle, 0.0, 0.0, std::numbers::pi / 2},
      {CompoundJointType::kAngle, 0.0, 0.0, std::numbers::pi},
      {CompoundJointType::kAngle, 0.0, 0.0, a(rng)},
      {CompoundJointType::kNoRotation},
  };
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_MODEL_COMPOUND_CONSTRAINTS_H_
