// Conversions between Eigen and OpenCASCADE types, shared by the plugin's sources.
#ifndef CONSTRAINT_STEP_SRC_OCCT_CONVERT_H_
#define CONSTRAINT_STEP_SRC_OCCT_CONVERT_H_

#include <Eigen/Core>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>
#include <gp_Trsf.hxx>
#include <gp_Vec.hxx>

namespace constraint::step::internal {

inline Eigen::Matrix4d ToMatrix(const gp_Trsf& t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = t.Value(r + 1, c + 1);
  }
  return m;
}

/// @pre m is rigid (gp_Trsf::SetValues throws Standard_ConstructionError otherwise).
inline gp_Trsf ToTrsf(const Eigen::Matrix4d& m) {
  gp_Trsf t;
  t.SetValues(m(0, 0), m(0, 1), m(0, 2), m(0, 3), m(1, 0), m(1, 1), m(1, 2), m(1, 3), m(2, 0),
              m(2, 1), m(2, 2), m(2, 3));
  return t;
}

inline Eigen::Vector3d ToVector(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
inline Eigen::Vector3d ToVector(const gp_Dir& d) { return {d.X(), d.Y(), d.Z()}; }
inline Eigen::Vector3d ToVector(const gp_Vec& v) { return {v.X(), v.Y(), v.Z()}; }

/// The inverse of a rigid transform.
inline Eigen::Matrix4d RigidInverse(const Eigen::Matrix4d& m) {
  Eigen::Matrix4d inv = Eigen::Matrix4d::Identity();
  inv.topLeftCorner<3, 3>() = m.topLeftCorner<3, 3>().transpose();
  inv.topRightCorner<3, 1>() = -(m.topLeftCorner<3, 3>().transpose() * m.topRightCorner<3, 1>());
  return inv;
}

}  // namespace constraint::step::internal

#endif  // CONSTRAINT_STEP_SRC_OCCT_CONVERT_H_
