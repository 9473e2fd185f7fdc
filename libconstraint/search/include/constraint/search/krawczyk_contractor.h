#ifndef CONSTRAINT_SEARCH_KRAWCZYK_CONTRACTOR_H_
#define CONSTRAINT_SEARCH_KRAWCZYK_CONTRACTOR_H_

#include <limits>
#include <map>
#include <mutex>
#include <vector>

#include "constraint/algebra/dense_multi_affine.h"
#include "constraint/algebra/multi_affine_polynomial.h"
#include "constraint/search/contractor.h"
#include "constraint/system/box.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// What KrawczykContractor::Contract did to a box.
enum class Contraction {
  kEmpty,      ///< The box holds no root of the equations.
  kNarrowed,   ///< The box shrank; every root it held is still in it.
  kUnchanged,  ///< Nothing could be shown (a singular or too wide box).
};

/// Krawczyk's operator as a contractor on every equation of a system (each polynomial
/// within its rounding bound, so also the combinations that elimination leaves, and
/// with m ≥ n equations; docs/ARCHITECTURE.md, "Rounding"). Every root of F in X lies in
/// K(X) = x̃ − Y F(x̃) + (I − Y J(X))(X − x̃) for any Y (here a least-squares inverse of
/// J(x̃)), so X ∩ K(X) keeps them all, and an empty intersection proves X holds none.
/// Couplings are not used: the whole system's roots are among F's.
///
/// Evaluated in double with every rounding bounded: F(x̃) within γ Σ|a||x̃^S| of its
/// computed value plus twice the equation's own bound γ·M(|X|) (the coefficients' error
/// at x̃, and what elimination leaves at a root x* ∈ X, which is only bounded there), and each
/// ∂F/∂x_k over X within Σ|a|(Π(|x̃| + r) − Π|x̃|) of its value at x̃ (r: the box's
/// radius). Keeps each chart combination's polynomials (behind a lock), so one
/// contractor serves many boxes of one system, on several threads. The system must
/// outlive it.
///
/// As a search's Contractor (SolverOptions::krawczyk_width) it tries only boxes whose
/// every side is at most `width`. Equations of at most `max_folded_variables` variables
/// are evaluated densely (folded one axis at a time), the others term by term.
class KrawczykContractor final : public Contractor {
 public:
  explicit KrawczykContractor(const EquationSystem& system,
                              double width = std::numeric_limits<double>::infinity(),
                              int max_folded_variables = DenseMultiAffine::kMaxDenseVariables);

  /// Narrows `box` to X ∩ K(X), repeatedly while a pass at least halves it and until
  /// every side is at most `enough` (0: as far as it goes).
  Contraction Contract(Box* box, double enough = 0.0) const;
  using Contractor::Contract;
  Monomial variables() const override { return variables_; }
  std::string name() const override { return "krawczyk"; }

 private:
  // An equation in one chart combination: the polynomial P, |P| (every coefficient's
  // magnitude) and the rounding bound's magnitudes M. Densely over its own variables,
  // folded one axis at a time (a few times cheaper than term by term on a loop's 16 or
  // 64 monomials): `folded` holds, per monomial, the coefficients of P, |P|, |P| and M,
  // which EvaluateRow folds at once at x̃, |X|, |x̃| and |X|. With more variables than
  // max_folded_variables, `folded` is empty and the three keep their terms.
  struct ChartEquation {
    std::vector<int> variables;  // axis a of `folded` is variable variables[a]
    std::vector<double> folded;  // 4 × 2^k
    MultiAffinePolynomial polynomial, abs_polynomial, magnitudes;
    double coefficient_error;  // γ: |exact − computed coefficient| ≤ γ · magnitude
    double evaluation_error;   // γ covering the evaluations' roundings (InCharts)
  };
  PruneOutcome DoContract(BoxView box, Monomial changed) const override;
  const std::vector<ChartEquation>& InCharts(Monomial far_charts) const;
  // Row f_j of the operator: its value at the centre within `value_error`, and its
  // gradient's enclosure over the box (`jr` ± `rr`, n entries each).
  static void EvaluateRow(const ChartEquation& e, int n, const double* centre, const double* centre_mag,
                          const double* box_mag, double* value, double* value_error, double* jr, double* rr);

  const EquationSystem& system_;
  double width_;
  int max_folded_variables_;
  Monomial variables_;
  mutable std::mutex lock_;  // guards charts_; its nodes never move once made
  mutable std::map<Monomial, std::vector<ChartEquation>> charts_;
};

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_KRAWCZYK_CONTRACTOR_H_
