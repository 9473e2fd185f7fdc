#ifndef CONSTRAINT_PIPELINE_SOLVE_REPORT_H_
#define CONSTRAINT_PIPELINE_SOLVE_REPORT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "constraint/analyze/assembly_report.h"
#include "constraint/analyze/singular_points.h"
#include "constraint/analyze/solution_set.h"
#include "constraint/search/solver_summary.h"

namespace constraint {

/// One independent part of an assembly (SplitIntoParts) as solved at the placement
/// (README, "The CAD path").
struct PartReport {
  std::vector<std::string> joints;     ///< Its joints' names, in assembly order.
  /// Its joint variables that are not driven ("crank.theta"), in joint order: the
  /// unknowns of its loops, and those held. Mode values are parallel to this.
  std::vector<std::string> variables;
  /// Variables held at their values in the placement: the part's freedoms there (every
  /// variable of a joint on no loop).
  std::vector<std::string> held;
  bool on_loops = false;  ///< A loop part; else one joint on no loop (no search).
  /// Degrees of freedom at the placement (held variables, plus the dimension of what is
  /// left when that is not 0); -1 when the part cannot close.
  int dimension = -1;
  struct Mode {
    std::vector<double> values;  ///< Parallel to `variables`.
    bool certified = false;      ///< Proven to exist (a tree part always is).
    /// PlacementDistance of the part's bodies to their placement.
    double distance = 0.0;
    double residual = 0.0;       ///< 4×4 closure error of the part's loops.
  };
  std::vector<Mode> modes;   ///< Every mode with the held variables as they are, nearest first.
  SolverSummary summary;     ///< Its search (not run for a tree part).
  std::string message;       ///< One line: how it was solved, or why it cannot close.
  bool complete() const { return !on_loops || summary.complete(); }
};

/// What SolveMechanism found, everything a result file holds (README, "Result files").
struct SolveReport {
  std::string mechanism_path;
  std::string name;
  std::vector<std::string> variables;
  std::vector<VariableKind> variable_kinds;  ///< Parallel to variables.
  SolverSummary summary;
  std::string pruner = "trapezoid";
  std::string filter;             ///< Empty when no filter ran.
  SolverSummary filter_summary;   ///< The filter pass over the solution boxes, if any.
  /// With elimination: the eliminated variables and phase 1 (the reduced system);
  /// `summary` is then phase 2 (the full system on phase 1's boxes).
  std::vector<std::string> eliminated;
  SolverSummary reduced_summary;
  /// Whether the search ran in two phases (reduced_summary is phase 1). Also true when
  /// nothing was eliminated overall: pairs eliminated from cyclic permutations as
  /// redundant equations, then the full system on their boxes.
  bool two_phase() const { return reduced_summary.termination != Termination::kNotRun; }
  /// How the formulation was chosen: "plain", "eliminate" (given by the user) or
  /// "auto" (the planner, PlanElimination), with the planner's reason and race.
  std::string strategy = "plain";
  std::string strategy_reason;
  std::int64_t planner_boxes = 0;  ///< Boxes the planner's race processed, winner included.
  double planner_time_s = 0.0;
  /// Of planner_time_s, formulating the chosen candidate (EliminationPlan::
  /// formulation_time_s), which a solve given the choice spends too.
  double planner_formulation_time_s = 0.0;
  std::vector<std::string> planner_rejected;
  SolutionSet solutions;
  std::vector<SingularPoint> singular_points;  ///< Of a motion set (dimension ≥ 1).
  std::optional<AssemblyReport> assembly;     ///< For the assembly form.
  /// The assembly's independent parts, when it was solved part by part (at its
  /// placement, or without a closed loop): `solutions[0]` is then the configuration
  /// with each part at its nearest mode, and the dimension the sum over the parts.
  std::vector<PartReport> parts;
  /// Formulation, search, clustering, refinement and certification (summary.time_s
  /// is the search alone, the quantity of the thesis tables).
  double total_time_s = 0.0;
  double sigma = 0.0;
  double rho = 0.0;
  std::vector<std::string> warnings;
};

}  // namespace constraint

#endif  // CONSTRAINT_PIPELINE_SOLVE_REPORT_H_
