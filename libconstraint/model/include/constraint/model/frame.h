#ifndef CONSTRAINT_MODEL_FRAME_H_
#define CONSTRAINT_MODEL_FRAME_H_

#include <optional>
#include <string>

#include <Eigen/Core>

namespace constraint {

/// A right-handed orthonormal frame placed on a body: its origin and its x and z axes in
/// body coordinates (y = z × x). A joint acts about or along the z axis of its frames.
struct Frame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ();

  /// The placement as a 4×4 homogeneous matrix: columns x, y, z, origin.
  /// @pre FrameDefect(*this) is empty.
  Eigen::Matrix4d Transform() const;
  /// The frame of a rigid transform (its rotation columns and translation).
  static Frame FromTransform(const Eigen::Matrix4d& transform);
};

/// Why a frame cannot be used ("z is zero", "x is not orthogonal to z"), or nothing.
/// Axes need not be unit length (they are directions), but must be non-zero, finite and
/// orthogonal to within 1e-6 in the cosine of their angle.
std::optional<std::string> FrameDefect(const Frame& frame);

/// A unit vector orthogonal to `z`: the world axis least aligned with z, made orthogonal
/// to it. The default x of a frame given by its z alone. @pre z is non-zero and finite.
Eigen::Vector3d PerpendicularTo(const Eigen::Vector3d& z);

/// The same frame with unit axes, x made exactly orthogonal to z.
/// @pre FrameDefect(frame) is empty.
Frame Normalized(const Frame& frame);

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_FRAME_H_
