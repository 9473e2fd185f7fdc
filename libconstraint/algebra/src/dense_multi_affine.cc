#include "constraint/algebra/dense_multi_affine.h"

#include <algorithm>
#include <array>
#include <bit>

namespace constraint {

DenseMultiAffine::DenseMultiAffine(const MultiAffinePolynomial& p) {
  const Monomial vars = p.variables();
  if (std::popcount(vars) > kMaxDenseVariables) {
    sparse_ = p;
    return;
  }
  std::array<int, kMaxVariables> axis_of{};
  for (Monomial m = vars; m != 0; m &= m - 1) {
    axis_of[std::countr_zero(m)] = static_cast<int>(variables_.size());
    variables_.push_back(std::countr_zero(m));
  }
  coefficients_.assign(std::size_t{1} << variables_.size(), 0.0);
  for (const MultiAffinePolynomial::Term& t : p.terms()) {
    std::size_t index = 0;
    for (Monomial m = t.monomial; m != 0; m &= m - 1) {
      index |= std::size_t{1} << axis_of[std::countr_zero(m)];
    }
    coefficients_[index] = t.coefficient;
  }
}

double DenseMultiAffine::Evaluate(std::span<const double> x) const {
  if (coefficients_.empty()) return sparse_.Evaluate(x);
  std::array<double, std::size_t{1} << kMaxDenseVariables> v;
  const int k = static_cast<int>(variables_.size());
  std::copy(coefficients_.begin(), coefficients_.end(), v.begin());
  for (int a = k - 1; a >= 0; --a) {  // f = f₀ + x_a f₁ on the top axis
    const std::size_t h = std::size_t{1} << a;
    const double xa = x[variables_[a]];
    for (std::size_t i = 0; i < h; ++i) v[i] += xa * v[i + h];
  }
  return v[0];
}

double DenseMultiAffine::EvaluateWithGradient(std::span<const double> x,
                                              std::span<double> gradient) const {
  if (coefficients_.empty()) return sparse_.EvaluateWithGradient(x, gradient);
  std::fill(gradient.begin(), gradient.end(), 0.0);
  // v: the values folded so far; d[2^b, 2^(b+1)): ∂/∂x_b folded so far. When axis a
  // is folded, ∂/∂x_a is f₁ of that axis, and every earlier derivative folds along.
  constexpr std::size_t kSize = std::size_t{1} << kMaxDenseVariables;
  std::array<double, kSize> v;
  std::array<double, kSize> d;
  const int k = static_cast<int>(variables_.size());
  std::copy(coefficients_.begin(), coefficients_.end(), v.begin());
  for (int a = k - 1; a >= 0; --a) {
    const std::size_t h = std::size_t{1} << a;
    const double xa = x[variables_[a]];
    for (int b = a + 1; b < k; ++b) {
      double* db = d.data() + (std::size_t{1} << b);
      for (std::size_t i = 0; i < h; ++i) db[i] += xa * db[i + h];
    }
    double* da = d.data() + h;
    for (std::size_t i = 0; i < h; ++i) {
      da[i] = v[i + h];
      v[i] += xa * v[i + h];
    }
  }
  for (int b = 0; b < k; ++b) gradient[variables_[b]] = d[std::size_t{1} << b];
  return v[0];
}

}  // namespace constraint
