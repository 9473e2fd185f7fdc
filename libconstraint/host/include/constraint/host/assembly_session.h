#ifndef CONSTRAINT_HOST_ASSEMBLY_SESSION_H_
#define CONSTRAINT_HOST_ASSEMBLY_SESSION_H_

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "constraint/host/diagnostics.h"
#include "constraint/pipeline/solve_report.h"
#include "constraint/model/assembly.h"
#include "constraint/search/solver_options.h"
#include "constraint/status.h"

namespace constraint {

/// How the session answers an assembly that moves.
enum class MotionModes {
  /// The CAD question (README, "The CAD path"; the default): part by part, the freedoms
  /// the placement shows are held where it shows them and every mode of the rest is
  /// found, each certified where the system is square. The modes listed are the one with
  /// every part at its nearest mode, then each other mode of one part with the others at
  /// their nearest (no product of the parts' modes). Floating parts stay where placed.
  kModesAtPlacement,
  /// One mode: the host's placement projected onto the motion set.
  kProjection,
  /// The whole solution set: a mode per solution box of the parts of the set that move,
  /// projected onto the set by Newton from the box's centre (so a point along the motion
  /// at about every σ), and every isolated mode beside them. At most 4096 modes in all;
  /// a part with more boxes is sampled evenly over its boxes. A coarse σ (1e-2) suits it.
  kWholeSet,
};

struct SessionOptions {
  /// sigma 1e-4 by default: isolated modes. Its rho, threads, max_boxes,
  /// max_memory_bytes and time_limit_s apply to each solve (Solve, and each step of a
  /// Drag) and its progress to Solve and Drag (see AssemblySession::SetProgress). Its
  /// cancel token is not used: the session has its own (see AssemblySession::Create).
  SolverOptions solver;
  AssemblyFormulationOptions formulation;
  /// "auto" (the planner chooses what to eliminate) or "plain" (the closure equations
  /// as they are), as Problem::strategy.
  std::string strategy = "auto";
  MotionModes motion_modes = MotionModes::kModesAtPlacement;
  /// L of PlacementDistance; 0 means CharacteristicLength of the assembly.
  double length_scale = 0.0;
  /// Largest change of a dragged variable between two solves (radians or length units);
  /// smaller steps follow a branch through closer configurations.
  double max_drag_step = 0.05;
  /// Most solves one Drag may do. A drag that would need more steps of max_drag_step
  /// is refused before it starts; one that halves its step so often that it runs out
  /// on the way stops with an error and leaves the assembly where it was.
  int max_drag_solves = 10000;
};

/// One configuration of the assembly as the host shows it.
struct AssemblyMode {
  std::vector<double> joint_values;     ///< Every joint variable, in joint order.
  std::vector<Eigen::Matrix4d> poses;   ///< Every body's pose in the world.
  bool certified = false;  ///< Proven to exist (isolated modes; a projection is not).
  double distance = 0.0;   ///< PlacementDistance to the placement the solve started from.
};

/// How a drag ended.
enum class DragOutcome {
  kReached,      ///< At the requested value, on the same branch.
  kBranchEnds,   ///< The branch ends (a limit or a turning point) before the value.
  kInfeasible,   ///< No configuration exists at the first step: proven by a complete search.
};

struct DragResult {
  DragOutcome outcome = DragOutcome::kReached;
  double reached = 0.0;  ///< The value the variable has now (the last one on the branch).
  int steps = 0;         ///< Solves done.
  std::string message;   ///< One line for the host's user.
};

/// A CAD host's view of the solver: it holds an assembly and the configuration the
/// host shows, finds every assembly mode with the one nearest the host's placement
/// first, and drags a joint along the branch the assembly is on.
///
/// Movable: not thread-safe, except Cancel(); separate sessions may be used from
/// separate threads.
class AssemblySession {
 public:
  /// An assembly without closed loops is fine: its one mode is the host's placement
  /// (every joint free). `cancel` becomes the session's cancel token (Cancel() raises
  /// it) in place of options.solver.cancel, so that sessions made from one
  /// SessionOptions never share a flag; a host that cancels from elsewhere may pass a
  /// token it keeps a copy of. @returns an error (StatusCode::kInvalidArgument) for
  /// invalid options or too many unknowns.
  static StatusOr<AssemblySession> Create(Assembly assembly, SessionOptions options = {},
                                          CancelToken cancel = {});

  const Assembly& assembly() const { return assembly_; }

  /// The placement the host shows now, one pose per body (world frame); the next Solve
  /// orders the modes by their distance to it. Before any call: every body at identity.
  Status SetPlacement(std::vector<Eigen::Matrix4d> poses);

