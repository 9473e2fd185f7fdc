#ifndef CONSTRAINT_SEARCH_NEWTON_H_
#define CONSTRAINT_SEARCH_NEWTON_H_

#include <span>
#include <vector>

#include "constraint/algebra/dense_multi_affine.h"
#include "constraint/algebra/multi_affine_polynomial.h"
#include "constraint/system/equation_system.h"

namespace constraint {

struct NewtonOptions {
  int max_iterations = 20;
  /// Converged when a step is below this, relative to 1 + |x|∞.
  double step_tolerance = 1e-13;
  /// Also converged when the steps stop shrinking below this (relative to 1 + |x|∞)
  /// and the residual is at most stagnation_residual: near a singularity, J⁻¹ times
  /// the rounding of f keeps the steps above step_tolerance at the root itself.
  double stagnation_tolerance = 1e-9;
  double stagnation_residual = 1e-12;
  /// Give up when an iterate leaves this bound (the chart coordinates are O(1)).
  double divergence_bound = 1e6;
  /// Give up when an iterate is farther than this from x0 (max norm): a caller that
  /// only wants a root near x0 need not follow Newton elsewhere.
  double max_distance = 1e300;
};

struct NewtonResult {
  bool converged = false;
  std::vector<double> x;
  double residual = 0.0;  ///< max |f_j(x)|.
  int iterations = 0;
  int jacobian_rank = 0;  ///< Numerical rank of the Jacobian at the last step (1e-8 relative).
};

/// Newton's method on f(x) = 0 from x0, with minimum-norm least-squares steps, so it
/// also converges onto a positive-dimensional solution set or for m ≠ n. Derivatives
/// are exact (each f is affine in each variable; Eq. 3.27).
NewtonResult NewtonSolve(std::span<const DenseMultiAffine> equations, std::vector<double> x0,
                         const NewtonOptions& options = {});
/// The same on polynomials kept as terms (converted to dense once per call).
NewtonResult NewtonSolve(std::span<const MultiAffinePolynomial> equations, std::vector<double> x0,
                         const NewtonOptions& options = {});

/// The same on `equations` (in the charts `far_charts`) and the couplings of `system`
/// (CouplingResidualAt: g = q_b − ratio·q_a − offset, dθ/dt = 2/(1+t²)); the residual is
/// the largest of both. Without couplings it is the one above.
NewtonResult NewtonSolve(std::span<const DenseMultiAffine> equations, const EquationSystem& system,
                         Monomial far_charts, std::vector<double> x0, const NewtonOptions& options = {});

/// From a point x of a positive-dimensional solution set, the point x + P (target − x)
/// with P the projection onto the null space of the Jacobian at x (singular values
/// below 1e-8 relative): a first-order step along the set towards `target`.
std::vector<double> StepAlongSolutionSet(std::span<const DenseMultiAffine> equations,
                                         std::span<const double> x, std::span<const double> target);

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_NEWTON_H_
