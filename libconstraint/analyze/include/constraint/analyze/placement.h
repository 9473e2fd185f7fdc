#ifndef CONSTRAINT_ANALYZE_PLACEMENT_H_
#define CONSTRAINT_ANALYZE_PLACEMENT_H_

#include <span>
#include <vector>

#include <Eigen/Core>

#include "constraint/model/assembly.h"

namespace constraint {

/// The distance between two placements of the same bodies, the measure by which the
/// mode nearest a host's current placement is chosen:
///   d = sqrt( Σ_b ‖p_b − p'_b‖² + (L · ∠(R_b, R'_b))² ),
/// with p the positions, ∠ the angle of the rotation R_bᵀ R'_b (radians, in [0, π]) and
/// L a length that weighs turning against moving (CharacteristicLength by default).
/// @pre a.size() == b.size().
double PlacementDistance(std::span<const Eigen::Matrix4d> a, std::span<const Eigen::Matrix4d> b,
                         double length_scale);

/// A length typical of the assembly: the largest distance of a joint frame from its
/// body's origin (1 when every frame sits at its body's origin).
double CharacteristicLength(const Assembly& assembly);

/// Joint values that reproduce the relative placement of each joint's two bodies as
/// closely as its motion allows: from F_a⁻¹ X_a⁻¹ X_b F_b = M(q), read q (the angles of
/// the rotation part in the joint's order, the translation along its axes). Values are
/// in joint order (all variables of joint 0, then joint 1, …).
/// @pre poses.size() == assembly.bodies().size().
std::vector<double> JointValuesFromPlacements(const Assembly& assembly,
                                              std::span<const Eigen::Matrix4d> poses);

}  // namespace constraint

#endif  // CONSTRAINT_ANALYZE_PLACEMENT_H_
