#ifndef CONSTRAINT_MODEL_COMPOUND_JOINT_H_
#define CONSTRAINT_MODEL_COMPOUND_JOINT_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "constraint/algebra/range.h"
#include "constraint/model/assembly.h"
#include "constraint/model/coupling.h"
#include "constraint/model/frame.h"
#include "constraint/model/joint.h"
#include "constraint/status.h"

namespace constraint {

/// The geometric joints that are not lower pairs but are chains of them through virtual
/// bodies with constant twists and offsets, so that an assembly stays a set of lower
/// pairs (and its equations multi-affine). The one place that says what each constrains
/// (README, "Assembly form", compound joints; docs/ARCHITECTURE.md, "Where to add
/// things"). Frames: I = frame_a (shifted by `offset` along its z where the type takes
/// one), J = frame_b; each line gives the constraint and the degrees of freedom it leaves.
enum class CompoundJointType {
  kRevRev,         ///< z_J ∥ z_I, J's origin in I's xy plane at distance d from z_I: 2 (d = 0: revolute, 1)
  kRevCyl,         ///< z_J ∥ z_I, J's origin at distance d from z_I: 3 (d = 0: cylindrical, 2)
  kCylSph,         ///< J's origin at distance d from the line z_I: 5 (d = 0: point on line, 4)
  kSphSph,         ///< |J's origin − I's origin| = d: 5 (d = 0: spherical, 3)
  kPointInLine,    ///< J's origin on the line z_I: 4
  kPointInPlane,   ///< J's origin in I's xy plane (at the offset): 5
  kLineInPlane,    ///< the line z_J in I's xy plane (at the offset): 4
  kPlanarOffset,   ///< the planes xy of I (at the offset) and J coincide, z_J = ±z_I: 3
  kParallelAxes,   ///< z_J = ±z_I: 4
  kPerpendicular,  ///< z_J ⊥ z_I: 5
  kAngle,          ///< z_I · z_J = cos(angle), angle in [0, π]: 5 (angle 0 or π: 4)
  kNoRotation,     ///< R_J = R_I up to the half turns about I's axes: 3
  /// J's origin = I's origin and x_I·y_J + y_I·x_J = 0 (OndselSolver's homokinetic joint;
  /// the shafts are straight where z_J = −z_I, folded back where z_J = z_I; README,
  /// "Assembly form", the constant-velocity joint): 2
  kConstantVelocity,
};

/// Which number a compound joint takes besides its frames.
enum class CompoundParameter {
  kNone,
  kDistance,  ///< `distance` ≥ 0 (a length)
  kOffset,    ///< `offset`, signed, along z_I (a length)
  kAngle,     ///< `angle` in [0, π] radians
};

std::string_view CompoundJointTypeName(CompoundJointType type);  ///< "rev_rev", "angle"…
std::optional<CompoundJointType> ParseCompoundJointType(std::string_view name);
/// Every name ParseCompoundJointType takes, for messages.
std::vector<std::string_view> CompoundJointTypeNames();
CompoundParameter CompoundJointParameter(CompoundJointType type);

/// A compound joint between frame_a on body_a and frame_b on body_b.
struct CompoundJoint {
  std::string name;
  CompoundJointType type = CompoundJointType::kParallelAxes;
  std::string body_a;
  Frame frame_a;
  std::string body_b;
  Frame frame_b;
  double distance = 0.0;  ///< kDistance types
  double offset = 0.0;    ///< kOffset types
  double angle = 0.0;     ///< kAngle
  /// Bounds of every sliding variable of the chain; without them the caller bounds them
  /// (or drives them) before AssemblyBuilder::Build.
  std::optional<Range> length_range = std::nullopt;
};

/// The lower pairs a compound joint is, with the virtual bodies between them and the
/// couplings between its own joints.
/// Joints run from body_a to body_b through the virtual bodies in order; the virtual
/// bodies are named "<joint>/link" (one) or "<joint>/link1", "<joint>/link2"…, the
/// joints "<joint>/I" (from body_a) … "<joint>/J" (to body_b), or "<joint>" when the
/// chain is one lower pair.
struct CompoundExpansion {
  std::vector<Body> bodies;
  /// World pose of each virtual body where the placement (pose_a, pose_b) puts it.
  std::vector<Eigen::Matrix4d> poses;
  std::vector<Joint> joints;
  /// (index into `joints`, variable index) of J's turn about z_I and of its slide along
  /// z_I, where one variable of the chain is exactly that (what an .asmt motion or limit
  /// acts on): the turn for the revolute and cylindrical degenerate cases, parallel axes
  /// and a planar offset; the slide for the sliding chains except the in-plane ones.
  std::optional<std::pair<size_t, size_t>> angle_about_z, slide_along_z;
  /// Relations between the chain's own variables that a chain of lower pairs cannot
  /// hold (the constant-velocity joint's equal turns); a consumer adds them with
  /// AssemblyBuilder::AddCoupling beside the joints. Their offsets are set.
  std::vector<Coupling> couplings;
  /// The degrees of freedom the joint leaves body_b relative to body_a: the chain's
  /// variables (none redundant) less its couplings.
  int freedoms = 0;
};

/// Writes `joint` as lower pairs. Where the constraint allows discrete branches that no
/// variable connects (z_J = +z_I or −z_I for the axis joints; the half turns of
/// kNoRotation; the side of the axis for a general angle is a variable; the two sheets
/// of kConstantVelocity, which meet only folded back), the branch of the placement is
/// taken: pose_a and pose_b are the two bodies' world poses (identity for both when
/// there is no placement: then the frames as given decide). The virtual bodies' poses
/// follow the placement as closely as the chain allows.
/// Errors (one line, naming the joint and the field): a distance < 0, an angle outside
/// [0, π], a number not finite, a frame that is not orthonormal.
StatusOr<CompoundExpansion> ExpandCompoundJoint(const CompoundJoint& joint,
                                                const Eigen::Matrix4d& pose_a,
                                                const Eigen::Matrix4d& pose_b);

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_COMPOUND_JOINT_H_
