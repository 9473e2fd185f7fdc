#include "constraint/analyze/placement.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "constraint/model/rigid_transform.h"

namespace constraint {
namespace {

}  // namespace

double PlacementDistance(std::span<const Eigen::Matrix4d> a, std::span<const Eigen::Matrix4d> b,
                         double length_scale) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    sum += (a[i].topRightCorner<3, 1>() - b[i].topRightCorner<3, 1>()).squaredNorm();
    const Eigen::Matrix3d relative =
        a[i].topLeftCorner<3, 3>().transpose() * b[i].topLeftCorner<3, 3>();
    const double cosine = std::clamp((relative.trace() - 1) / 2, -1.0, 1.0);
    const double angle = std::acos(cosine);
    sum += length_scale * length_scale * angle * angle;
  }
  return std::sqrt(sum);
}

double CharacteristicLength(const Assembly& assembly) {
  double length = 0.0;
  for (const Joint& j : assembly.joints()) {
    length = std::max({length, j.frame_a.origin.norm(), j.frame_b.origin.norm()});
  }
  return length > 0 ? length : 1.0;
}

std::vector<double> JointValuesFromPlacements(const Assembly& assembly,
                                              std::span<const Eigen::Matrix4d> poses) {
  std::vector<double> values;
  for (size_t j = 0; j < assembly.joints().size(); ++j) {
    const Joint& joint = assembly.joints()[j];
    const Eigen::Matrix4d m = RigidInverse(joint.frame_a.Transform()) *
                              RigidInverse(poses[assembly.BodyA(static_cast<int>(j))]) *
                              poses[assembly.BodyB(static_cast<int>(j))] * joint.frame_b.Transform();
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = m.topRightCorner<3, 1>();
    const double about_z = std::atan2(r(1, 0), r(0, 0));
    switch (joint.type) {
      case JointType::kRevolute:
        values.push_back(about_z);
        break;
      case JointType::kPrismatic:
        values.push_back(t.z());
        break;
      case JointType::kCylindrical:
        values.push_back(about_z);
        values.push_back(t.z());
        break;
      case JointType::kUniversal: {
        // Rz(a) Ry(b): third row is (−sin b, 0, cos b); first two of the second column
        // are (−sin a, cos a).
        values.push_back(std::atan2(-r(0, 1), r(1, 1)));
        values.push_back(std::atan2(-r(2, 0), r(2, 2)));
        break;
      }
      case JointType::kSpherical: {
        // Rz(a) Ry(b) Rx(c), the Z-Y-X angles.
        values.push_back(std::atan2(r(1, 0), r(0, 0)));
        values.push_back(std::atan2(-r(2, 0), std::hypot(r(2, 1), r(2, 2))));
        values.push_back(std::atan2(r(2, 1), r(2, 2)));
        break;
      }
      case JointType::kPlanar: {
        // Rz(θ) T(x, y, 0): the translation is Rz(θ) (x, y, 0).
        const double c = std::cos(about_z), s = std::sin(about_z);
        values.push_back(about_z);
        values.push_back(c * t.x() + s * t.y());
        values.push_back(-s * t.x() + c * t.y());
        break;
      }
      case JointType::kFixed:
        break;
    }
  }
  return values;
}

}  // namespace constraint
