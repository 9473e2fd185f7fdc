#ifndef CONSTRAINT_ALGEBRA_MULTI_AFFINE_POLYNOMIAL_H_
#define CONSTRAINT_ALGEBRA_MULTI_AFFINE_POLYNOMIAL_H_

#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace constraint {

/// A set of variables (indices 0..63) as a bit mask; a multi-affine monomial is the
/// product of the variables in its set.
using Monomial = std::uint64_t;

inline constexpr int kMaxVariables = 64;

/// A polynomial that is affine in each variable separately: Σ a_S Π_{i∈S} x_i.
///
/// Terms are kept sorted by monomial with no zero coefficients, so two equal
/// polynomials have equal term lists. The product of two polynomials that share a
/// variable would not be multi-affine and is rejected. Copyable value type.
class MultiAffinePolynomial {
 public:
  struct Term {
    Monomial monomial;
    double coefficient;
  };

  MultiAffinePolynomial() = default;
  MultiAffinePolynomial(double constant);  // NOLINT: constants embed implicitly
  /// The polynomial x_index. @throws std::invalid_argument if index is not in 0..63.
  static MultiAffinePolynomial Variable(int index);
  /// Σ of the terms: sorted by monomial, equal monomials summed in that order, zero
  /// coefficients dropped.
  static MultiAffinePolynomial FromTerms(std::vector<Term> terms) { return MultiAffinePolynomial(std::move(terms)); }
  /// The same without sorting or merging. @pre the monomials strictly increase and no
  /// coefficient is zero (unchecked).
  static MultiAffinePolynomial FromSortedTerms(std::vector<Term> terms) {
    MultiAffinePolynomial p;
    p.terms_ = std::move(terms);
    return p;
  }

  const std::vector<Term>& terms() const { return terms_; }
  bool IsZero() const { return terms_.empty(); }
  /// The set of variables that occur with a non-zero coefficient.
  Monomial variables() const;
  double Coefficient(Monomial monomial) const;
  double MaxAbsCoefficient() const;

  /// Value at x (x[i] is variable i). @pre x.size() > every variable index.
  double Evaluate(std::span<const double> x) const;
  /// Value at x, with the gradient written to `gradient` (same size as x).
  double EvaluateWithGradient(std::span<const double> x, std::span<double> gradient) const;
  /// ∂/∂x_index: the coefficient polynomial of x_index (exact, since f is affine in it).
  MultiAffinePolynomial Derivative(int index) const;
  /// The polynomial in the other chart of angle variable `index` (docs/ARCHITECTURE.md, "Variables and
  /// charts"): f₀ + f₁ t becomes f₁ − f₀ t. Exact: coefficients only move and flip sign.
  MultiAffinePolynomial FlipChart(int index) const;
  /// FlipChart for every variable in `variables` at once (the flips commute): a term's
  /// flipped variables leave it, the absent ones join it, each joining one flipping
  /// its sign. One sort instead of one per variable.
  MultiAffinePolynomial FlipCharts(Monomial variables) const;
  /// The terms of FlipCharts(variables), each as emit(monomial, coefficient), in this
  /// polynomial's order and without building it (for callers that lay terms out their own way).
  template <typename Emit>
  void ForEachTermFlipped(Monomial variables, Emit&& emit) const {
    for (const Term& t : terms_) {
      const bool negate = std::popcount(variables & ~t.monomial) & 1;
      emit(t.monomial ^ variables, negate ? -t.coefficient : t.coefficient);
    }
  }
  /// The polynomial with every coefficient replaced by its magnitude.
  MultiAffinePolynomial Abs() const;
  /// The same polynomial with variable i renamed index[i] (distinct indices 0..63).
  /// @throws std::invalid_argument if a variable of the polynomial has no valid index.
  MultiAffinePolynomial RenameVariables(std::span<const int> index) const;

  std::string ToString(const std::vector<std::string>& names = {}) const;

  friend MultiAffinePolynomial operator+(const MultiAffinePolynomial& a,
                                         const MultiAffinePolynomial& b);
  friend MultiAffinePolynomial operator-(const MultiAffinePolynomial& a,
                                         const MultiAffinePolynomial& b);
  friend MultiAffinePolynomial operator-(const MultiAffinePolynomial& a);
  /// @throws std::invalid_argument if a and b share a variable.
  friend MultiAffinePolynomial operator*(const MultiAffinePolynomial& a,
                                         const MultiAffinePolynomial& b);
  MultiAffinePolynomial& operator+=(const MultiAffinePolynomial& b) { return *this = *this + b; }
  MultiAffinePolynomial& operator-=(const MultiAffinePolynomial& b) { return *this = *this - b; }
  MultiAffinePolynomial& operator*=(const MultiAffinePolynomial& b) { return *this = *this * b; }
  friend bool operator==(const MultiAffinePolynomial& a, const MultiAffinePolynomial& b);

 private:
  explicit MultiAffinePolynomial(std::vector<Term> terms);  // sorts, merges, drops zeros
  std::vector<Term> terms_;
};

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_MULTI_AFFINE_POLYNOMIAL_H_
