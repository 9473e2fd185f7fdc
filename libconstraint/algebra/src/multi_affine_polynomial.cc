#include "constraint/algebra/multi_affine_polynomial.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace constraint {

MultiAffinePolynomial::MultiAffinePolynomial(double constant) {
  if (constant != 0.0) terms_.push_back({0, constant});
}

MultiAffinePolynomial::MultiAffinePolynomial(std::vector<Term> terms) {
  const auto by_monomial = [](const Term& a, const Term& b) { return a.monomial < b.monomial; };
  // Most callers pass terms already in order (products, combinations of expansions).
  if (!std::is_sorted(terms.begin(), terms.end(), by_monomial)) std::sort(terms.begin(), terms.end(), by_monomial);
  // Equal monomials summed, zeros dropped, in place.
  size_t kept = 0;
  for (size_t i = 0; i < terms.size();) {
    Term t = terms[i++];
    while (i < terms.size() && terms[i].monomial == t.monomial) t.coefficient += terms[i++].coefficient;
    if (t.coefficient != 0.0) terms[kept++] = t;
  }
  terms.resize(kept);
  terms_ = std::move(terms);
}

MultiAffinePolynomial MultiAffinePolynomial::Variable(int index) {
  if (index < 0 || index >= kMaxVariables) {
    throw std::invalid_argument("MultiAffinePolynomial::Variable: index must be in 0..63, got " +
                                std::to_string(index));
  }
  MultiAffinePolynomial p;
  p.terms_.push_back({Monomial{1} << index, 1.0});
  return p;
}

Monomial MultiAffinePolynomial::variables() const {
  Monomial all = 0;
  for (const Term& t : terms_) all |= t.monomial;
  return all;
}

double MultiAffinePolynomial::Coefficient(Monomial monomial) const {
  auto it = std::lower_bound(terms_.begin(), terms_.end(), monomial,
                             [](const Term& t, Monomial m) { return t.monomial < m; });
  return it != terms_.end() && it->monomial == monomial ? it->coefficient : 0.0;
}

double MultiAffinePolynomial::MaxAbsCoefficient() const {
  double m = 0.0;
  for (const Term& t : terms_) m = std::max(m, std::abs(t.coefficient));
  return m;
}

double MultiAffinePolynomial::Evaluate(std::span<const double> x) const {
  double sum = 0.0;
  for (const Term& t : terms_) {
    double product = t.coefficient;
    for (Monomial m = t.monomial; m != 0; m &= m - 1) product *= x[std::countr_zero(m)];
    sum += product;
  }
  return sum;
}

double MultiAffinePolynomial::EvaluateWithGradient(std::span<const double> x,
                                                   std::span<double> gradient) const {
  std::fill(gradient.begin(), gradient.end(), 0.0);
  double sum = 0.0;
  int vars[kMaxVariables];
  double prefix[kMaxVariables + 1];
  for (const Term& t : terms_) {
    // ∂/∂x_i of c Π x is c times the product of the others: prefix × suffix products,
    // so zeros among the x need no division.
    int k = 0;
    for (Monomial m = t.monomial; m != 0; m &= m - 1) vars[k++] = std::countr_zero(m);
    prefix[0] = t.coefficient;
    for (int i = 0; i < k; ++i) prefix[i + 1] = prefix[i] * x[vars[i]];
    sum += prefix[k];
    double suffix = 1.0;
    for (int i = k - 1; i >= 0; --i) {
      gradient[vars[i]] += prefix[i] * suffix;
      suffix *= x[vars[i]];
    }
  }
  return sum;
}

MultiAffinePolynomial MultiAffinePolynomial::Derivative(int index) const {
  const Monomial bit = Monomial{1} << index;
  std::vector<Term> out;
  for (const Term& t : terms_) {
    if (t.monomial & bit) out.push_back({t.monomial & ~bit, t.coefficient});
  }
  return MultiAffinePolynomial(std::move(out));
}

MultiAffinePolynomial MultiAffinePolynomial::FlipChart(int index) const {
  return FlipCharts(Monomial{1} << index);
}

MultiAffinePolynomial MultiAffinePolynomial::FlipCharts(Monomial variables) const {
  if (variables == 0) return *this;
  std::vector<Term> out;
  out.reserve(terms_.size());
  // f₁ becomes the constant part, −f₀ multiplies t′: per variable that joins, a sign.
  ForEachTermFlipped(variables, [&](Monomial m, double c) { out.push_back({m, c}); });
  return MultiAffinePolynomial(std::move(out));
}

MultiAffinePolynomial MultiAffinePolynomial::Abs() const {
  MultiAffinePolynomial p = *this;
  for (Term& t : p.terms_) t.coefficient = std::abs(t.coefficient);
  return p;
}


