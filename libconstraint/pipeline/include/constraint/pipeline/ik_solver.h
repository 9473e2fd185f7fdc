#ifndef CONSTRAINT_PIPELINE_IK_SOLVER_H_
#define CONSTRAINT_PIPELINE_IK_SOLVER_H_

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraint/formulate/dh_closure.h"
#include "constraint/formulate/elimination.h"
#include "constraint/formulate/targeted_dh_system.h"
#include "constraint/model/dh_chain.h"
#include "constraint/search/solver_options.h"
#include "constraint/search/solver_summary.h"
#include "constraint/status.h"

namespace constraint {

/// One inverse-kinematics solution: joint values in DhChain::VariableNames order.
struct IkSolution {
  std::vector<double> joints;
  bool certified = false;  ///< A root is proven within the search's rounding accounting.
  double residual = 0.0;   ///< Closure residual with plain 4×4 matrices (ClosureResidual).
};

/// Every solution of one target, within the arm's joint limits.
struct IkResult {
  std::vector<IkSolution> solutions;
  /// Whether the search covered the whole joint domain (no limit or cancel cut it).
  bool complete = true;
  /// Proven out of reach: the complete search left no box where a solution could be.
  bool unreachable = false;
  /// Solution boxes where Newton found no isolated root (a singular target, or a
  /// self-motion): solutions may be missing there, and `unreachable` is false.
  int unresolved_clusters = 0;
  /// Components of the solution set of dimension 1 or more: the arm reaches the target
  /// along a continuum (a self-motion, e.g. two coaxial joints), whose configurations
  /// `solutions` does not list (it holds isolated ones only).
  int self_motion_components = 0;
  /// A solution was found: an isolated one, or a self-motion.
  bool reachable() const { return !solutions.empty() || self_motion_components > 0; }
  std::int64_t boxes = 0;  ///< Boxes processed (both phases).
  double time_s = 0.0;
};

/// One target of a tracked path (IkSolver::Track).
struct IkTrackStep {
  /// On the branch: the solution nearest the previous step's (empty once it has ended).
  std::optional<IkSolution> solution;
  /// The branch ends at this target: no solution, or none clearly nearer than the rest
  /// (two branches meet: a singular target), or the nearest jumped more than
  /// IkOptions::max_track_jump. Every later step has no solution either.
  bool branch_ends = false;
  std::string why;  ///< Why it ended, one line; empty while on the branch.
};

struct IkOptions {
  /// Its sigma, rho, box, memory and time limits and cancel apply to each target; each
  /// target is solved on one thread (a batch spreads targets over threads instead).
  SolverOptions solver;
  DhFormulationOptions formulation;
  /// Sample targets the plan is chosen on when the solver is built (reached by random
  /// joint values, a fixed seed): each of the planner's candidates is searched on each,
  /// and the one with the fewest boxes in all is used for every target. 0: the plain
  /// system.
  int plan_samples = 3;
  /// Replaces solver.krawczyk_width in the search of the reduced system (phase 1 with
  /// an elimination, the whole search without): its boxes at most this wide are also
  /// narrowed by Krawczyk's operator, so each isolated root ends as one box. Random 6R
  /// arms: about 1.9× faster than without (0.3 then); 0.05 ran 28–32 % fewer
  /// instructions per target than 0.3 on four random arms (most attempts on wider boxes
  /// narrowed nothing), 1–4 % on the robots. 0: never.
  double krawczyk_width = 0.05;
  /// Track: the largest change of a joint (radians or length units) between two targets
  /// of a path that still counts as the same branch.
  double max_track_jump = 0.5;
};

/// An inverse-kinematics solver compiled once per arm (README, "Robot inverse
/// kinematics"): the choice of what to eliminate is made when it is built, and so is
/// everything the target does not change (the chain's expansion, the eliminated side's
/// QR), so a target costs refilling its constants and one search, never a race
/// (docs/ARCHITECTURE.md, "IK: refilling the target"). Copyable; Solve and SolveBatch
/// are const and may run on several threads at once.
class IkSolver {
 public:
  /// `arm`'s own target, if any, is ignored. @returns an error for an empty chain, a
  /// length variable without a range, a loop too large, or invalid options.
  static StatusOr<IkSolver> Create(DhChain arm, IkOptions options = {});

  /// Every solution reaching `target` (a rigid 4×4 transform), each certified where
  /// proven. @returns an error for a target that is not finite or not rigid.
  StatusOr<IkResult> Solve(const Eigen::Matrix4d& target) const;

  /// Solve for each target, in order, on up to `threads` threads (oneTBB; 1 without
  /// it). `progress`, if set, is called with the share done (non-decreasing, 1 at the
  /// end) from any thread, never two at once.
  std::vector<StatusOr<IkResult>> SolveBatch(std::span<const Eigen::Matrix4d> targets,
                                             int threads = 1,
                                             const std::function<void(double)>& progress = {}) const;

  /// Follows one branch along `path` from the joint values `start` (a solution of the
  /// first target or near one): at each target, the solution nearest the previous one,
  /// kept while it is clearly nearer than any other and moved by at most
  /// IkOptions::max_track_jump; otherwise the branch ends there. One step per target.
  /// @returns an error for a target that is not rigid, or `start` of the wrong size.
  StatusOr<std::vector<IkTrackStep>> Track(std::span<const Eigen::Matrix4d> path,
                                           const std::vector<double>& start) const;

  const DhChain& arm() const { return arm_; }
  std::vector<std::string> variable_names() const { return arm_.VariableNames(); }
  /// The formulation chosen when the solver was built ("plain system", "eliminate
  /// theta4, theta5, theta6"…), and the boxes that chose it.
  const std::string& plan() const { return plan_; }
  const std::string& plan_reason() const { return plan_reason_; }
  /// Whether a target's system is refilled (true) or formulated and reduced afresh:
  /// false with cyclic permutations, or when the plan eliminates the target's side.
  bool refills_target() const;

 private:
  struct TargetSystems {
    EquationSystem full;
    std::optional<EliminatedSystem> reduced;  // with an elimination in the plan
  };
  IkSolver() = default;
  // The full system and (with an elimination) the reduced one for `chain`'s target.
  StatusOr<TargetSystems> SystemsFor(const DhChain& chain) const;

  DhChain arm_;
  IkOptions options_;
  std::vector<LoopElimination> eliminations_;  // empty: the plain system
  std::vector<LoopElimination> redundant_pairs_;  // the §6.2.1 pairs at once, when chosen
  std::string plan_ = "plain system";
  std::string plan_reason_;
  std::optional<TargetedDhSystem> targeted_;   // the arm with its target as a slot
  std::vector<SlottedLoopReduction> slotted_;  // per elimination (or pair), when refilled
};

}  // namespace constraint

#endif  // CONSTRAINT_PIPELINE_IK_SOLVER_H_
