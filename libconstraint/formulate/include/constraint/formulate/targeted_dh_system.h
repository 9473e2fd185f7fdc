#ifndef CONSTRAINT_FORMULATE_TARGETED_DH_SYSTEM_H_
#define CONSTRAINT_FORMULATE_TARGETED_DH_SYSTEM_H_

#include <vector>

#include <Eigen/Core>

#include "constraint/formulate/dh_closure.h"
#include "constraint/model/dh_chain.h"
#include "constraint/status.h"
#include "constraint/system/constant_slot.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// The target of a TargetedDhSystem as the loop's last factor: the conjugate of the
/// target's dual quaternion, in the arm's length unit, within `radius` of the exact one.
struct TargetSlot {
  DualQuaternion<double> value;
  DualQuaternion<double> radius;
};

/// The equation system of a DH chain as a function of its target, for solving one arm
/// for many targets (IkSolver; docs/ARCHITECTURE.md, "IK: refilling the target"). The
/// loop is the chain's product times the target's conjugate as a factor of its own, so
/// the chain is expanded once (ConstantSlotExpansion) and a target's equations are one
/// 8-term combination per coefficient. Lengths are in the arm's own unit (LengthUnit
/// of the chain without its target), the same for every target. The equations equal
/// BuildDhSystem's up to rounding, each within its bound; BuildDhSystem merges the
/// target into the chain's last constant, so its splits for elimination differ where
/// that constant would join the eliminated side. Copyable value type.
class TargetedDhSystem {
 public:
  /// The system's one loop, whose last factor holds the target.
  static constexpr int kLoop = 0;

  /// Errors: as BuildDhSystem (an empty chain, more than 64 variables or more than
  /// kMaxClosureVariables, a length without a range); cyclic permutations, whose
  /// rotated loops merge the target into a neighbour.
  static StatusOr<TargetedDhSystem> Create(const DhChain& arm, const DhFormulationOptions& options = {});

  /// `target`'s slot value. @pre its rotation block is orthonormal, det +1.
  TargetSlot SlotOf(const Eigen::Matrix4d& target) const;
  /// The system for the target of `slot`.
  EquationSystem At(const TargetSlot& slot) const;
  /// The index of the target's factor in loop kLoop.
  int slot_index() const { return expansion_.slot(); }
  double length_unit() const { return length_unit_; }

 private:
  std::vector<Variable> variables_;
  ConstantSlotExpansion expansion_;
  double length_unit_ = 1.0;
  bool redundant_equation_ = true;
};

}  // namespace constraint

#endif  // CONSTRAINT_FORMULATE_TARGETED_DH_SYSTEM_H_
