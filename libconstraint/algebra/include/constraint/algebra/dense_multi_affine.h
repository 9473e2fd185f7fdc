#ifndef CONSTRAINT_ALGEBRA_DENSE_MULTI_AFFINE_H_
#define CONSTRAINT_ALGEBRA_DENSE_MULTI_AFFINE_H_

#include <span>
#include <vector>

#include "constraint/algebra/multi_affine_polynomial.h"

namespace constraint {

/// A multi-affine polynomial stored densely over its own k variables, for evaluating
/// value and gradient many times (Newton). Entry c of the 2^k coefficients belongs to
/// the monomial of the variables whose bit is set in c. Folding one axis at a time
/// (f = f₀ + x f₁) gives the value in 2^k multiply-adds and the gradient in about
/// 2^(k+1) more, where the term-by-term sum costs k per term for each.
///
/// Polynomials of more than kMaxDenseVariables variables keep their terms and are
/// evaluated term by term. Copyable value type.
class DenseMultiAffine {
 public:
  static constexpr int kMaxDenseVariables = 10;  // 2 × 8 KiB of stack per evaluation

  DenseMultiAffine() = default;
  explicit DenseMultiAffine(const MultiAffinePolynomial& p);
  /// From dense coefficients already: entry c belongs to the monomial of the variables
  /// variables[a] whose bit a is set in c. @pre coefficients.size() == 2^variables.size()
  /// and variables.size() ≤ kMaxDenseVariables.
  DenseMultiAffine(std::vector<int> variables, std::vector<double> coefficients)
      : variables_(std::move(variables)), coefficients_(std::move(coefficients)) {}

  /// Value at x (x[i] is variable i). @pre x.size() > every variable index.
  double Evaluate(std::span<const double> x) const;
  /// Value at x, with the gradient written to `gradient` (same size as x).
  double EvaluateWithGradient(std::span<const double> x, std::span<double> gradient) const;

 private:
  std::vector<int> variables_;        // axis a is variable variables_[a]
  std::vector<double> coefficients_;  // 2^k entries, or empty for a sparse polynomial
  MultiAffinePolynomial sparse_;      // used when there are too many variables
};

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_DENSE_MULTI_AFFINE_H_
