#include "constraint/solve/corner_tables.h"

// The vector helpers below are inline and internal; their ABI never crosses a call.
#pragma GCC diagnostic ignored "-Wpsabi"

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

// Four doubles as one value (GCC/Clang vector extension): the loops below are written
// on it so they vectorise without -ffast-math (min/max reductions otherwise do not),
// and the hot functions are cloned for AVX2 with a run-time dispatch.
using V4 = double __attribute__((vector_size(32)));
using I4 = long long __attribute__((vector_size(32)));

inline V4 Load(const double* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void Store(double* p, V4 v) { std::memcpy(p, &v, sizeof v); }
inline V4 Min(V4 a, V4 b) { return a < b ? a : b; }
inline V4 Max(V4 a, V4 b) { return a > b ? a : b; }
inline double HorizontalMin(V4 v) { return std::min(std::min(v[0], v[1]), std::min(v[2], v[3])); }
inline double HorizontalMax(V4 v) { return std::max(std::max(v[0], v[1]), std::max(v[2], v[3])); }

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define CONSTRAINT_HOT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CONSTRAINT_HOT_CLONES
#endif

// f_lo' = f_lo + s_lo (f_hi − f_lo), f_hi' = f_lo + s_hi (f_hi − f_lo) along axis k.
CONSTRAINT_HOT_CLONES
void InterpolateAxisKernel(double* values, int n, int k, double s_lo, double s_hi) {
  const int size = 1 << n;
  const int stride = 1 << k;
  if (stride >= 4) {
    const V4 sl = {s_lo, s_lo, s_lo, s_lo}, sh = {s_hi, s_hi, s_hi, s_hi};
    for (int base = 0; base < size; base += 2 * stride) {
      double* a = values + base;
      double* b = values + base + stride;
      for (int i = 0; i < stride; i += 4) {
        const V4 f0 = Load(a + i), delta = Load(b + i) - f0;
        Store(a + i, f0 + sl * delta);
        Store(b + i, f0 + sh * delta);
      }
    }
    return;
  }
  if (size >= 4 && stride <= 2) {
    // Pairs sit inside one group of four: [a0 b0 a1 b1] (k = 0) or [a0 a1 b0 b1] (k = 1).
    const I4 pick_lo = stride == 1 ? I4{0, 0, 2, 2} : I4{0, 1, 0, 1};
    const I4 pick_hi = stride == 1 ? I4{1, 1, 3, 3} : I4{2, 3, 2, 3};
    const V4 s = stride == 1 ? V4{s_lo, s_hi, s_lo, s_hi} : V4{s_lo, s_lo, s_hi, s_hi};
    for (int base = 0; base < size; base += 4) {
      const V4 v = Load(values + base);
      const V4 f0 = __builtin_shuffle(v, pick_lo);
      const V4 f1 = __builtin_shuffle(v, pick_hi);
      Store(values + base, f0 + s * (f1 - f0));
    }
    return;
  }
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

// One level of ComputeAllFaceBounds: the faces of the axis that splits [a | b] into
// halves of `half` values, and the element-wise min/max of the halves.
CONSTRAINT_HOT_CLONES
FaceBounds SplitLevel(const double* a_min, const double* b_min, const double* a_max,
                      const double* b_max, int half, double* mins, double* maxs) {
  if (half >= 4) {
    V4 lo_min = Load(a_min), hi_min = Load(b_min), lo_max = Load(a_max), hi_max = Load(b_max);
    for (int i = 0; i < half; i += 4) {
      const V4 am = Load(a_min + i), bm = Load(b_min + i);
      const V4 aM = Load(a_max + i), bM = Load(b_max + i);
      lo_min = Min(lo_min, am);
      hi_min = Min(hi_min, bm);
      lo_max = Max(lo_max, aM);
      hi_max = Max(hi_max, bM);
      Store(mins + i, Min(am, bm));
      Store(maxs + i, Max(aM, bM));
    }
    return {HorizontalMin(lo_min), HorizontalMax(lo_max), HorizontalMin(hi_min),
            HorizontalMax(hi_max)};
  }
  FaceBounds f{a_min[0], a_max[0], b_min[0], b_max[0]};
  for (int i = 0; i < half; ++i) {
    f.lo_min = std::min(f.lo_min, a_min[i]);
    f.hi_min = std::min(f.hi_min, b_min[i]);
    f.lo_max = std::max(f.lo_max, a_max[i]);
    f.hi_max = std::max(f.hi_max, b_max[i]);
    mins[i] = std::min(a_min[i], b_min[i]);
    maxs[i] = std::max(a_max[i], b_max[i]);
  }
  return f;
}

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
  InterpolateAxisKernel(values, n, k, s_lo, s_hi);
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
  if (n == 0) return;
  int half = 1 << (n - 1);
  // scratch[0, half) holds the running minima, scratch[half, 2 half) the maxima; each
  // level halves them in place (the write at i never overtakes the reads at i, i+half).
  double* mins = scratch;
  double* maxs = scratch + half;
  out[n - 1] = SplitLevel(values, values + half, values, values + half, half, mins, maxs);
  for (int k = n - 2; k >= 0; --k) {
    half >>= 1;
    out[k] = SplitLevel(mins, mins + half, maxs, maxs + half, half, mins, maxs);
  }
}

void InitializeTables(const EquationSystem& system, std::span<const MultiAffinePolynomial> chart,
                      std::span<const MultiAffinePolynomial> chart_magnitudes, BoxView box) {
  std::vector<int> local(system.num_variables(), -1);
  std::vector<double> bound;
  for (int j = 0; j < box.num_equations(); ++j) {
    CornerTable t = box.table(j);
    const int nj = static_cast<int>(t.variables.size());
    for (int a = 0; a < nj; ++a) local[t.variables[a]] = a;
    // Dense coefficients over the equation's own variables, then one pass per axis
    // turns (f₀, f₁) into (f₀ + l f₁, f₀ + u f₁): the corner values, in O(n_j 2^n_j).
    auto densify = [&](const MultiAffinePolynomial& p, double* dense) {
      std::fill(dense, dense + t.size(), 0.0);
      for (const auto& term : p.terms()) {
        int index = 0;
        for (Monomial m = term.monomial; m != 0; m &= m - 1) index |= 1 << local[std::countr_zero(m)];
        dense[index] += term.coefficient;
      }
    };
    bound.resize(t.size());
    densify(chart[j], t.values);
    densify(chart_magnitudes[j], bound.data());
    for (int a = 0; a < nj; ++a) {
      const double l = box.lo()[t.variables[a]], u = box.hi()[t.variables[a]];
      const double al = std::abs(l), au = std::abs(u);
      const int stride = 1 << a;
      for (int base = 0; base < t.size(); base += 2 * stride) {
        for (int i = base; i < base + stride; ++i) {
          const double f0 = t.values[i], f1 = t.values[i + stride];
          t.values[i] = f0 + l * f1;
          t.values[i + stride] = f0 + u * f1;
          const double g0 = bound[i], g1 = bound[i + stride];
          bound[i] = g0 + al * g1;
          bound[i + stride] = g0 + au * g1;
        }
      }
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
    for (int c = 0; c < t.size(); ++c) {
      max_error = std::max(max_error, gamma * bound[c]);
      max_value = std::max(max_value, std::abs(t.values[c]));
    }
    *t.updates = 0;
    *t.initial_error = max_error;
    *t.scale = max_value + max_error;
  }
}

}  // namespace constraint
