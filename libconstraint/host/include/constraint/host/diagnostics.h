#ifndef CONSTRAINT_HOST_DIAGNOSTICS_H_
#define CONSTRAINT_HOST_DIAGNOSTICS_H_

#include <span>
#include <string>
#include <vector>

#include "constraint/formulate/assembly_closure.h"

namespace constraint {

/// What a CAD user asks of a configuration: how many degrees of freedom are left and
/// which joints carry them, and which mates are redundant (harmless here, but worth
/// knowing). From the rank of the loops' 4×4 closure with respect to the joint
/// variables, by central differences, independent of the dual-quaternion equations.
struct AssemblyDiagnostics {
  /// Local: the unknowns and coupled free variables less the rank of the closure and the
  /// couplings' rows, plus the free variables no coupling ties.
  int degrees_of_freedom = 0;
  std::vector<std::string> moving_variables;  ///< Unknowns that move in the null space.
  std::vector<std::string> free_variables;    ///< On no loop.
  int dependent_conditions = 0;    ///< 6 per independent loop minus the rank.
  /// Joints whose every constraint is implied by the others: removing the joint
  /// adds no freedom to the assembly (a second hinge on the same axis).
  std::vector<std::string> redundant_joints;
  std::string summary;             ///< One line.
};

/// Diagnoses the configuration `unknowns` (as AssemblyFormulation::system()'s variables).
AssemblyDiagnostics Diagnose(const AssemblyFormulation& formulation,
                             std::span<const double> unknowns);

}  // namespace constraint

#endif  // CONSTRAINT_HOST_DIAGNOSTICS_H_
