#ifndef CONSTRAINT_SEARCH_SOLVER_SUMMARY_H_
#define CONSTRAINT_SEARCH_SOLVER_SUMMARY_H_

#include <cstdint>
#include <string>

namespace constraint {

/// Why a solve stopped.
enum class Termination {
  kNotRun,         ///< Solve was not called, or the options were invalid.
  kComplete,       ///< Every box was resolved: no solution outside the returned boxes.
  kBoxLimit,       ///< SolverOptions::max_boxes was reached: the search is incomplete.
  kMemoryLimit,    ///< SolverOptions::max_memory_bytes would have been passed: incomplete.
  kTimeLimit,      ///< SolverOptions::time_limit_s was reached: incomplete.
  kCancelled,      ///< SolverOptions::cancel was raised: incomplete.
  kInvalidOptions, ///< The options failed IsValid; see `message`.
};

/// What a solve did, with the statistics of the thesis tables (Table 4.5 and others).
/// Defaults to "not run". Copyable value type.
struct SolverSummary {
  Termination termination = Termination::kNotRun;
  std::string message;
  std::int64_t processed_boxes = 0;  ///< Boxes taken from the list (initial ones included).
  std::int64_t box_reductions = 0;   ///< Passes of the reduction loop (Alg. 3.2, lines 3–11).
  std::int64_t bisections = 0;
  std::int64_t empty_boxes = 0;
  std::int64_t solution_boxes = 0;   ///< Boxes smaller than σ.
  std::int64_t verified_boxes = 0;   ///< Solution boxes passing Miranda's test or Newton's.
  std::int64_t initial_boxes = 0;    ///< Chart combinations times range pieces.
  /// Phase-2 boxes settled by Krawczyk's test without a search (two-phase search): each
  /// is counted as processed, and as a verified solution box or an empty one.
  std::int64_t proven_boxes = 0;
  /// Share of the root boxes' volume (in chart coordinates) removed as empty or reduced
  /// to solution boxes: 1 when complete; stopped by a limit or a cancel, how far the
  /// search got.
  double resolved_share = 0.0;
  double time_s = 0.0;

  bool complete() const { return termination == Termination::kComplete; }
  /// Adds the box counts of another search (processed … initial boxes; not the time,
  /// share or termination), as for searches that together make one.
  void AddCounts(const SolverSummary& other);
  /// One line: termination, boxes, solution boxes, time.
  std::string BriefReport() const;
  /// The statistics table, one quantity per line, in the thesis's order.
  std::string FullReport() const;
};

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_SOLVER_SUMMARY_H_
