// Joint candidates from coincident cylinders, planes and spheres of two parts.
#include "constraint/step/joint_inference.h"

#include <cmath>
#include <utility>

#include "constraint/step/part_features.h"
#include <Eigen/Geometry>

#include "occt_convert.h"

namespace constraint::step {

using internal::RigidInverse;

std::string_view FeatureMatchName(FeatureMatch match) {
  switch (match) {
    case FeatureMatch::kCoaxialCylinders: return "coaxial cylinders";
    case FeatureMatch::kCoincidentPlanes: return "coincident planes";
    case FeatureMatch::kConcentricSpheres: break;
  }
  return "concentric spheres";
}

StepJoint JointCandidate::ToJoint(std::string name) const {
  StepJoint joint;
  joint.name = std::move(name);
  joint.type = type;
  joint.a.part = part_a;
  joint.a.frame = frame_a;
  joint.b.part = part_b;
  joint.b.frame = frame_b;
  return joint;
}

namespace {

bool BoxesTouch(const FaceFeature& a, const FaceFeature& b, double tol) {
  return (a.box_min.array() <= b.box_max.array() + tol).all() &&
         (b.box_min.array() <= a.box_max.array() + tol).all();
}

double LineDistance(const Eigen::Vector3d& point, const Eigen::Vector3d& on_line,
                    const Eigen::Vector3d& unit_direction) {
  return (point - on_line).cross(unit_direction).norm();
}

// A frame in part coordinates from its world origin and axes.
Frame InPart(const Eigen::Vector3d& origin, const Eigen::Vector3d& z, const Eigen::Vector3d& x,
             const Eigen::Matrix4d& placement) {
  const Eigen::Matrix4d inv = RigidInverse(placement);
  const Eigen::Matrix3d r = inv.topLeftCorner<3, 3>();
  Frame f;
  f.origin = r * origin + inv.topRightCorner<3, 1>();
  f.z = (r * z).normalized();
  f.x = r * x;
  f.x = (f.x - f.x.dot(f.z) * f.z).normalized();
  return f;
}

// Candidates of one kind that describe the same joint: same parts, same line / plane /
// centre.
bool SameEntity(const JointCandidate& c, const FaceFeature& a, const std::vector<FaceFeature>& wa,
                double lin, double ang) {
  const FaceFeature& other = wa[c.face_a - 1];
  switch (c.match) {
    case FeatureMatch::kCoaxialCylinders:
      return other.direction.cross(a.direction).norm() <= ang &&
             LineDistance(a.point, other.point, other.direction) <= lin;
    case FeatureMatch::kCoincidentPlanes:
      return other.direction.dot(a.direction) >= 1 - ang * ang &&
             std::abs((a.point - other.point).dot(other.direction)) <= lin;
    case FeatureMatch::kConcentricSpheres: return (a.point - other.point).norm() <= lin;
  }
  return false;
}

}  // namespace

std::vector<JointCandidate> InferJoints(const StepAssembly& step, const InferenceOptions& options) {
  const double lin = options.linear_tolerance, ang = options.angular_tolerance;
  std::vector<std::vector<FaceFeature>> world(step.parts.size());
  for (size_t p = 0; p < step.parts.size(); ++p) {
    for (const FaceFeature& f : FaceFeatures(step.parts[p].shape)) {
      world[p].push_back(Transformed(f, step.parts[p].placement));
    }
  }
  std::vector<JointCandidate> candidates;
  for (size_t pa = 0; pa < step.parts.size(); ++pa) {
    for (size_t pb = pa + 1; pb < step.parts.size(); ++pb) {
      const size_t first = candidates.size();
      for (const FaceFeature& a : world[pa]) {
        for (const FaceFeature& b : world[pb]) {
          if (a.kind != b.kind || !BoxesTouch(a, b, lin)) continue;
          JointCandidate c;
          Eigen::Vector3d origin, z, x;
          if (a.kind == FaceKind::kCylinder && options.cylinders) {
            if (a.direction.cross(b.direction).norm() > ang) continue;
            if (LineDistance(b.point, a.point, a.direction) > lin) continue;
            // A common stretch of axis.
            const double along = (b.point - a.point).dot(a.direction);
            if (std::abs(along) > 0.5 * (a.length + b.length) + lin) continue;
            c.match = FeatureMatch::kCoaxialCylinders;
            c.type = JointType::kRevolute;
            z = a.direction;
            origin = a.point + 0.5 * along * z;
            x = a.x;
          } else if (a.kind == FaceKind::kPlane && options.planes) {
            if (a.direction.dot(b.direction) > -1 + ang * ang) continue;
            if (std::abs((b.point - a.point).dot(a.direction)) > lin) continue;
            c.match = FeatureMatch::kCoincidentPlanes;
            c.type = JointType::kPlanar;
            z = a.direction;
            origin = a.point;
            x = a.x;
          } else if (a.kind == FaceKind::kSphere && options.spheres) {
            if ((a.point - b.point).norm() > lin) continue;
            c.match = FeatureMatch::kConcentricSpheres;
            c.type = JointType::kSpherical;
            origin = a.point;
            z = a.direction;
            x = a.x;
          } else {
            continue;
          }
          bool duplicate = false;
          for (size_t k = first; k < candidates.size() && !duplicate; ++k) {
            duplicate = candidates[k].match == c.match && SameEntity(candidates[k], a, world[pa], lin, ang);
          }
          if (duplicate) continue;
          c.part_a = static_cast<int>(pa);
          c.part_b = static_cast<int>(pb);
          c.face_a = a.index;
          c.face_b = b.index;
          c.radius_a = a.radius;
          c.radius_b = b.radius;
          c.frame_a = InPart(origin, z, x, step.parts[pa].placement);
          c.frame_b = InPart(origin, z, x, step.parts[pb].placement);
          candidates.push_back(c);
        }
      }
    }
  }
  return candidates;
}

}  // namespace constraint::step
