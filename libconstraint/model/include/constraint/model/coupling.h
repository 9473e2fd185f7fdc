#ifndef CONSTRAINT_MODEL_COUPLING_H_
#define CONSTRAINT_MODEL_COUPLING_H_

#include <optional>
#include <string>
#include <string_view>

namespace constraint {

/// What a coupling models; the relation is the same for every kind (README,
/// "Couplings"), the kind names which variable kinds it joins.
enum class CouplingKind {
  kGear,        ///< angle to angle, ratio −r_a/r_b (external gears).
  kBelt,        ///< angle to angle, ratio +r_a/r_b (a belt or chain).
  kRackPinion,  ///< angle (pinion) to length (rack), ratio the pitch radius.
  kScrew,       ///< angle to length, ratio pitch / 2π.
};

std::string_view CouplingKindName(CouplingKind kind);  ///< "gear", "belt", "rack_pinion", "screw"
std::optional<CouplingKind> ParseCouplingKind(std::string_view name);

/// A relation between one variable of joint_a and one of joint_b that is not a lower
/// pair: q_b = ratio · q_a + offset (docs/ARCHITECTURE.md, "Couplings").
///
/// q_a is joint_a's variable as its joint value: an angle taken within its joint's range
/// (a turn from the range's lo when the range is a full turn), since with a ratio that is
/// not an integer θ_a and θ_a + 2π drive q_b to different places. An angle q_b is taken
/// modulo one turn; a length q_b is itself. joint_a may equal joint_b (a screw on one
/// cylindrical joint couples its slide to its angle).
struct Coupling {
  std::string name;
  CouplingKind kind = CouplingKind::kGear;
  std::string joint_a;
  int variable_a = 0;  ///< Index into JointVariables(type of joint_a).
  std::string joint_b;
  int variable_b = 0;  ///< Index into JointVariables(type of joint_b).
  double ratio = 1.0;  ///< Non-zero, finite.
  /// Absent: taken from the placement (or the variables' current values) so that it
  /// satisfies the coupling, as OndselSolver's constant is (AssemblyBuilder::Build leaves
  /// it absent; ResolveCouplingOffsets sets it).
  std::optional<double> offset = std::nullopt;
};

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_COUPLING_H_
