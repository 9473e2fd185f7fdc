#ifndef CONSTRAINT_STRATEGY_ELIMINATION_PLANNER_H_
#define CONSTRAINT_STRATEGY_ELIMINATION_PLANNER_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "constraint/formulate/elimination.h"
#include "constraint/search/branch_and_prune.h"

namespace constraint {

/// One way to solve a system: the plain system (no eliminations) or a set of
/// eliminations, one per loop (thesis chapter 6).
struct EliminationCandidate {
  std::vector<LoopElimination> eliminations;
  std::string description;  ///< "plain system" or e.g. "eliminate theta1, theta6".
  std::optional<EliminatedSystem> reduced;  ///< The reduced system, when eliminating.
  /// The §6.2.1 candidate (`eliminations` empty, `reduced` set): the pairs formulated at
  /// once, each from its own cyclic permutation (EliminatePairsRedundantly).
  std::vector<LoopElimination> redundant_pairs;
  /// The least separation of its eliminated pairs' axes: the sine of their angle times
  /// their distance over the loop's size (1 without pairs). Axes near meeting leave
  /// reduced equations near the degenerate case of thesis §6.2.1, whose searches keep
  /// many more solution boxes: the planner tries well-separated pairs first.
  double separation = 1.0;
};

/// The eliminations a planner may consider, from the loops' structure: runs of two
/// consecutive angles of one loop, or three whose axes meet in a point (a wrist or a
/// spherical joint), that no other loop shares, each with the right side taking the
/// constant after the run (Eq. 6.6) or the one before it. Pairs of axes that intersect
/// or are parallel are left out with the reason in `rejected`: their reduced equations
/// have a larger solution set than the true one (thesis §6.2.1: θ5, θ6 of 6r-16).
/// Combinations over several loops take one option (or none) per loop. Every candidate
/// comes with its reduced system; PlanElimination assembles only those it races.
std::vector<EliminationCandidate> EliminationCandidates(const EquationSystem& full,
                                                        std::vector<std::string>* rejected);

/// The planner's choice, with the race that made it.
/// The race's measure of what a box of `system` costs, in corner values: those of its
/// corner tables (2^n_j per equation of n_j variables), which filling and pruning a box
/// visit, plus a fixed 256 for the rest of its handling (fitted to the time per box of
/// systems of 2 × 8 and 7 × 64 values). The challengers' budget is in boxes times this.
double BoxWork(const EquationSystem& system);

/// One search of the race: the candidate, the boxes it processed, and BoxWork of its
/// system (the reduced one of an elimination).
struct RaceEntry {
  std::string description;
  std::int64_t boxes = 0;
  double box_work = 0.0;
};

struct EliminationPlan {
  EliminationCandidate chosen;   ///< Empty eliminations: the plain system.
  std::string reason;            ///< One line for the summary.
  std::int64_t probe_boxes = 0;  ///< Boxes processed by the race, the winner's included.
  /// The race's searches, the favourite first (empty when only one candidate ran).
  std::vector<RaceEntry> race;
  double probe_time_s = 0.0;
  /// Of probe_time_s, the time formulating the chosen candidate took (its loops'
  /// reductions and their assembly): a solve given the choice spends it too.
  double formulation_time_s = 0.0;
  /// The winner's completed search (the reduced system's, i.e. phase 1, if it
  /// eliminates), so that the caller need not repeat it.
  SearchResult search;
  std::vector<std::string> rejected;
};

/// Chooses by structure and races where structure may be wrong (README, "Method"): the
/// candidates and the plain system are ordered by what their structure predicts. A
/// favourite that eliminates three variables or more, more than any other candidate (a
/// wrist's or three parallel axes' determined triple), runs alone; the others race only
/// if it stops at max_boxes. Any other first (the favourite) races the second and the
/// plain system, which together may do a fifth of the favourite's work (boxes times
/// BoxWork); the first to complete wins. Each search resumes where its slice stopped
/// (ResumeSearch), so the winner's search is never repeated. Every
/// candidate is a correct formulation (the reduced systems are necessary conditions,
/// and the chosen one is followed by phase 2 on the full system), so the race only
/// decides speed, never the answer. A plan depends only on the system: a caller
/// solving it again may keep it.
/// The race honours options.cancel, max_memory_bytes and time_limit_s (from the
/// planner's start) as one search would: stopped, `search` is the candidate's
/// incomplete search so far, with the reason. max_boxes bounds each candidate's search:
/// one that reaches it leaves the race and the others go on (a degenerate favourite can
/// fill it with a curve's boxes in phase 1), and when all have reached it, `search` is
/// the favourite's incomplete one. options.progress gets the share of the
/// favourite's root boxes done, 1 when the winner completes.
EliminationPlan PlanElimination(const EquationSystem& full, const SolverOptions& options,
                                const Pruner* pruner = nullptr);

}  // namespace constraint

#endif  // CONSTRAINT_STRATEGY_ELIMINATION_PLANNER_H_
