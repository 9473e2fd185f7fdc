#ifndef CONSTRAINT_PIPELINE_PROBLEM_H_
#define CONSTRAINT_PIPELINE_PROBLEM_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraint/formulate/assembly_closure.h"
#include "constraint/formulate/dh_closure.h"
#include "constraint/model/assembly.h"
#include "constraint/model/dh_chain.h"
#include "constraint/search/solver_options.h"

namespace constraint {

/// What a caller solves (SolveMechanism): a DH chain or an assembly, the settings it
/// asks for, and the placement it shows. A reader (io/, plugins/) fills one from a file;
/// a host builds one in code.
struct Problem {
  /// Where the problem came from (a file's path), to name it in messages and results;
  /// empty for a problem built in code.
  std::string path;
  std::string name;
  DhChain chain;                     ///< The DH form (empty for an assembly).
  std::optional<Assembly> assembly;  ///< The assembly form.
  SolverOptions solver;
  DhFormulationOptions formulation;
  AssemblyFormulationOptions assembly_formulation;
  /// The placement the source shows (a CAD file's part poses, one per body), if any: the
  /// configurations are then listed nearest to it first (PlacementDistance).
  std::vector<Eigen::Matrix4d> placement;
  /// Variables to eliminate (thesis §6.1) before a two-phase search, by name; those of
  /// each loop must be consecutive around it, and no other loop may share them.
  std::vector<std::string> eliminate;
  /// Without `eliminate`: "auto" lets the planner choose what to eliminate (or
  /// nothing), "plain" searches the closure equations as they are.
  std::string strategy = "auto";
  /// For an assembly that moves: true asks for its whole motion set, false for every
  /// mode at the placement with its freedoms held there (README, "The CAD path"). Unset:
  /// the modes at the placement when the problem has one, else the motion set.
  std::optional<bool> motion_set;
  bool wants_motion_set() const { return motion_set.value_or(placement.empty()); }
  /// What the reader repaired or left out (a target rotation that was not orthonormal),
  /// one line each; carried into the result's warnings.
  std::vector<std::string> warnings;

  bool is_assembly() const { return assembly.has_value(); }
  /// What messages name it by: the path, else the name, else "problem".
  std::string source() const { return !path.empty() ? path : !name.empty() ? name : "problem"; }
};

}  // namespace constraint

#endif  // CONSTRAINT_PIPELINE_PROBLEM_H_
