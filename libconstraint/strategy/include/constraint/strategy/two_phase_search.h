#ifndef CONSTRAINT_STRATEGY_TWO_PHASE_SEARCH_H_
#define CONSTRAINT_STRATEGY_TWO_PHASE_SEARCH_H_

#include "constraint/formulate/elimination.h"
#include "constraint/search/branch_and_prune.h"

namespace constraint {

/// The two phases of thesis Tables 6.2 and 6.8.
struct TwoPhaseResult {
  SearchResult reduced;  ///< Phase 1: the reduced system over its own root boxes.
  /// Phase 2: the full system on the phase-1 solution boxes, each extended by the whole
  /// domain of the eliminated variables. Its solution boxes are the full system's, so
  /// AnalyzeSolutions certifies on the original equations.
  SearchResult full;
};

/// A reduced system's search options from the caller's: its solution boxes only seed
/// phase 2, which verifies its own, so they are not verified (Miranda's test and Newton
/// on each were a quarter of Dietmaier's solve). SolveTwoPhase and the planner's race.
SolverOptions PhaseOneOptions(const SolverOptions& options);

/// Phase 1 then phase 2, each under `options` (and `pruner`). If phase 1 is incomplete,
/// phase 2 still runs on what it found, and full.summary is marked incomplete; after a
/// cancel or at the time limit (counted from the start of the call over both phases)
/// phase 2 is not begun. options.progress: phase 1 counts for 0.9, phase 2 for the rest.
TwoPhaseResult SolveTwoPhase(const EquationSystem& full, const EliminatedSystem& eliminated,
                             const SolverOptions& options, const Pruner* pruner = nullptr);

/// Phase 2 alone, from a phase-1 result already at hand (the planner's race). Its time
/// limit counts from the start of the call; options.progress gets the share of its
/// searches (one per loop and phase-1 box, then the full system's) done.
TwoPhaseResult CompleteTwoPhase(const EquationSystem& full, const EliminatedSystem& eliminated,
                                SearchResult reduced, const SolverOptions& options,
                                const Pruner* pruner = nullptr);

}  // namespace constraint

#endif  // CONSTRAINT_STRATEGY_TWO_PHASE_SEARCH_H_
