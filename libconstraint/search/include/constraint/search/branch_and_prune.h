#ifndef CONSTRAINT_SEARCH_BRANCH_AND_PRUNE_H_
#define CONSTRAINT_SEARCH_BRANCH_AND_PRUNE_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "constraint/system/box.h"
#include "constraint/system/equation_system.h"
#include "constraint/search/pruner.h"
#include "constraint/search/solver_options.h"
#include "constraint/search/solver_summary.h"

namespace constraint {

/// What a branch-and-prune search returns: the solution boxes (every root of the
/// system in the search domain lies in one of them when the summary is complete)
/// and the statistics.
class SearchContinuation;

struct SearchResult {
  SolverSummary summary;
  std::vector<SolutionBox> solution_boxes;
  /// When a limit (boxes, memory, time) or a cancel stopped the search: the boxes it had
  /// not finished (bounds and charts). SolveFrom on them continues the search; its
  /// solution boxes and these then cover every root. Empty when the search is complete.
  std::vector<Box> unfinished;
  /// The same boxes with their corner tables and the search's table layout, for
  /// ResumeSearch (set with `unfinished`; shared, never modified).
  std::shared_ptr<const SearchContinuation> continuation;
};

/// The root boxes of the search: every combination of the chart pieces of the angle
/// variables (ChartPieces of their ranges) and the ranges of the length variables.
std::vector<Box> RootBoxes(const EquationSystem& system);

/// Algorithm 3.1: branch and prune over RootBoxes(system) with `pruner` (the
/// trapezoid pruner when null), repeating reduction while the volume shrinks below
/// ρ, bisecting the widest side, until boxes are empty or smaller than σ. Solution
/// boxes are verified with Miranda's test (rounding accounted for) or Newton from
/// the centre converging inside the box (§3.3).
/// Invalid options give a summary with Termination::kInvalidOptions, no exception.
SearchResult Solve(const EquationSystem& system, const SolverOptions& options,
                   const Pruner* pruner = nullptr);

/// The same search started from `roots` (chart coordinates, with their charts)
/// instead of RootBoxes: for example the solution boxes of a trapezoid search, to
/// filter them with a stronger pruner (the thesis's hybrid strategy, §4.2.2).
/// @throws std::invalid_argument if a root has the wrong size, lo > hi, or a side whose
/// width hi − lo is not finite.
SearchResult SolveFrom(const EquationSystem& system, const std::vector<Box>& roots,
                       const SolverOptions& options, const Pruner* pruner = nullptr);

/// Goes on with a search that a limit or a cancel stopped (`stopped`, a result of Solve,
/// SolveFrom or ResumeSearch on `system`, the same object, still alive), as if it had
/// not stopped: its unfinished boxes
/// in the order it would have taken them, each with its corner tables as they were
/// (not computed again), on the same table layout (not built again). The result's
/// counts and solution boxes are this run's; its resolved share is of the boxes it
/// started from. Without a continuation for `system` (e.g. `stopped` came from another
/// system), SolveFrom on `stopped.unfinished`.
SearchResult ResumeSearch(const EquationSystem& system, const SearchResult& stopped,
                          const SolverOptions& options, const Pruner* pruner = nullptr);

/// The bytes SolverOptions::max_memory_bytes counts for `count` solution boxes in n
/// variables (an estimate that errs high), for callers that keep the boxes of several
/// searches.
std::int64_t SolutionBoxesBytes(size_t count, int n);

/// The summary's message when a search stops at the memory limit `limit` (bytes).
std::string MemoryLimitMessage(std::int64_t limit);

/// The summary's message when a search stops at the time limit `limit_s` (seconds).
std::string TimeLimitMessage(double limit_s);

/// The time_limit_s for a search that starts now, in a solve limited to `limit_s`
/// seconds from `start`: 0 (no limit) when `limit_s` is 0; else what is left, and when
/// nothing is, the smallest positive time, so that the search stops at its first box.
/// For callers that run several searches under one limit.
double RemainingTimeLimit(double limit_s, std::chrono::steady_clock::time_point start);

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_BRANCH_AND_PRUNE_H_
