#ifndef CONSTRAINT_PIPELINE_SOLVE_MECHANISM_H_
#define CONSTRAINT_PIPELINE_SOLVE_MECHANISM_H_

#include "constraint/pipeline/problem.h"
#include "constraint/pipeline/solve_report.h"
#include "constraint/status.h"

namespace constraint {

/// Which pruners a solve uses. Borrowed, not owned; null means the default.
struct SolveStrategy {
  const Pruner* pruner = nullptr;  ///< The search's pruner (trapezoid when null).
  /// Optional second pass over the solution boxes only (thesis §4.2.2: the LP method
  /// after the trapezoid method removes most of the clustering at a fraction of the
  /// cost of an LP-only search).
  const Pruner* filter = nullptr;
};

/// The most unknown joint variables one loop may have. A loop of n unknowns has closure
/// equations of 2^n terms and corner tables of 2^n values per equation and box, so
/// set-up time and memory grow 2 to 2.5 times with every joint (docs/ARCHITECTURE.md,
/// "Limits", gives the measured costs).
inline constexpr int kMaxLoopVariables = 14;

/// An error naming the loop if one has more than kMaxLoopVariables unknowns. Cheap:
/// it counts, and expands nothing. SolveMechanism and AssemblySession check it first.
Status CheckLoopSizes(const DhChain& chain);
Status CheckLoopSizes(const Assembly& assembly, const AssemblyFormulationOptions& options);

/// A report of `problem` before anything is solved: its path, name, the reader's
/// warnings and the settings of `options`.
SolveReport ReportFor(const Problem& problem, const SolverOptions& options);

/// The whole pipeline for a mechanism: formulate its closure equations, search under
/// `options` (and filter) as `strategy` says, then cluster, refine and certify.
/// Returns an error (not an exception) for a mechanism that cannot be formulated,
/// such as one with a loop of more than kMaxLoopVariables unknowns.
///
/// options.time_limit_s bounds all its searches together (the planner's race, both
/// phases, the filter), counted from the call; formulation and analysis come on top.
/// A search stopped by it, or by max_boxes or max_memory_bytes, gives an incomplete
/// report whose summary names the limit. When options.cancel is raised before the call
/// returns, the searches stop at their next box and the call returns
/// StatusCode::kCancelled with no report (the flag is left raised). options.progress
/// gets one non-decreasing share of the whole solve: the search (with elimination,
/// phase 1 for 0.9 and phase 2 for the rest; with a filter, the search for 0.9 and the
/// filter for the rest), and 1 once a complete solve is analysed.
StatusOr<SolveReport> SolveMechanism(const Problem& mechanism, const SolverOptions& options,
                                     const SolveStrategy& strategy = {});

/// The same for an assembly built in code (AssemblyBuilder): the report's `assembly`
/// holds every configuration's joint values and body poses, and the mobility.
StatusOr<SolveReport> SolveAssembly(const Assembly& assembly, const SolverOptions& options,
                                    const AssemblyFormulationOptions& formulation = {},
                                    const SolveStrategy& strategy = {});

}  // namespace constraint

#endif  // CONSTRAINT_PIPELINE_SOLVE_MECHANISM_H_
