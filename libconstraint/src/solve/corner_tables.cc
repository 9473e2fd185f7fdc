#include "constraint/solve/corner_tables.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace constraint {
namespace {

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;
// Error added by one interpolation step, relative to the scale of the values:
// f_lo + s (f_hi − f_lo) costs three roundings (≤ 4u·scale), and the rounding of s
// moves the interpolated corner off the stored bound by ≤ 2u·width (≤ 4u·scale more).
// Twice their sum leaves a margin.
constexpr double kUpdateErrorFactor = 16 * kUnitRoundoff;

}  // namespace

CornerTableLayout::CornerTableLayout(const EquationSystem& system) : n_(system.num_variables()) {
  int offset = 2 + 2 * n_;
  for (int j = 0; j < system.num_equations(); ++j) {
    std::vector<int> vars;
    for (Monomial m = system.equations()[j].polynomial.variables(); m != 0; m &= m - 1) {
      vars.push_back(std::countr_zero(m));
    }
    if (static_cast<int>(vars.size()) > kMaxTableVariables) {
      throw std::invalid_argument("equation " + std::to_string(j) + " has " +
                                  std::to_string(vars.size()) + " variables; corner tables "
                                  "support at most " + std::to_string(kMaxTableVariables));
    }
    offsets_.push_back(offset);
    offset += 2 * static_cast<int>(vars.size()) + 3 + (1 << vars.size());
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

CornerTable BoxView::table(int j) const {
  std::span<const int> vars = layout_->variables(j);
  double* p = block_ + layout_->offset(j);
  const int nj = static_cast<int>(vars.size());
  return {vars, p, p + nj, p + 2 * nj, p + 2 * nj + 1, p + 2 * nj + 2, p + 2 * nj + 3};
}

void BoxView::Refresh(int j) {
  CornerTable t = table(j);
  const int nj = static_cast<int>(t.variables.size());
  for (int k = 0; k < nj; ++k) {
    const int v = t.variables[k];
    const double new_lo = lo()[v], new_hi = hi()[v];
    if (new_lo == t.lo[k] && new_hi == t.hi[k]) continue;
    InterpolateAxis(t.values, nj, k, t.lo[k], t.hi[k], new_lo, new_hi);
    t.lo[k] = new_lo;
    t.hi[k] = new_hi;
    *t.updates += 1;
  }
}

double BoxView::ErrorBound(int j) const {
  const CornerTable t = table(j);
  return *t.initial_error + *t.updates * kUpdateErrorFactor * *t.scale;
}

void InterpolateAxis(double* values, int n, int k, double lo, double hi, double new_lo,
                     double new_hi) {
  const double width = hi - lo;
  if (!(width > 0.0)) return;  // a point stays a point
  const double s_lo = std::clamp((new_lo - lo) / width, 0.0, 1.0);
  const double s_hi = std::clamp((new_hi - lo) / width, 0.0, 1.0);
  const int size = 1 << n;
  const int stride = 1 << k;
  for (int base = 0; base < size; base += 2 * stride) {
    double* a = values + base;
    double* b = values + base + stride;
    for (int i = 0; i < stride; ++i) {
      const double f0 = a[i], delta = b[i] - a[i];
      a[i] = f0 + s_lo * delta;
      b[i] = f0 + s_hi * delta;
    }
  }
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

void InitializeTables(const EquationSystem& system, std::span<const MultiAffinePolynomial> chart,
                      std::span<const MultiAffinePolynomial> chart_magnitudes, BoxView box) {
  const int n = system.num_variables();
  std::vector<double> x(n), ax(n);
  for (int j = 0; j < box.num_equations(); ++j) {
    CornerTable t = box.table(j);
    const int nj = static_cast<int>(t.variables.size());
    const Equation& eq = system.equations()[j];
    // Expansion (17 roundings per loop factor: sums of ≤ 16 products) and evaluation
    // (one rounding per term and per variable) errors, as a γ_K factor.
    const int factors = static_cast<int>(system.loops()[eq.loop].factors().size());
    const double k = 17.0 * factors + static_cast<double>(chart[j].terms().size()) + nj + 2;
    const double gamma = k * kUnitRoundoff / (1 - k * kUnitRoundoff);
    for (int i = 0; i < n; ++i) x[i] = box.lo()[i];
    double max_error = 0.0, max_value = 0.0;
    for (int c = 0; c < t.size(); ++c) {
      for (int a = 0; a < nj; ++a) {
        const int v = t.variables[a];
        x[v] = (c >> a) & 1 ? box.hi()[v] : box.lo()[v];
        ax[v] = std::abs(x[v]);
      }
      t.values[c] = chart[j].Evaluate(x);
      max_error = std::max(max_error, gamma * chart_magnitudes[j].Evaluate(ax));
      max_value = std::max(max_value, std::abs(t.values[c]));
    }
    for (int a = 0; a < nj; ++a) {
      t.lo[a] = box.lo()[t.variables[a]];
      t.hi[a] = box.hi()[t.variables[a]];
    }
    *t.updates = 0;
    *t.initial_error = max_error;
    *t.scale = max_value + max_error;
  }
}

}  // namespace constraint
