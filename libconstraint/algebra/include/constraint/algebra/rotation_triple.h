#ifndef CONSTRAINT_ALGEBRA_ROTATION_TRIPLE_H_
#define CONSTRAINT_ALGEBRA_ROTATION_TRIPLE_H_

#include <array>
#include <optional>
#include <vector>

#include "constraint/algebra/dual_quaternion.h"
#include "constraint/algebra/interval.h"
#include "constraint/algebra/quaternion.h"

namespace constraint {

/// An angle, as enclosures of its cosine and sine; `free` when nothing bounds it (the
/// intervals are then [-1, 1]).
struct AngleEnclosure {
  Interval cos{-1.0, 1.0};
  Interval sin{-1.0, 1.0};
  bool free = true;
};

/// Three rotations about z with constant rotations between them, r_z(a) k₁ r_z(b) k₂ r_z(c)
/// = h, solved in closed form (docs/ARCHITECTURE.md, "Phase 2 of a wrist"): b from the
/// angle the z axes keep, then a and c each from where one of those axes goes. Every
/// quaternion is taken within its intervals and need not be unit (rotation of q/|q|,
/// Hamilton's convention). Every solution (a, b, c) for any such k₁, k₂, h lies in one
/// of the returned triples:
/// - std::nullopt when there is no such bound: the middle axis is parallel to an outer
///   one (k₁ or k₂ keeps z within the intervals), or h may be zero.
/// - Otherwise one triple per root of b's equation (two, or one where they meet), none
///   when it has no root. a or c is free where its axis and c's (or a's) may be parallel
///   (a singular wrist), since the pair then turns on together.
std::optional<std::vector<std::array<AngleEnclosure, 3>>> EncloseRotationTriple(const Quaternion<Interval>& k1,
                                                                                const Quaternion<Interval>& k2,
                                                                                const Quaternion<Interval>& h);

/// The same for three parallel axes (a planar 3R chain, UR5's shoulder, elbow and wrist
/// 1), r_z(a) k₁ r_z(b) k₂ r_z(c) = h as rigid motions: b from the distance of c's axis to
/// a's, a from where c's axis goes, c from the rotation that is left. k₁, k₂ and h are
/// taken within their intervals and on the Study quadric (h need not be unit).
/// - std::nullopt unless k₁ and k₂ turn about z exactly (their rotations' x and y
///   components exact zeros), where a link has no length across the axes, or where h's
///   rotation may be zero.
/// - Otherwise as EncloseRotationTriple; a is free where c's axis may be a's (the chain
///   folded onto its first axis).
std::optional<std::vector<std::array<AngleEnclosure, 3>>> EncloseParallelTriple(
    const DualQuaternion<Interval>& k1, const DualQuaternion<Interval>& k2, const DualQuaternion<Interval>& h);

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_ROTATION_TRIPLE_H_
