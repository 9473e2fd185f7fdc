#ifndef CONSTRAINT_STEP_STEP_MECHANISM_H_
#define CONSTRAINT_STEP_STEP_MECHANISM_H_

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraint/model/assembly.h"
#include "constraint/model/compound_joint.h"
#include "constraint/model/frame.h"
#include "constraint/model/joint.h"
#include "constraint/status.h"
#include "constraint/step/step_assembly.h"

namespace constraint::step {

/// One side of a joint between STEP parts: the part and where on it the joint's frame is.
///
/// Exactly one of `frame` and `face` may be given; with neither, the frame is the other
/// side's frame where it lies in the file's placement.
struct JointEnd {
  int part = -1;                ///< Index in StepAssembly::parts.
  std::optional<Frame> frame;   ///< Explicit, in the part's coordinates.
  int face = 0;                 ///< A face feature (numbered from 1, see FaceFeatures); 0: none.
};

/// A joint between two STEP parts (the Joint of the assembly form, with ends on parts).
///
/// A face fixes only what its geometry fixes: a cylinder its axis line (revolute,
/// cylindrical, prismatic, universal), a plane its plane (planar), a sphere its centre
/// (spherical); any of them for a fixed joint. The rest of the frame is taken from the
/// other side where it lies in the file's placement: the origin slides along the axis
/// (in the plane) to the point nearest the other side's origin, the z axis takes the
/// sign nearer the other side's z, and x is the other side's x made perpendicular. So a
/// placement that already satisfies the joint is at q = 0. When both sides are faces,
/// side a keeps its feature's own frame and side b is fitted to it; when only side a is
/// a face, a is fitted to b.
struct StepJoint {
  std::string name;
  JointType type = JointType::kRevolute;
  JointEnd a, b;
  /// One per variable of JointVariables(type), or empty.
  std::vector<JointVariableSetting> variables;
  /// A compound joint (compound_joint.h) instead of the lower pair `type`: its type,
  /// number and slide bounds; its bodies and frames come from the ends. A face of any
  /// kind gives it its frame (a cylinder's axis, a plane's normal, a sphere's centre).
  std::optional<CompoundJoint> compound = std::nullopt;
};

/// An Assembly built from STEP parts: one body per part occurrence that is fixed or has
/// a joint, named after the part (its path when its name is not unique). The frames of
/// a fixed part are in world coordinates (the solver puts the ground at the world
/// frame); those of a moving part are in the part's coordinates, so a moving body's
/// pose is its part's world placement.
struct StepMechanism {
  Assembly assembly;
  /// Per body: its index in StepAssembly::parts; −1 for the virtual bodies of a
  /// compound joint.
  std::vector<int> body_parts;
  /// Per body: its world pose in the file's placement (a part's placement, the ground's
  /// identity, a virtual body where its chain meets the placement).
  std::vector<Eigen::Matrix4d> poses;
};

/// Builds the mechanism, with `couplings` between its joints (README, "Couplings"; by
/// joint name, checked as AssemblyBuilder::Build checks them). `fixed_parts` are indices in step.parts (at least one is
/// usual; with none, the poses of a part are relative to its first body). Errors are
/// one line naming the joint and the side: "joint 'A': b.face: face 3 of part 'crank'
/// is a plane, not a cylinder (a revolute joint needs a cylindrical face)".
StatusOr<StepMechanism> MakeStepMechanism(const StepAssembly& step, std::span<const StepJoint> joints,
                                          std::span<const int> fixed_parts,
                                          std::span<const Coupling> couplings = {});

/// The world placement of every part (parallel to step.parts) for the body poses of one
/// configuration (AssemblyConfiguration::poses or AssemblyMode::poses). Fixed parts and
/// parts that are no body keep their placement. `pose_reference` (from AssemblyReport)
/// places a floating body relative to its reference body's placement in the file;
/// empty means every pose is in the world frame.
std::vector<Eigen::Matrix4d> PartPlacements(const StepAssembly& step, const StepMechanism& mechanism,
                                            std::span<const Eigen::Matrix4d> poses,
                                            std::span<const std::string> pose_reference = {});

}  // namespace constraint::step

#endif  // CONSTRAINT_STEP_STEP_MECHANISM_H_
