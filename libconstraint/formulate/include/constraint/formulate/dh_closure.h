#ifndef CONSTRAINT_FORMULATE_DH_CLOSURE_H_
#define CONSTRAINT_FORMULATE_DH_CLOSURE_H_

#include "constraint/formulate/cyclic_permutation.h"
#include "constraint/system/loop_closure.h"
#include "constraint/system/variable.h"
#include "constraint/model/dh_chain.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// Formulation choices for a DH chain.
struct DhFormulationOptions {
  /// Add the ε component (§5.1) as a seventh, redundant equation. On by default: it
  /// prunes about a tenth of the boxes at no extra time (thesis Table 5.1, and ours),
  /// and certification uses only the six independent equations either way.
  bool redundant_equation = true;
  /// Cyclic permutations of the loop as redundant loops (§5.2).
  CyclicPermutations cyclic_permutations = CyclicPermutations::kNone;
};

/// The loop product of a DH chain against its target (Eqs. 2.10–2.11):
/// Π_i s_z(t_i, d_i) s_x(α_i, a_i) · ḡ_target, which is real exactly when the chain
/// reaches the target. Variables are numbered as DhChain::VariableNames.
/// Constant rotations enter as unit quaternions (cos, sin), so any constant angle,
/// including π, is representable.
LoopClosure DhLoopClosure(const DhChain& chain);

/// The variables of a chain with their search ranges: [-π, π] unless the link gives
/// a range. @throws std::invalid_argument if a length variable has no range.
std::vector<Variable> DhVariables(const DhChain& chain);

/// The equation system of a DH chain.
/// @throws std::invalid_argument if the chain is empty, has more than 64 variables or
/// a length variable without a range.
EquationSystem BuildDhSystem(const DhChain& chain, const DhFormulationOptions& options = {});

}  // namespace constraint

#endif  // CONSTRAINT_FORMULATE_DH_CLOSURE_H_
