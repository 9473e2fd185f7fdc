// Internal to the solver: the vectorised kernels of the corner-table hot path, as
// always-inline functions shared by corner_tables.cc and the pruner.
#ifndef CONSTRAINT_SRC_SOLVE_CORNER_KERNELS_H_
#define CONSTRAINT_SRC_SOLVE_CORNER_KERNELS_H_

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "constraint/search/corner_tables.h"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
/// Compiles a hot function twice, for AVX2 and for the baseline, with run-time dispatch.
#define CONSTRAINT_HOT_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CONSTRAINT_HOT_CLONES
#endif

// Kernels are always inlined, so a caller compiled for AVX2 (CONSTRAINT_HOT_CLONES)
// gets AVX2 kernels without a call per table.
#define CONSTRAINT_KERNEL [[gnu::always_inline]] inline

namespace constraint::kernels {

// Four doubles as one value (GCC/Clang vector extension): the loops below are written
// on it so they vectorise without -ffast-math (min/max reductions otherwise do not),
// and the hot functions are cloned for AVX2 with a run-time dispatch.
using V4 = double __attribute__((vector_size(32)));
using I4 = long long __attribute__((vector_size(32)));

CONSTRAINT_KERNEL V4 Load(const double* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
CONSTRAINT_KERNEL void Store(double* p, V4 v) { std::memcpy(p, &v, sizeof v); }
CONSTRAINT_KERNEL V4 Min(V4 a, V4 b) { return a < b ? a : b; }
CONSTRAINT_KERNEL V4 Max(V4 a, V4 b) { return a > b ? a : b; }
CONSTRAINT_KERNEL double HorizontalMin(V4 v) { return std::min(std::min(v[0], v[1]), std::min(v[2], v[3])); }
CONSTRAINT_KERNEL double HorizontalMax(V4 v) { return std::max(std::max(v[0], v[1]), std::max(v[2], v[3])); }


// f_lo' = f_lo + s_lo (f_hi − f_lo), f_hi' = f_lo + s_hi (f_hi − f_lo) along axis k.
CONSTRAINT_KERNEL void InterpolateAxisKernel(double* values, int n, int k, double s_lo, double s_hi) {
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
CONSTRAINT_KERNEL FaceBounds SplitLevel(const double* a_min, const double* b_min, const double* a_max,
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


// Brings table t to the bounds [lo, hi] of the box's variables; returns the number
// of axes interpolated.
CONSTRAINT_KERNEL int RefreshTable(const CornerTable& t, const double* lo, const double* hi) {
  const int nj = static_cast<int>(t.variables.size());
  int updated = 0;
  for (int k = 0; k < nj; ++k) {
    const int v = t.variables[k];
    const double new_lo = lo[v], new_hi = hi[v];
    if (new_lo == t.lo[k] && new_hi == t.hi[k]) continue;
    const double width = t.hi[k] - t.lo[k];
    if (width > 0.0) {
      const double s_lo = std::clamp((new_lo - t.lo[k]) / width, 0.0, 1.0);
      const double s_hi = std::clamp((new_hi - t.lo[k]) / width, 0.0, 1.0);
      InterpolateAxisKernel(t.values, nj, k, s_lo, s_hi);
    }
    t.lo[k] = new_lo;
    t.hi[k] = new_hi;
    ++updated;
  }
  return updated;
}

// The face bounds of every axis (see ComputeAllFaceBounds).
CONSTRAINT_KERNEL void AllFaceBounds(const double* values, int n, FaceBounds* out, double* scratch) {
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

// {s ∈ [0, 1] : p + (q − p) s ≤ bound}, as [*s_lo, *s_hi]; false if empty.
CONSTRAINT_KERNEL bool BelowOnSegment(double p, double q, double bound, double* s_lo, double* s_hi) {
  if (p <= bound && q <= bound) return true;
  if (p > bound && q > bound) return false;
  const double s = (bound - p) / (q - p);  // the crossing; q ≠ p here
  if (p <= bound) {
    *s_hi = std::min(*s_hi, s);
  } else {
    *s_lo = std::max(*s_lo, s);
  }
  return true;
}

// ClipTrapezoid.
CONSTRAINT_KERNEL bool Clip(const FaceBounds& faces, double error, double* lo, double* hi) {
  const double l = *lo, u = *hi, width = u - l;
  if (!(width > 0.0)) {
    // A point interval: f ranges over [lo_min, lo_max] there.
    return faces.lo_min <= error && faces.lo_max >= -error;
  }
  double s_lo = 0.0, s_hi = 1.0;
  // Lower edge ≤ error and upper edge ≥ −error (i.e. −upper ≤ error).
  if (!BelowOnSegment(faces.lo_min, faces.hi_min, error, &s_lo, &s_hi)) return false;
  if (!BelowOnSegment(-faces.lo_max, -faces.hi_max, error, &s_lo, &s_hi)) return false;
  if (s_lo > s_hi) return false;
  // Rounding of the crossings and of l + s·width is covered by a few ulps outward.
  const double slack = 4 * std::numeric_limits<double>::epsilon() * (std::abs(l) + std::abs(u));
  if (s_lo > 0.0) *lo = std::max(l, l + s_lo * width - slack);
  if (s_hi < 1.0) *hi = std::min(u, l + s_hi * width + slack);
  return true;
}

// One axis of a table's fill from dense coefficients (`stride` = 2^axis): (f₀, f₁) becomes
// (f₀ + l f₁, f₀ + u f₁), and the magnitudes' (g₀, g₁) becomes (g₀ + |l| g₁, g₀ + |u| g₁).
// Four at a time where the axis allows: the same operations, so the same values.
CONSTRAINT_KERNEL void FillAxisKernel(double* values, double* bound, int size, int stride, double l, double u) {
  const double al = std::abs(l), au = std::abs(u);
  if (stride >= 4) {
    const V4 vl = {l, l, l, l}, vu = {u, u, u, u}, val = {al, al, al, al}, vau = {au, au, au, au};
    for (int base = 0; base < size; base += 2 * stride) {
      for (int i = base; i < base + stride; i += 4) {
        const V4 f0 = Load(values + i), f1 = Load(values + i + stride);
        Store(values + i, f0 + vl * f1);
        Store(values + i + stride, f0 + vu * f1);
        const V4 g0 = Load(bound + i), g1 = Load(bound + i + stride);
        Store(bound + i, g0 + val * g1);
        Store(bound + i + stride, g0 + vau * g1);
      }
    }
    return;
  }
  for (int base = 0; base < size; base += 2 * stride) {
    for (int i = base; i < base + stride; ++i) {
      const double f0 = values[i], f1 = values[i + stride];
      values[i] = f0 + l * f1;
      values[i + stride] = f0 + u * f1;
      const double g0 = bound[i], g1 = bound[i + stride];
      bound[i] = g0 + al * g1;
      bound[i + stride] = g0 + au * g1;
    }
  }
}

// The largest γ·bound and |value| of a table (0 if none). Max is exact, so the grouping
// does not matter; the new value goes first, so that a NaN is skipped as std::max(acc,
// NaN) skips it.
CONSTRAINT_KERNEL void MaxErrorAndValue(const double* values, const double* bound, int size, double gamma,
                                        double* max_error, double* max_value) {
  double error = 0.0, value = 0.0;
  int c = 0;
  if (size >= 4) {
    const V4 g = {gamma, gamma, gamma, gamma};
    V4 errors = {0, 0, 0, 0}, magnitudes = {0, 0, 0, 0};
    for (; c + 4 <= size; c += 4) {
      errors = Max(g * Load(bound + c), errors);
      const V4 v = Load(values + c);
      magnitudes = Max(v < 0 ? -v : v, magnitudes);
    }
    error = HorizontalMax(errors);
    value = HorizontalMax(magnitudes);
  }
  for (; c < size; ++c) {
    error = std::max(error, gamma * bound[c]);
    value = std::max(value, std::abs(values[c]));
  }
  *max_error = error;
  *max_value = value;
}

}  // namespace constraint::kernels

#endif  // CONSTRAINT_SRC_SOLVE_CORNER_KERNELS_H_
