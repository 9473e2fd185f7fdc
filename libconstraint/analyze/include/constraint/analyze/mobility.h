#ifndef CONSTRAINT_ANALYZE_MOBILITY_H_
#define CONSTRAINT_ANALYZE_MOBILITY_H_

#include <string>

#include "constraint/formulate/assembly_closure.h"

namespace constraint {

/// The degrees of freedom an assembly is counted to have beside those the solver found,
/// which tells an overconstrained mechanism that moves (Bennett) from a rigid one.
struct MobilityReport {
  int bodies = 0;            ///< Vertices of the constraint graph (the ground is one).
  int joints = 0;
  int joint_freedoms = 0;    ///< Σ fᵢ over the joints.
  /// Grübler–Kutzbach: 6·(bodies − parts) − Σ(6 − fᵢ), with driven joints free.
  int grubler = 0;
  int driven = 0;            ///< Variables given a value.
  int unknowns = 0;          ///< Variables on loops: the equation system's.
  int free_variables = 0;    ///< Variables on no loop (pendant branches).
  int loops = 0;             ///< Independent loops.
  int redundant_loops = 0;   ///< Loops added as redundant (composed or permuted).
  /// The solution set's estimated dimension over the unknowns; -1 when it is empty.
  int dimension = -1;
  /// Degrees of freedom found: dimension + free_variables; -1 when nothing assembles.
  int found = -1;
  /// Closure conditions implied by the others where the solver found the set: 6 per
  /// independent loop minus the rank of the equations (found − (grubler − driven)).
  int dependent_conditions = 0;
  std::string verdict;       ///< One line: rigid, mobile, overconstrained, or no assembly.
};

/// Compares the count with `dimension`, the solver's estimate (SolutionSet::dimension);
/// `complete` says whether the search covered the whole domain (only then does an
/// empty set prove that nothing assembles).
MobilityReport AssessMobility(const AssemblyFormulation& formulation, int dimension,
                              bool complete = true);

}  // namespace constraint

#endif  // CONSTRAINT_ANALYZE_MOBILITY_H_
