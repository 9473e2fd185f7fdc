#ifndef CONSTRAINT_HOST_MATES_H_
#define CONSTRAINT_HOST_MATES_H_

#include <optional>
#include <string>

#include <Eigen/Core>

#include "constraint/model/joint.h"
#include "constraint/status.h"

namespace constraint {

/// A feature a CAD mate refers to, in its part's coordinates: an axis (a point on it and
/// its direction), a plane (a point and its normal) or a point.
struct MateFeature {
  std::string part;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< Axis or normal; unused for a point.
  /// Optional direction orthogonal to `direction` that fixes the zero of an angle (and,
  /// for slider and fastened mates, the orientation that must match).
  std::optional<Eigen::Vector3d> reference;
};

/// The mates of CAD assembly tools that are lower pairs.
enum class MateKind {
  kConcentricCoincident,  ///< Axes coincide and the points coincide: a revolute (pin, hinge).
  kConcentric,            ///< Axes coincide: a cylindrical joint (rotate and slide).
  kCoincidentPlanes,      ///< Planes coincide, facing each other: a planar joint.
  kSlider,                ///< Slide along the axis without turning: a prismatic joint.
  kBall,                  ///< Points coincide: a spherical joint.
  kFastened,              ///< Features coincide entirely: a fixed joint.
};

/// How the two features' directions relate.
enum class MateAlignment {
  kDefault,      ///< Axes aligned; plane normals opposed (touching faces).
  kAligned,      ///< The directions agree.
  kAntiAligned,  ///< The directions are opposite.
};

struct Mate {
  std::string name;
  MateKind kind = MateKind::kConcentricCoincident;
  MateFeature a, b;
  MateAlignment alignment = MateAlignment::kDefault;
};

/// The lower pair of a mate: frames on both parts with z along the axis (or normal) and
/// the origin at the feature's point. Ranges and drives are left to the caller.
/// Errors name the mate and the field ("mate 'pin': a.direction: zero").
StatusOr<Joint> JointFromMate(const Mate& mate);

}  // namespace constraint

#endif  // CONSTRAINT_HOST_MATES_H_
