#include "constraint/algebra/dual_quaternion.h"

#include <cmath>

#include <Eigen/Geometry>

#include "constraint/algebra/interval.h"

namespace constraint {

DualQuaternion<double> DualQuaternionFromTransform(const Eigen::Matrix4d& transform) {
  const Eigen::Quaterniond q(Eigen::Matrix3d(transform.topLeftCorner<3, 3>()));
  Quaternion<double> r{q.w(), q.x(), q.y(), q.z()};
  if (r.w < 0) r = {-r.w, -r.x, -r.y, -r.z};
  const Quaternion<double> p{0.0, 0.5 * transform(0, 3), 0.5 * transform(1, 3),
                             0.5 * transform(2, 3)};
  return {r, p * r};
}

DualQuaternion<double> DualQuaternionFromTransform(const Eigen::Matrix4d& transform,
                                                   DualQuaternion<double>* radius) {
  DualQuaternion<double> g = DualQuaternionFromTransform(transform);
  const Quaternion<Interval> p{Interval(0.0), Interval(0.5 * transform(0, 3)),
                               Interval(0.5 * transform(1, 3)), Interval(0.5 * transform(2, 3))};
  const Quaternion<Interval> r{Interval(g.real.w), Interval(g.real.x), Interval(g.real.y),
                               Interval(g.real.z)};
  const DualQuaternion<Interval> enclosure{r, p * r};
  *radius = {};
  for (int c = 4; c < 8; ++c) {  // the computed dual part lies in the enclosure
    const Interval& v = enclosure.component(c);
    const double mid = g.component(c);
    const double r_c = std::max(v.hi() - mid, mid - v.lo());
    radius->component(c) = r_c > 0 ? std::nextafter(r_c, INFINITY) : 0.0;
  }
  return g;
}

Eigen::Matrix4d TransformFromDualQuaternion(const DualQuaternion<double>& g) {
  const Quaternion<double>& r = g.real;
  const double norm2 = r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z;
  const Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
  // dual = ½ p r  ⇒  p = 2 dual r* / |r|².
  const Quaternion<double> p = g.dual * r.Conjugate();
  m(0, 3) = 2.0 * p.x / norm2;
  m(1, 3) = 2.0 * p.y / norm2;
  m(2, 3) = 2.0 * p.z / norm2;
  return m;
}

}  // namespace constraint
