#include "constraint/search/corner_tables.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "constraint/algebra/interval.h"
#include "corner_kernels.h"

namespace constraint {
namespace {

// The coefficients of p over the table's variables `vars`, densely: entry Σ 2^a (a ∈ m)
// holds the coefficient of monomial m.
std::vector<double> Densify(const MultiAffinePolynomial& p, const std::vector<int>& vars, int n, int j) {
  std::vector<int> local(static_cast<size_t>(n), -1);
  for (size_t a = 0; a < vars.size(); ++a) local[static_cast<size_t>(vars[a])] = static_cast<int>(a);
  std::vector<double> dense(size_t{1} << vars.size(), 0.0);
  for (const auto& term : p.terms()) {
    int index = 0;
    for (Monomial m = term.monomial; m != 0; m &= m - 1) {
      const int a = local[static_cast<size_t>(std::countr_zero(m))];
      if (a < 0) {
        throw std::logic_error("CornerTableLayout: equation " + std::to_string(j) +
                               " uses a variable outside its corner table");
      }
      index |= 1 << a;
    }
    dense[static_cast<size_t>(index)] += term.coefficient;
  }
  return dense;
}

}  // namespace

CornerTableLayout::CornerTableLayout(const EquationSystem& system) : n_(system.num_variables()) {
  int offset = 2 + 2 * n_;
  for (int j = 0; j < system.num_equations(); ++j) {
    // An angle of the loop that f does not involve (f₁ ≡ 0) appears in the far chart
    // (f₁ − f₀ t'), so the table spans those angles too; so does a variable whose
    // coefficients cancelled in f but not in its magnitude bound.
    const Equation& eq = system.equations()[j];
    const Monomial used = eq.polynomial.variables() | eq.magnitudes.variables() |
                          (system.loops()[eq.loop].variables() & system.angle_variables());
    std::vector<int> vars;
    for (Monomial m = used; m != 0; m &= m - 1) vars.push_back(std::countr_zero(m));
    if (static_cast<int>(vars.size()) > kMaxTableVariables) {
      throw std::invalid_argument("equation " + std::to_string(j) + " has " +
                                  std::to_string(vars.size()) + " variables; corner tables "
                                  "support at most " + std::to_string(kMaxTableVariables));
    }
    offsets_.push_back(offset);
    offset += 2 * static_cast<int>(vars.size()) + 3 + (1 << vars.size());
    coefficients_.push_back(Densify(eq.polynomial, vars, n_, j));
    magnitudes_.push_back(Densify(eq.magnitudes, vars, n_, j));
    variables_.push_back(std::move(vars));
  }
  block_size_ = offset;
}

Monomial BoxView::far_charts() const {
  Monomial m;
  std::memcpy(&m, block_, sizeof m);
  return m;
}

void BoxView::set_far_charts(Monomial mask) { std::memcpy(block_, &mask, sizeof mask); }

double BoxView::MaxWidth() const {
  double w = 0.0;
  for (int i = 0; i < num_variables(); ++i) w = std::max(w, hi()[i] - lo()[i]);
  return w;
}

void BoxView::Refresh(int j) {
  const CornerTable t = table(j);
  *t.updates += kernels::RefreshTable(t, lo(), hi());
}

void InterpolateAxis(double* values, int n, int k, double lo, double hi, double new_lo,
                     double new_hi) {
  const double width = hi - lo;
  if (!(width > 0.0)) return;  // a point stays a point
  const double s_lo = std::clamp((new_lo - lo) / width, 0.0, 1.0);
  const double s_hi = std::clamp((new_hi - lo) / width, 0.0, 1.0);
  kernels::InterpolateAxisKernel(values, n, k, s_lo, s_hi);
}

FaceBounds ComputeFaceBounds(const double* values, int n, int k) {
  const int size = 1 << n;
  const int stride = 1 << k;
  double lo_min = values[0], lo_max = values[0];
  double hi_min = values[stride], hi_max = values[stride];
  for (int base = 0; base < size; base += 2 * stride) {
    const double* a = values + base;
    const double* b = values + base + stride;
    for (int i = 0; i < stride; ++i) {
      lo_min = std::min(lo_min, a[i]);
      lo_max = std::max(lo_max, a[i]);
      hi_min = std::min(hi_min, b[i]);
      hi_max = std::max(hi_max, b[i]);
    }
  }
  return {lo_min, lo_max, hi_min, hi_max};
}

void ComputeAllFaceBounds(const double* values, int n, FaceBounds* out, double* scratch) {
  kernels::AllFaceBounds(values, n, out, scratch);
}

namespace {

// Turns dense coefficients into corner values over the box, with their error bound:
// one pass per axis maps (f₀, f₁) to (f₀ + l f₁, f₀ + u f₁), in O(n_j 2^n_j).
CONSTRAINT_KERNEL void FillTable(const EquationSystem& system, int j, BoxView box, CornerTable t, double* bound) {
  const int nj = static_cast<int>(t.variables.size());
  for (int a = 0; a < nj; ++a) {
    const double l = box.lo()[t.variables[a]], u = box.hi()[t.variables[a]];
    const int stride = 1 << a;
    kernels::FillAxisKernel(t.values, bound, t.size(), stride, l, u);
    t.lo[a] = l;
    t.hi[a] = u;
  }
  // Error bound γ_K Σ|a_m||x^m|: 17 roundings per loop factor in the expansion (sums
  // of ≤ 16 products), two per axis in the transform above, and a margin for the
  // rounding of the bound itself.
  const Equation& eq = system.equations()[j];
  const int factors = static_cast<int>(system.loops()[eq.loop].factors().size());
  const double k = 17.0 * factors + 4.0 * nj + 4;
  const double gamma = 1.01 * k * kUnitRoundoff / (1 - k * kUnitRoundoff);
  double max_error = 0.0, max_value = 0.0;
  kernels::MaxErrorAndValue(t.values, bound, t.size(), gamma, &max_error, &max_value);
  *t.updates = 0;
  *t.initial_error = max_error;
  *t.scale = max_value + max_error;
}

// The far chart of the axes in `mask`, on dense coefficients: f₀ + f₁ t becomes
// f₁ − f₀ t (MultiAffinePolynomial::FlipChart); on magnitudes, |f₁| + |f₀| t.
CONSTRAINT_KERNEL void FlipDense(double* dense, int size, int stride, bool magnitudes) {
  for (int base = 0; base < size; base += 2 * stride) {
    for (int i = base; i < base + stride; ++i) {
      const double f0 = dense[i], f1 = dense[i + stride];
      dense[i] = magnitudes ? std::abs(f1) : f1;
      dense[i + stride] = magnitudes ? std::abs(f0) : -f0;
    }
  }
}

// As EquationSystem::ChartPolynomial on dense coefficients over `variables`: every
// far-chart angle of the loop flips, also one the polynomial does not contain (f₀
// becomes −t'·f₀, which vanishes at θ = π).
CONSTRAINT_KERNEL void PutInCharts(const EquationSystem& system, std::span<const int> variables, int j, Monomial far_charts,
                 double* dense, double* magnitudes) {
  const Monomial flip = far_charts & system.angle_variables() & system.loops()[system.equations()[j].loop].variables();
  const int size = 1 << variables.size();
  for (size_t a = 0; a < variables.size(); ++a) {
    if (!(flip >> variables[a] & 1)) continue;
    FlipDense(dense, size, 1 << a, false);
    if (magnitudes) FlipDense(magnitudes, size, 1 << a, true);
  }
}

}  // namespace

std::vector<double> ChartCoefficients(const EquationSystem& system, const CornerTableLayout& layout, int j,
                                      Monomial far_charts) {
  const std::span<const double> near = layout.coefficients(j);
  std::vector<double> dense(near.begin(), near.end());
  PutInCharts(system, layout.variables(j), j, far_charts, dense.data(), nullptr);
  return dense;
}

CONSTRAINT_HOT_CLONES
void InitializeTables(const EquationSystem& system, BoxView box) {
  thread_local std::vector<double> bound;  // reused: a search fills one table set per root
  const Monomial far = box.far_charts();
  const CornerTableLayout& layout = box.layout();
  for (int j = 0; j < box.num_equations(); ++j) {
    CornerTable t = box.table(j);
    const std::span<const double> coefficients = layout.coefficients(j), magnitudes = layout.magnitudes(j);
    std::copy(coefficients.begin(), coefficients.end(), t.values);
    bound.assign(magnitudes.begin(), magnitudes.end());
    PutInCharts(system, t.variables, j, far, t.values, bound.data());
    for (int c = 0; c < t.size(); ++c) bound[c] = std::abs(bound[c]);
    FillTable(system, j, box, t, bound.data());
  }
}

}  // namespace constraint
