#ifndef CONSTRAINT_FORMULATE_ELIMINATION_H_
#define CONSTRAINT_FORMULATE_ELIMINATION_H_

#include <array>
#include <optional>
#include <vector>

#include "constraint/algebra/dual_quaternion.h"
#include "constraint/algebra/interval.h"
#include "constraint/algebra/multi_affine_polynomial.h"

#include "constraint/system/constant_slot.h"
#include "constraint/system/equation_system.h"
#include "constraint/status.h"

namespace constraint {

/// Where the loop is split (Eq. 6.6): the right side runs from the first to the last
/// eliminated joint, and may also take the constant factor after it (as the thesis
/// does), the one before it, or both. The conditions are equivalent; their linear
/// combinations, and so how well the trapezoid method prunes with them, are not
/// (6r-16 with θ6, θ1 eliminated: 266 boxes with the trailing constant, 1526 without).
enum class EliminationSplit {
  kEliminatedOnly,
  kWithTrailingConstant,
  kWithLeadingConstant,
  kWithBothConstants,
};

/// What to eliminate from one loop.
struct LoopElimination {
  int loop = 0;
  Monomial variables = 0;  ///< Full-system variables, consecutive around the loop.
  EliminationSplit split = EliminationSplit::kWithTrailingConstant;
};

/// Eq. 6.20 for a loop that loses two angles a < b with R of full rank: the monomials of
/// the right side follow from the left side, v = c′(1, t_a, t_b, t_a t_b) = C_r⁺ L.
/// Evaluated in interval arithmetic over a phase-1 box, v bounds t_a and t_b (their
/// ratios), so phase 2 starts from narrow boxes instead of whole charts.
struct PairRecovery {
  LoopClosure left;  ///< The left side, in full-system variables.
  int a = -1, b = -1;  ///< The eliminated angles (full-system indices), a < b.
  std::array<double, 32> pseudo_inverse{};  ///< C_r⁺, 4 × 8, row-major.
  /// Bound on ‖C_r⁺ C_r − I‖∞ (with its own rounding): v = C_r⁺L ± this · |v|.
  double inverse_error = 0.0;
};

/// Phase 2 of a loop that loses three angles: a spherical wrist or joint (the planner
/// eliminates three only where their axes meet), or three parallel axes. The right side
/// is c₀ r_z(θ₀) c₁ r_z(θ₁) c₂ r_z(θ₂) c₃, and it equals the left side's conjugate up to
/// scale; over a phase-1 box the three angles follow in closed form
/// (EncloseRotationTriple, EncloseParallelTriple), so phase 2 starts from narrow boxes
/// instead of every chart combination (docs/ARCHITECTURE.md, "Phase 2 of a wrist").
struct TripleRecovery {
  LoopClosure left;  ///< The left side, in full-system variables.
  std::array<int, 3> angles{};  ///< Full-system indices, in the right side's order.
  /// c₀ … c₃: the constants around the angles (products of the factors between them, 1
  /// where there are none), enclosing the exact ones.
  std::array<DualQuaternion<Interval>, 4> constants{};
  /// c₁ and c₂ turn about z exactly (their rotations' x and y parts exact zeros): the
  /// axes are parallel and EncloseParallelTriple applies; else EncloseRotationTriple.
  bool parallel_axes = false;
};

/// A system with some variables eliminated (thesis §6.1), and the way back.
struct EliminatedSystem {
  /// Necessary conditions in the kept variables only: every solution of the full
  /// system projects to a solution of these (their solution set may be larger).
  EquationSystem reduced;
  std::vector<int> kept;  ///< Reduced variable i is full variable kept[i].
  Monomial eliminated = 0;  ///< The eliminated variables, as full-system indices.
  /// The eliminated variables of each loop, as given (their loops share none).
  std::vector<LoopElimination> eliminations;
  /// Per elimination, Eq. 6.20's recovery when it applies (two angles, R full rank).
  std::vector<std::optional<PairRecovery>> recoveries;
  /// Per elimination, the closed form of three eliminated angles when it applies.
  std::vector<std::optional<TripleRecovery>> triple_recoveries;
};

/// One loop's share of an elimination: the loop's left side L and the equations
/// Q₂ᵀ C_l t_l = 0 (EliminateVariables below), both in full-system variables. A loop's
/// reduction does not depend on the other loops', so a planner weighing combinations of
/// several loops' eliminations reduces each loop once and assembles only the systems it
/// searches.
struct LoopReduction {
  LoopElimination elimination;
  LoopClosure left;
  std::vector<Equation> equations;
  std::optional<PairRecovery> recovery;  ///< Eq. 6.20, when it applies.
  std::optional<TripleRecovery> triple_recovery;  ///< Three angles' closed form, when it applies.
};

/// Reduces one loop as EliminateVariables does, with the same errors.
StatusOr<LoopReduction> ReduceLoop(const EquationSystem& full, const LoopElimination& elimination);

/// ReduceLoop for a loop whose one constant factor, the slot, changes from solve to
/// solve (a robot's target; docs/ARCHITECTURE.md, "IK: refilling the target"). The
/// split, the right side's QR and its residue are computed once; a value costs the
/// left side's refill (ConstantSlotExpansion) and the combination of its rows.
/// Copyable value type.
class SlottedLoopReduction {
 public:
  /// `slot` indexes a constant factor of `elimination.loop` in `full`, whose value there
  /// is ignored. Errors: as ReduceLoop, or the slot on the eliminated side (R's QR would
  /// depend on it).
  static StatusOr<SlottedLoopReduction> Create(const EquationSystem& full, const LoopElimination& elimination,
                                               int slot);
  /// ReduceLoop's result on the loop with `value` (within `radius`) in the slot.
  /// Errors: no equation is left.
  StatusOr<LoopReduction> Fill(const DualQuaternion<double>& value, const DualQuaternion<double>& radius) const;

