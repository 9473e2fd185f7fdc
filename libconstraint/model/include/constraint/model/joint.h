#ifndef CONSTRAINT_MODEL_JOINT_H_
#define CONSTRAINT_MODEL_JOINT_H_

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "constraint/model/frame.h"
#include "constraint/algebra/range.h"
#include "constraint/algebra/variable_kind.h"

namespace constraint {

/// The lower pairs (README, "Assembly form"; docs/ARCHITECTURE.md, "Where to add things").
enum class JointType { kRevolute, kPrismatic, kCylindrical, kSpherical, kUniversal, kPlanar, kFixed };

/// The axis an elementary motion acts about (rotation) or along (translation), in the
/// joint's moving frame.
enum class Axis { kX, kY, kZ };

/// One scalar variable of a joint: an elementary rotation or translation.
struct JointVariableSpec {
  std::string_view suffix;  ///< Name within the joint: "theta", "d", "theta1", "x"…
  VariableKind kind;
  Axis axis;
};

/// The joint's motion M(q) as a product of elementary motions, in order
/// (Rz(θ₁)·Ry(θ₂)·Rx(θ₃) for a spherical joint); empty for a fixed joint.
std::span<const JointVariableSpec> JointVariables(JointType type);

/// The range of variable `index` of a joint when none is given: a full turn for an
/// angle, except the middle angle of a spherical joint, [−π/2, π/2], so that each
/// orientation is one solution ((θ₁ + π, π − θ₂, θ₃ + π) is the same rotation as
/// (θ₁, θ₂, θ₃)). Lengths have no default (the caller must give one).
Range DefaultJointRange(JointType type, size_t index);

std::string_view JointTypeName(JointType type);  ///< "revolute", "prismatic"…
std::optional<JointType> ParseJointType(std::string_view name);

/// Limits or a driven value of one joint variable.
struct JointVariableSetting {
  std::optional<Range> range = std::nullopt;   ///< Joint limits (radians or length units).
  std::optional<double> value = std::nullopt;  ///< Driven: the variable is this constant.
};

/// A joint between frame_a on body_a and frame_b on body_b. Its motion M(q) relates the
/// two frames: X_b = X_a · F_a · M(q) · F_b⁻¹, so the frames coincide at q = 0.
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  std::string body_a;
  Frame frame_a;
  std::string body_b;
  Frame frame_b;
  /// One per variable of JointVariables(type), or empty (no limits, nothing driven).
  std::vector<JointVariableSetting> variables;

  /// The setting of variable i (default when `variables` is empty).
  JointVariableSetting setting(size_t i) const {
    return i < variables.size() ? variables[i] : JointVariableSetting{};
  }
};

/// M(q) as a 4×4 matrix, q ordered as JointVariables(type).
/// @throws std::invalid_argument if q has the wrong size.
Eigen::Matrix4d JointMotionMatrix(JointType type, std::span<const double> q);

/// F_a · M(q) · F_b⁻¹: the pose of body_b relative to body_a.
Eigen::Matrix4d JointTransform(const Joint& joint, std::span<const double> q);

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_JOINT_H_
