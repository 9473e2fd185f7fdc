#ifndef CONSTRAINT_SEARCH_SOLVER_OPTIONS_H_
#define CONSTRAINT_SEARCH_SOLVER_OPTIONS_H_

#include <cstdint>
#include <functional>
#include <string>

#include "constraint/search/cancel_token.h"

namespace constraint {

/// Settings of a branch-and-prune solve (Algorithms 3.1–3.2). Plain struct with the
/// thesis's defaults; check with IsValid before use (Solve does).
struct SolverOptions {
  /// Resolution σ: a box whose every side (in chart coordinates t, or length units)
  /// is below σ is a solution box. Thesis: 1e-4 for isolated solutions, 1e-2 for
  /// motion sets.
  double sigma = 1e-4;
  /// Box reduction repeats while the volume shrinks to at most ρ times its value.
  double rho = 0.5;
  /// Worker threads (oneTBB); 1 runs on the calling thread. At most kMaxThreads.
  int threads = 1;
  static constexpr int kMaxThreads = 1024;
  /// Miranda's test and Newton from the centre on every solution box (Alg. 3.2, line
  /// 13). Off only for intermediate searches whose boxes are checked later.
  bool verify_solution_boxes = true;
  /// Boxes whose every side is at most this are also narrowed by Krawczyk's operator
  /// (KrawczykContractor) after the trapezoid pruning: near a simple root it shrinks the
  /// box onto it in two or three passes, so each isolated root ends as one solution box
  /// instead of a cluster. 0 (the default, as in the thesis) never; it pays on small
  /// systems with isolated roots (an arm's reduced IK system: 6× fewer boxes), less on
  /// large ones, where each attempt evaluates every equation.
  double krawczyk_width = 0.0;
  /// On a motion set, Newton from a solution box's centre usually lands on the set
  /// beside the box. When set, a second Newton run starts from that point moved along
  /// the set towards the centre: about twice as many boxes of a curve are verified
  /// (thesis sense, §3.3.2), at the cost of the second run on every solution box.
  bool verify_along_solution_set = false;
  /// Stop (incomplete) after this many processed boxes; 0 means no limit.
  std::int64_t max_boxes = 0;
  /// Stop (incomplete, Termination::kMemoryLimit) before the search's boxes would take
  /// more than this many bytes: the search lists of all threads, the boxes handed
  /// between them and the solution boxes found. Counted per search (one Solve or
  /// SolveFrom call), not the system or the root boxes. 0 means no limit. The default
  /// leaves room for the analysis of the boxes, which took about 1.7 times as much
  /// again on a motion set stopped at the limit.
  std::int64_t max_memory_bytes = kDefaultMaxMemoryBytes;
  static constexpr std::int64_t kDefaultMaxMemoryBytes = std::int64_t{1} << 30;  // 1 GiB
  /// Stop (incomplete, Termination::kTimeLimit) once the search has run this many
  /// seconds (wall time, from the start of the Solve or SolveFrom call; the pipeline,
  /// SolveMechanism, counts from its own start over all its searches). Checked before
  /// each box, so it overshoots by at most one box's reduction. 0 means no limit.
  double time_limit_s = 0.0;
  /// Called now and then with the share of the work done, in [0, 1] and never
  /// decreasing, and with 1 when the search completes (not when a limit or a cancel
  /// stops it). For one search the share is of the search volume resolved. Runs on a
  /// solving thread (with threads > 1 not always the caller's), never on two at once;
  /// keep it cheap.
  std::function<void(double)> progress;
  /// Raised from any thread, stops the search before its next box (incomplete,
  /// Termination::kCancelled; the unfinished boxes are kept as for max_boxes). The
  /// pipeline (SolveMechanism) then returns StatusCode::kCancelled. Searches only read
  /// the flag; lowering it again is the caller's (CancelToken::Clear). Copies of the
  /// options share the token (the pipeline hands copies to its searches): assign a
  /// fresh CancelToken() to a copy to cancel it apart.
  CancelToken cancel;

  /// True if every field is in range; otherwise false with a message naming the
  /// field and the bound it violates.
  bool IsValid(std::string* why) const;
};

/// `progress` as one stage of a longer solve: the returned callback reports
/// from + f·(to − from) for a stage's share f in [0, 1], so that stages in order report
/// one non-decreasing share. Empty when `progress` is. @pre 0 <= from <= to <= 1.
std::function<void(double)> ProgressStage(const std::function<void(double)>& progress,
                                          double from, double to);

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_SOLVER_OPTIONS_H_