 private:
  LoopElimination elimination_;
  ConstantSlotExpansion left_;
  std::vector<std::array<double, 8>> rows_;  ///< Q₂ᵀ, one weight per component.
  std::vector<double> eta_;                  ///< Each row's residue, in unit roundoffs.
  std::optional<PairRecovery> recovery_;     ///< Its left side set by Fill.
  std::optional<TripleRecovery> triple_recovery_;  ///< Likewise.
};

/// The system EliminateVariables returns for these loops' reductions (one per loop, in
/// this order). Errors: no reduction, or a loop named twice.
StatusOr<EliminatedSystem> AssembleElimination(const EquationSystem& full,
                                               const std::vector<LoopReduction>& reductions);

/// The system EliminatePairsRedundantly returns for these pairs' reductions (one loop).
/// Errors: no pair, the pairs not all in one loop, or a loop variable no equation keeps.
StatusOr<EliminatedSystem> AssembleRedundantPairs(const EquationSystem& full,
                                                  const std::vector<LoopReduction>& pairs);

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
StatusOr<EliminatedSystem> EliminateVariables(
    const EquationSystem& full, int loop, Monomial variables,
    EliminationSplit split = EliminationSplit::kWithTrailingConstant);

/// Eliminations from several loops at once (one per loop): each named loop is replaced
/// by its reduced equations, the other loops keep theirs. This is how a parallel robot's
/// legs lose their spherical joints (thesis §6.2.2, the 3-RPS).
StatusOr<EliminatedSystem> EliminateVariables(const EquationSystem& full,
                                              const std::vector<LoopElimination>& eliminations);

/// Thesis §6.2.1: different pairs eliminated from different cyclic permutations of one
/// loop, all at once. The loop's equations are replaced by the reduced equations of
/// every pair in `pairs` (each in the loop's other variables); no variable is dropped,
/// so `kept` is every variable and phase 2 is the full system on the same boxes. The
/// pairs' solution sets meet in the true one even where one pair alone would leave a
/// larger set. Errors: as EliminateVariables, or a loop variable no equation keeps.
StatusOr<EliminatedSystem> EliminatePairsRedundantly(const EquationSystem& full,
                                                     const std::vector<LoopElimination>& pairs);

}  // namespace constraint

#endif  // CONSTRAINT_FORMULATE_ELIMINATION_H_
