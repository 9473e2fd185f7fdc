#ifndef CONSTRAINT_SYSTEM_EQUATION_SYSTEM_H_
#define CONSTRAINT_SYSTEM_EQUATION_SYSTEM_H_

#include <span>
#include <string>
#include <vector>

#include "constraint/algebra/multi_affine_polynomial.h"
#include "constraint/system/coupling_equation.h"
#include "constraint/system/loop_closure.h"
#include "constraint/system/variable.h"

namespace constraint {

/// One multi-affine equation f = 0 of a system: a component of a loop product.
struct Equation {
  MultiAffinePolynomial polynomial;  ///< In the near chart of every angle.
  /// Coefficient-wise bound on the magnitudes summed to form `polynomial`
  /// (LoopClosure::ExpandMagnitudes), for rounding-error bounds.
  MultiAffinePolynomial magnitudes;
  int loop = 0;          ///< Index into EquationSystem::loops().
  /// DualQuaternion component 0..7; -1 for a linear combination of the loop's
  /// components (variable elimination, thesis §6.1), which certification does not use.
  int component = 0;
  bool redundant = false;  ///< Implied by the others (thesis ch. 5); not used to certify.
};

/// Multi-affine equations over joint variables, together with the loop products they
/// come from. Immutable once built; all search state lives elsewhere.
///
/// Invariant: every equation is non-zero and uses only variables 0..n-1; the loops
/// evaluate, component by component, to the equations' polynomials.
class EquationSystem {
 public:
  /// `length_unit`: the unit of the loops' translations and of the length variables'
  /// search coordinates (BuildClosureSystem's LengthUnit; 1 means the file's units).
  /// @throws std::invalid_argument if an equation uses an unknown variable or loop.
  EquationSystem(std::vector<Variable> variables, std::vector<LoopClosure> loops,
                 std::vector<Equation> equations, double length_unit = 1.0);

  const std::vector<Variable>& variables() const { return variables_; }
  const std::vector<LoopClosure>& loops() const { return loops_; }
  const std::vector<Equation>& equations() const { return equations_; }
  int num_variables() const { return static_cast<int>(variables_.size()); }
  /// The loops' translations are the mechanism's divided by this (a power of two).
  double length_unit() const { return length_unit_; }
  int num_equations() const { return static_cast<int>(equations_.size()); }
  /// Equations that are not multi-affine (couplings, ARCHITECTURE "Couplings"): the
  /// search contracts them and certification includes them.
  const std::vector<CouplingEquation>& couplings() const { return couplings_; }
  /// Primary equations and couplings: the count a square system has n of.
  int num_certified_equations() const {
    return static_cast<int>(primary_.size() + couplings_.size());
  }
  /// Indices of the non-redundant equations, the ones certification uses.
  const std::vector<int>& primary_equations() const { return primary_; }
  /// Mask of the angle variables.
  Monomial angle_variables() const { return angles_; }
  std::vector<std::string> VariableNames() const;

  /// The polynomial of equation `index` with the angles in `far_charts` in the far chart:
  /// every far-chart angle of the equation's loop flips (f₀ + f₁t becomes f₁ − f₀t'),
  /// also one that the near-chart polynomial does not contain.
  MultiAffinePolynomial ChartPolynomial(int index, Monomial far_charts) const;
  /// Its magnitude bound in the same charts.
  MultiAffinePolynomial ChartMagnitudes(int index, Monomial far_charts) const;

 private:
  std::vector<Variable> variables_;
  std::vector<LoopClosure> loops_;
  std::vector<Equation> equations_;
  friend EquationSystem WithCouplings(EquationSystem system,
                                      std::vector<CouplingEquation> couplings);
  std::vector<int> primary_;
  std::vector<CouplingEquation> couplings_;
  Monomial angles_ = 0;
  double length_unit_ = 1.0;
};

/// `system` with `couplings` added to its equations.
/// @throws std::invalid_argument if a coupling names an unknown variable, its a side is
/// not an angle, its b side's kind differs from b_is_angle, or ratio is zero or not finite.
EquationSystem WithCouplings(EquationSystem system, std::vector<CouplingEquation> couplings);

/// The most variables one loop of BuildClosureSystem may have (the corner tables' limit).
inline constexpr int kMaxClosureVariables = 20;

/// The length unit of a system of `loops`: the power of two nearest the longest
/// translation among their constant factors, leaving out translations within their
/// rounding radius (1 if there is none).
double LengthUnit(const std::vector<LoopClosure>& loops);

/// Appends loop `loop`'s closure equations, from its expansion and magnitudes, to
/// `equations` as BuildClosureSystem does (`implied`: all of them redundant).
void AppendClosureEquations(int loop, const DualQuaternion<MultiAffinePolynomial>& product,
                            const DualQuaternion<MultiAffinePolynomial>& magnitudes, double gamma, bool implied,
                            bool with_redundant_equation, std::vector<Equation>* equations);

/// `loop` with its constants' translations (and their radii) divided by `length_unit`,
/// a power of two, so exactly.
LoopClosure InLengthUnit(const LoopClosure& loop, double length_unit);

/// Builds the closure equations of `loops`, with lengths in units of their
/// LengthUnit (the constants' translations divided by it, and the length
/// variables' Variable::scale set to it, both exactly): components i, j, k, εi, εj, εk of each
/// product, plus ε (marked redundant) when `with_redundant_equation` (thesis §5.1).
/// Components that vanish identically (e.g. the dual part of a spherical chain) are
/// left out, since they constrain nothing: only those zero within their own rounding
/// bound (VanishesWithinRounding), never one that is small beside the others.
/// @throws std::invalid_argument, before expanding anything, if a loop has more than
/// kMaxClosureVariables variables. The loops from index `independent_loops`
/// on are implied by the others (redundant loops, cyclic permutations; thesis ch. 5):
/// all their equations are marked redundant. Negative means all loops are independent.
EquationSystem BuildClosureSystem(std::vector<Variable> variables, std::vector<LoopClosure> loops,
                                  bool with_redundant_equation, int independent_loops = -1);

}  // namespace constraint

#endif  // CONSTRAINT_SYSTEM_EQUATION_SYSTEM_H_
