#ifndef CONSTRAINT_SEARCH_KRAWCZYK_H_
#define CONSTRAINT_SEARCH_KRAWCZYK_H_

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "constraint/system/box.h"
#include "constraint/system/equation_system.h"
#include "constraint/system/loop_closure.h"

namespace constraint {

/// The Krawczyk test on the square system of the primary equations and the couplings
/// (docs/ARCHITECTURE.md, "Couplings"): true only if `box` (chart coordinates, with its
/// charts) provably holds exactly one root of them. K(X) = x̃ − A F(x̃) + (I − A J(X))(X − x̃)
/// with x̃ the centre, J(X) an interval enclosure of the Jacobian over X and A ≈ mid J(X)⁻¹;
/// K(X) inside the interior of X proves it. Each loop equation is affine in each variable,
/// so its partial derivative over X is the hull of its difference quotients between
/// opposite corners, enclosed by the loop products in interval arithmetic (each constant
/// within its radius); a coupling's g = θ_b − ratio·θ_a − offset has dθ/dt = 2/(1+t²).
/// False (nothing claimed) when the system is not square, an equation is a combination
/// left by elimination, a side has zero width, or a driving angle's turn splits the box.
bool KrawczykProves(const EquationSystem& system, const Box& box);

/// Krawczyk's operator in midpoint-radius form, with every rounding of double accounted
/// for (docs/ARCHITECTURE.md, "Rounding"). Given m equations F in n variables at x̃:
/// `f` (m values, each within `f_err` of the exact one), `jac` and `jac_rad` (m × n, row
/// major: every derivative over the box X within jac_rad of jac), any Y (n × m, column
/// major, as Eigen stores it) and `radius` (n: |x − x̃| ≤ radius over X). Then row i of
/// K(X) = x̃ − Y F(x̃) + (I − Y J(X))(X − x̃) lies within reach[i] of x̃_i − shift[i], with
/// shift = Y f in double. Both KrawczykContractor and the certificate (CertifyRoot) take
/// their steps from it.
void KrawczykRows(int m, int n, const double* y, const double* f, const double* f_err, const double* jac,
                  const double* jac_rad, const double* radius, double* shift, double* reach);

/// Krawczyk's test around one point x for the primary equations of a system without
/// couplings (docs/ARCHITECTURE.md, "Rounding"): F(x) and J(x) are the loop products and
/// their derivatives in double with bounds on their errors
/// (LoopClosure::EvaluateGradientBounded), and over a box around x the derivatives
/// differ from J(x) by at most Σ_j ρ_j |∂²F/∂x_i∂x_j| (LoopClosure::SecondDerivativeBounds:
/// F is affine in each variable). Built once per point, then tried on boxes around it:
/// about n³ operations per box, against the 2ⁿ interval corners of KrawczykProves. The
/// certificate (CertifyRoot) and the two-phase search's proofs of phase-2 seeds use it.
class KrawczykAtPoint {
 public:
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 20, 20>;

  /// Nothing when no test can be made at x: a system with couplings, not square (as many
  /// primary equations as variables, at most 20), an equation that is a combination left
  /// by elimination, or J(x) singular, nearly so (rcond below 10⁻¹⁵) or not finite.
  static std::optional<KrawczykAtPoint> At(const EquationSystem& system, Monomial far_charts,
                                           std::vector<double> x);

  /// True only if K(box) = x − A F(x) + (I − A J)(box − x) lies in the interior of
  /// `box` (which must contain x, in the charts given to At): then the primary equations
  /// have exactly one root in `box`, and it lies in K(box), which `image` (if not null)
  /// gets. NaN fails, and so does a box in other charts.
  bool Holds(const Box& box, Box* image = nullptr) const;

  const std::vector<double>& x() const { return x_; }
  /// A ≈ J(x)⁻¹, and |A| elementwise.
  const Matrix& precondition() const { return precondition_; }
  const Matrix& magnitude_of_precondition() const { return magnitude_; }
  /// F(x) for primary equation r (in primary_equations() order), in double, and a bound
  /// on its error.
  double value(int r) const;
  double error(int r) const;
  /// The Newton point x − A F(x), in double (no bound: for refining x only).
  std::vector<double> NewtonPoint() const;

 private:
  KrawczykAtPoint() = default;
  const EquationSystem* system_ = nullptr;
  Monomial far_charts_ = 0;
  std::vector<double> x_;
  std::vector<LoopClosure::BoundedProduct> loop_at_x_;                // per loop
  std::vector<std::vector<LoopClosure::BoundedProduct>> gradient_;  // per loop, per variable
  Matrix precondition_, magnitude_;
};

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_KRAWCZYK_H_
