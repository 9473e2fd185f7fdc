#include "constraint/host/mates.h"

#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace constraint {
namespace {

StatusOr<Frame> FrameOf(const MateFeature& f, bool flip, const std::string& where) {
  if (f.part.empty()) return Status::Error(where + ".part: empty");
  if (!f.point.allFinite()) return Status::Error(where + ".point: not finite");
  if (!f.direction.allFinite() || f.direction.stableNorm() == 0) {
    return Status::Error(where + ".direction: zero or not finite");
  }
  Frame frame;
  frame.origin = f.point;
  frame.z = f.direction.normalized() * (flip ? -1.0 : 1.0);
  if (f.reference) {
    const Eigen::Vector3d r = *f.reference;
    if (!r.allFinite() || r.stableNorm() == 0) return Status::Error(where + ".reference: zero or not finite");
    const Eigen::Vector3d x = r - r.dot(frame.z) * frame.z;
    if (x.norm() < 1e-6 * r.norm()) return Status::Error(where + ".reference: parallel to the direction");
    frame.x = x.normalized();
  } else {
    frame.x = PerpendicularTo(frame.z);
  }
  return frame;
}

}  // namespace

StatusOr<Joint> JointFromMate(const Mate& mate) {
  const std::string where = fmt::format("mate '{}'", mate.name);
  if (mate.name.empty()) return Status::Error("mate: name: empty");
  Joint joint;
  joint.name = mate.name;
  joint.body_a = mate.a.part;
  joint.body_b = mate.b.part;
  bool needs_reference = false;
  switch (mate.kind) {
    case MateKind::kConcentricCoincident: joint.type = JointType::kRevolute; break;
    case MateKind::kConcentric: joint.type = JointType::kCylindrical; break;
    case MateKind::kCoincidentPlanes: joint.type = JointType::kPlanar; break;
    case MateKind::kSlider:
      joint.type = JointType::kPrismatic;
      needs_reference = true;
      break;
    case MateKind::kBall: joint.type = JointType::kSpherical; break;
    case MateKind::kFastened:
      joint.type = JointType::kFixed;
      needs_reference = true;
      break;
  }
  if (needs_reference && (!mate.a.reference || !mate.b.reference)) {
    return Status::Error(where + ": reference: a " + std::string(JointTypeName(joint.type)) +
                         " mate fixes the orientation about its axis, so both features need a "
                         "reference direction");
  }
  // B's frame is flipped when the directions oppose: so the joint's frames coincide.
  const bool flip = mate.alignment == MateAlignment::kAntiAligned ||
                    (mate.alignment == MateAlignment::kDefault &&
                     mate.kind == MateKind::kCoincidentPlanes);
  StatusOr<Frame> fa = FrameOf(mate.a, false, where + ": a");
  if (!fa.ok()) return fa.status();
  StatusOr<Frame> fb = FrameOf(mate.b, flip, where + ": b");
  if (!fb.ok()) return fb.status();
  joint.frame_a = *fa;
  joint.frame_b = *fb;
  return joint;
}

}  // namespace constraint
