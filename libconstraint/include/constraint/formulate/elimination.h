#ifndef CONSTRAINT_FORMULATE_ELIMINATION_H_
#define CONSTRAINT_FORMULATE_ELIMINATION_H_

#include <vector>

#include "constraint/solve/equation_system.h"
#include "constraint/status.h"

namespace constraint {

/// A system with some variables eliminated (thesis §6.1), and the way back.
struct EliminatedSystem {
  /// Necessary conditions in the kept variables only: every solution of the full
  /// system projects to a solution of these (their solution set may be larger).
  EquationSystem reduced;
  std::vector<int> kept;  ///< Reduced variable i is full variable kept[i].
  Monomial eliminated = 0;  ///< The eliminated variables, as full-system indices.
};

/// Eliminates `variables` (a mask of full-system variables, consecutive around loop
/// `loop`, with at least one variable of the loop kept). The loop t₁…tₙ = c is permuted
/// cyclically and split into L (the kept part) and R (from the first to the last
/// eliminated factor); then L = c′ R̄ (R̄ the conjugate, c′ a scalar), i.e.
/// C_l t_l = c′ C_r t_r over the monomials of each side (Eqs. 6.6–6.9). With
/// C_r = Q [R; 0] (Eigen's QR), the rows Q₂ᵀ C_l t_l = 0 (Eq. 6.13) no longer involve
/// the eliminated variables. Their rounding-error bounds include the residue of
/// Q₂ᵀ C_r ≠ 0 in floating point, so a search on them never discards a true solution.
///
/// Eliminating two consecutive axes that intersect (or are parallel) leaves dependent
/// equations whose solution set is larger than the true one's projection (thesis
/// §6.2.1); the caller chooses (or a planner does).
/// Errors: variables not consecutive or not all in the loop, another loop sharing them,
/// an eliminated length, or a right side whose monomials span all eight components.
StatusOr<EliminatedSystem> EliminateVariables(const EquationSystem& full, int loop,
                                              Monomial variables);

}  // namespace constraint

#endif  // CONSTRAINT_FORMULATE_ELIMINATION_H_