  /// Finds every configuration. Isolated modes (a rigid assembly) are all listed,
  /// nearest first; for an assembly that moves, the one mode is the placement projected
  /// onto the motion set (Newton with minimum-norm steps from the joint values the
  /// placement implies), or the whole set (SessionOptions::motion_modes). Joints on no
  /// loop keep the values the placement implies. The nearest becomes current.
  /// @returns StatusCode::kCancelled, with the session as it was (modes, current
  /// configuration, last report), when Cancel() was called before Solve decided.
  Status Solve();
  const std::vector<AssemblyMode>& modes() const { return modes_; }
  /// The independent parts of the last Solve with kModesAtPlacement (README, "The CAD
  /// path"): each with its joints, dimension, held variables and modes; empty otherwise.
  const std::vector<PartReport>& parts() const { return report_.parts; }
  /// The configuration the host should show (after Solve, SelectMode or Drag).
  const std::optional<AssemblyMode>& current() const { return current_; }
  Status SelectMode(size_t index);
  /// Of the loops' solution set: -1 nothing assembles; 0 rigid (isolated modes, and an
  /// assembly without loops); ≥ 1 the motion's dimension. Joints on no loop add their
  /// freedoms on top (see Diagnose).
  int dimension() const { return dimension_; }
  /// The statistics, solutions and warnings of the last part solved. (Independent
  /// parts, loops that share no unknown, are solved separately, and a drag re-solves
  /// only the parts through the dragged joint.)
  const SolveReport& last_report() const { return report_; }
  /// Whether the last solve searched the whole domain of every part it solved, so that
  /// "no mode" is a proof.
  bool complete() const { return complete_; }

  /// Drives the variable "<joint>.<variable>" to `value` (it stays driven afterwards),
  /// stepping from its current value and keeping at each step the configuration
  /// nearest the previous one in joint space, so the assembly does not flip to another
  /// mode. A step whose nearest and second-nearest candidates are not clearly apart is
  /// halved. Needs a current configuration (Solve first).
  ///
  /// An angle turns at most one full turn: a target more than 2π away is taken modulo
  /// 2π, in the direction of the drag (DragResult::reached then differs from `value`
  /// by a multiple of 2π). @returns an error for a value that is not finite
  /// (kInvalidArgument), an unknown variable (kNotFound), no current configuration
  /// (kFailedPrecondition), when the drag would take more than
  /// SessionOptions::max_drag_solves solves (kInvalidArgument), or kCancelled after
  /// Cancel(); after an error the assembly has not moved. A moving part is followed by
  /// projection whatever SessionOptions::motion_modes says.
  StatusOr<DragResult> Drag(std::string_view variable, double value);

  /// Called during Solve and Drag with the share done: non-decreasing in [0, 1], and 1
  /// when a Solve completes (every part searched completely) or a Drag ends (its share
  /// is of the distance to the value). With several independent parts each solve takes
  /// an equal share. Runs on a solving thread, never on two at once. Empty: none.
  /// Replaces SessionOptions::solver.progress.
  void SetProgress(std::function<void(double)> progress);

  /// Stops the Solve or Drag running now, or if none is, the next one to start: it
  /// returns StatusCode::kCancelled promptly (its searches stop at their next box) and
  /// leaves the session as it was. The one call that is safe from another thread while
  /// Solve or Drag runs. Each cancel stops one solve: the solve that sees it lowers the
  /// flag as it decides its outcome, so a cancel made after that (as a solve returns)
  /// stops the next one instead, at once, which changes nothing either.
  void Cancel() const { cancel_.Cancel(); }
  /// Degrees of freedom left, which joints carry them, redundant joints.
  StatusOr<AssemblyDiagnostics> Diagnose() const;

 private:
  AssemblySession(Assembly assembly, SessionOptions options, CancelToken cancel);
  // What a solve found; the session takes it only when the solve is not cancelled.
  struct Solved {
    std::vector<AssemblyMode> modes;
    int dimension = -1;
    bool complete = true;
    SolveReport report;  // of the last part solved
  };
  // The CAD question, part by part (MotionModes::kModesAtPlacement).
  StatusOr<Solved> SolveByParts() const;
  // A drag's outcome, computed before anything changes.
  struct PendingDrag {
    DragResult result;
    bool moved = false;            // false: infeasible, the assembly stays as it is
    Assembly assembly;             // with the variable driven where the drag left it
    AssemblyMode current;
    std::vector<AssemblyMode> modes;
    std::optional<Solved> solved;  // the last accepted step's (infeasible: the failed solve's)
  };
  // Every configuration of `assembly` (kProjection, kWholeSet): its independent parts
  // (loops that share no unknown) are solved one by one and combined.
  StatusOr<Solved> SolveAt(const Assembly& assembly, const std::vector<double>& near_joint_values,
                           MotionModes motion, const std::function<void(double)>& progress) const;
  // Solves only the part through the dragged joint, each step from the previous one.
  StatusOr<PendingDrag> DragSteps(std::string_view variable, double value) const;
  struct DragPlan;
  // The structure a drag of the last dragged variable needs; rebuilt for another one.
  mutable std::shared_ptr<const DragPlan> drag_plan_;

  Assembly assembly_;
  SessionOptions options_;
  CancelToken cancel_;  // also options_.solver.cancel; kept apart so that Cancel() reads only it
  std::vector<Eigen::Matrix4d> placement_;
  std::vector<AssemblyMode> modes_;
  std::optional<AssemblyMode> current_;
  int dimension_ = -1;
  bool complete_ = true;  // the last solve searched the whole domain of every part it solved
  SolveReport report_;
};

std::string_view DragOutcomeName(DragOutcome outcome);  ///< "reached", "branch ends", …

}  // namespace constraint

#endif  // CONSTRAINT_HOST_ASSEMBLY_SESSION_H_