MultiAffinePolynomial MultiAffinePolynomial::RenameVariables(std::span<const int> index) const {
  std::vector<Term> renamed;
  renamed.reserve(terms_.size());
  for (const Term& t : terms_) {
    Monomial m = 0;
    for (Monomial rest = t.monomial; rest != 0; rest &= rest - 1) {
      const int from = std::countr_zero(rest);
      const int to = from < static_cast<int>(index.size()) ? index[from] : -1;
      if (to < 0 || to >= kMaxVariables) {
        throw std::invalid_argument("RenameVariables: variable " + std::to_string(from) +
                                    " has no new index");
      }
      m |= Monomial{1} << to;
    }
    renamed.push_back({m, t.coefficient});
  }
  return MultiAffinePolynomial(std::move(renamed));
}

std::string MultiAffinePolynomial::ToString(const std::vector<std::string>& names) const {
  if (terms_.empty()) return "0";
  std::ostringstream out;
  out.precision(17);
  bool first = true;
  for (const Term& t : terms_) {
    out << (first ? (t.coefficient < 0 ? "-" : "") : (t.coefficient < 0 ? " - " : " + "));
    first = false;
    out << std::abs(t.coefficient);
    for (Monomial m = t.monomial; m != 0; m &= m - 1) {
      const int i = std::countr_zero(m);
      out << '*';
      if (i < static_cast<int>(names.size())) {
        out << names[i];
      } else {
        out << 'x' << i;
      }
    }
  }
  return out.str();
}

namespace {

using Term = MultiAffinePolynomial::Term;

// The sum of two sorted term lists (b's coefficients times `sign`), merged in one pass:
// the formulation adds and multiplies thousands of these, and sorting the concatenation
// each time was most of its cost. Each coefficient is the one sum a + (±b), as before.
std::vector<Term> MergedSum(const std::vector<Term>& a, const std::vector<Term>& b, double sign) {
  std::vector<Term> out;
  out.reserve(a.size() + b.size());
  size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].monomial < b[j].monomial)) {
      out.push_back(a[i++]);
    } else if (i == a.size() || b[j].monomial < a[i].monomial) {
      out.push_back({b[j].monomial, sign * b[j].coefficient});
      ++j;
    } else {
      const double sum = a[i].coefficient + sign * b[j].coefficient;
      if (sum != 0.0) out.push_back({a[i].monomial, sum});
      ++i, ++j;
    }
  }
  return out;
}

bool IsConstant(const std::vector<Term>& terms) {
  return terms.size() == 1 && terms[0].monomial == 0;
}

}  // namespace

MultiAffinePolynomial operator+(const MultiAffinePolynomial& a, const MultiAffinePolynomial& b) {
  MultiAffinePolynomial sum;
  sum.terms_ = MergedSum(a.terms_, b.terms_, 1.0);
  return sum;
}

MultiAffinePolynomial operator-(const MultiAffinePolynomial& a) {
  MultiAffinePolynomial negated = a;
  for (auto& t : negated.terms_) t.coefficient = -t.coefficient;
  return negated;
}

MultiAffinePolynomial operator-(const MultiAffinePolynomial& a, const MultiAffinePolynomial& b) {
  MultiAffinePolynomial difference;
  difference.terms_ = MergedSum(a.terms_, b.terms_, -1.0);
  return difference;
}

MultiAffinePolynomial operator*(const MultiAffinePolynomial& a, const MultiAffinePolynomial& b) {
  // A constant factor keeps the other's order: scaled in place (a product that
  // underflows to zero is dropped, as the general case drops it).
  if (IsConstant(a.terms_) || IsConstant(b.terms_)) {
    const bool a_constant = IsConstant(a.terms_);
    const double scale = a_constant ? a.terms_[0].coefficient : b.terms_[0].coefficient;
    MultiAffinePolynomial product;
    const std::vector<Term>& other = a_constant ? b.terms_ : a.terms_;
    product.terms_.reserve(other.size());
    for (const Term& t : other) {
      const double c = a_constant ? scale * t.coefficient : t.coefficient * scale;
      if (c != 0.0) product.terms_.push_back({t.monomial, c});
    }
    return product;
  }
  if (a.variables() & b.variables()) {
    throw std::invalid_argument(
        "MultiAffinePolynomial: the product of two polynomials sharing a variable is not "
        "multi-affine");
  }
  std::vector<MultiAffinePolynomial::Term> terms;
  terms.reserve(a.terms_.size() * b.terms_.size());
  for (const auto& s : a.terms_) {
    for (const auto& t : b.terms_) {
      terms.push_back({s.monomial | t.monomial, s.coefficient * t.coefficient});
    }
  }
  return MultiAffinePolynomial(std::move(terms));
}

bool operator==(const MultiAffinePolynomial& a, const MultiAffinePolynomial& b) {
  if (a.terms_.size() != b.terms_.size()) return false;
  for (size_t i = 0; i < a.terms_.size(); ++i) {
    if (a.terms_[i].monomial != b.terms_[i].monomial ||
        a.terms_[i].coefficient != b.terms_[i].coefficient) {
      return false;
    }
  }
  return true;
}

}  // namespace constraint
