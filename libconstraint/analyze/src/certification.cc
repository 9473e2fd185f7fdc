#include "constraint/analyze/certification.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include <Eigen/Dense>

#include "constraint/algebra/interval.h"
#include "constraint/search/krawczyk.h"

namespace constraint {
namespace {


using Square = KrawczykAtPoint::Matrix;

// The per-equation corner values and per-corner sums of Miranda's test, allocated once
// per root and only if Krawczyk's test has failed.
struct MirandaScratch {
  std::vector<std::vector<int>> loop_variables;  // per loop, its variables in order
  std::vector<double> values, spreads, sums, bounds;
};

// Miranda's test on `box` for the preconditioned system G = Y F (§3.3.1): each G_i of one
// sign on the face x_i = lo and of the other on x_i = hi. G is multi-affine, so its range
// on a face is that of the face's corners.
bool MirandaHolds(const EquationSystem& system, Monomial far_charts, const Box& box, const Square& precondition,
                  const Square& magnitude_of_precondition, MirandaScratch* scratch) {
  const std::vector<int>& primary = system.primary_equations();
  const int n = system.num_variables();
  std::vector<std::vector<int>>& loop_variables = scratch->loop_variables;
  if (loop_variables.empty()) {
    loop_variables.resize(system.loops().size());
    for (size_t l = 0; l < system.loops().size(); ++l) {
      for (Monomial m = system.loops()[l].variables(); m != 0; m &= m - 1) {
        loop_variables[l].push_back(std::countr_zero(m));
      }
    }
    // Per equation r and corner c (r major): f_r's value, and its error bound plus
    // γₙ|value|; per corner, G_i's sum and bound.
    scratch->values.resize(static_cast<size_t>(n) << n);
    scratch->spreads.resize(scratch->values.size());
    scratch->sums.resize(size_t{1} << n);
    scratch->bounds.resize(scratch->sums.size());
  }
  std::vector<double>& values = scratch->values;
  std::vector<double>& spreads = scratch->spreads;
  std::vector<double>& sums = scratch->sums;
  std::vector<double>& bounds = scratch->bounds;
  // Per preconditioned equation i: the range of G_i over the corners of each face of x_i.
  std::vector<double> lo_face_min(n), lo_face_max(n), hi_face_min(n), hi_face_max(n);
  const double gamma_n = n * kUnitRoundoff / (1 - n * kUnitRoundoff);
  std::vector<LoopClosure::BoundedProduct> const* at[20];
  // A loop's product depends only on its own variables' corner bits: evaluate it on
  // those 2^n_l corners once, instead of on all 2^n corners of the box.
  std::vector<std::vector<LoopClosure::BoundedProduct>> loop_corners(system.loops().size());
  for (int r = 0; r < n; ++r) {
    const int l = system.equations()[primary[r]].loop;
    if (loop_corners[l].empty()) loop_corners[l] = system.loops()[l].EvaluateCornersBounded(box.lo, box.hi, far_charts);
    at[r] = &loop_corners[l];
  }
  // G_i = Σ P(i, r) f_r in midpoint-radius form: the sum over the values in double lies
  // within γₙ Σ|P||value| of the exact one (a dot product of n terms, in any order), and
  // the errors add Σ|P| error. The bound's own roundings (nonnegative terms, at most
  // n + 2 ≤ 22 per term: below 10⁻¹⁴ relative) and those of sum ± bound (2u of each)
  // are added on top, so [lo, hi] holds G_i at every point of the corner's f.
  const int corners = 1 << n;
  const size_t stride = static_cast<size_t>(corners);
  for (int r = 0; r < n; ++r) {
    const Equation& eq = system.equations()[primary[r]];
    const std::vector<int>& vars = loop_variables[eq.loop];
    const std::vector<LoopClosure::BoundedProduct>& products = *at[r];
    double* value = &values[static_cast<size_t>(r) * stride];
    double* spread = &spreads[static_cast<size_t>(r) * stride];
    for (int c = 0; c < corners; ++c) {
      int local = 0;
      if (static_cast<int>(vars.size()) == n) {
        local = c;  // its corners are the box's
      } else {
        for (size_t a = 0; a < vars.size(); ++a) local |= ((c >> vars[a]) & 1) << a;
      }
      const LoopClosure::BoundedProduct& p = products[static_cast<size_t>(local)];
      value[c] = p.value.component(eq.component);
      spread[c] = p.error.component(eq.component) + gamma_n * std::abs(value[c]);
    }
  }
  bool finite = true;
  for (int i = 0; i < n; ++i) {
    double* __restrict sum = sums.data();
    double* __restrict bound = bounds.data();
    std::fill(sum, sum + stride, 0.0);
    std::fill(bound, bound + stride, 0.0);
    for (int r = 0; r < n; ++r) {
      const double weight = precondition(i, r), magnitude = magnitude_of_precondition(i, r);
      const double* __restrict value = &values[static_cast<size_t>(r) * stride];
      const double* __restrict spread = &spreads[static_cast<size_t>(r) * stride];
      for (size_t c = 0; c < stride; ++c) {
        sum[c] += weight * value[c];
        bound[c] += magnitude * spread[c];
      }
    }
    // Each corner's interval [sum − bound, sum + bound]; `infinite` becomes NaN if a sum
    // or bound is not finite (∞ · 0), which certifies nothing.
    double infinite = 0.0;
    for (size_t c = 0; c < stride; ++c) {
      double b = bound[c] * (1 + 1e-14) + 0x1p-1070;
      b += 2 * kUnitRoundoff * (std::abs(sum[c]) + b);
      infinite += (std::abs(sum[c]) + b) * 0.0;
      const double lo = sum[c] - b, hi = sum[c] + b;
      sum[c] = lo;  // in place: sum becomes the lower end, bound the upper
      bound[c] = hi;
    }
    finite = finite && infinite == 0.0;
    const double* lo = sum;
    const double* hi = bound;
    // The faces x_i = lo and x_i = hi: runs of 2^i corners, alternately.
    const size_t run = size_t{1} << i;
    double lo_min = INFINITY, lo_max = -INFINITY, hi_min = INFINITY, hi_max = -INFINITY;
    for (size_t base = 0; base < stride; base += 2 * run) {
      for (size_t c = base; c < base + run; ++c) {
        lo_min = lo[c] < lo_min ? lo[c] : lo_min;
        lo_max = hi[c] > lo_max ? hi[c] : lo_max;
        hi_min = lo[c + run] < hi_min ? lo[c + run] : hi_min;
        hi_max = hi[c + run] > hi_max ? hi[c + run] : hi_max;
      }
    }
    lo_face_min[i] = lo_min, lo_face_max[i] = lo_max, hi_face_min[i] = hi_min, hi_face_max[i] = hi_max;
  }
  bool holds = finite;
  for (int i = 0; i < n && holds; ++i) {
    const bool increasing = lo_face_max[i] < 0 && hi_face_min[i] > 0;
    const bool decreasing = lo_face_min[i] > 0 && hi_face_max[i] < 0;
    holds = increasing || decreasing;
  }
  return holds;
}

}  // namespace

Certificate CertifyRoot(const EquationSystem& system, Monomial far_charts,
                        const std::vector<double>& x) {
  Certificate certificate;
  const int n = system.num_variables();
  if (!system.couplings().empty()) {
    // The couplings are not multi-affine, so G = A F has no extremes at the corners:
    // the Krawczyk test on boxes of growing radius instead (ARCHITECTURE "Couplings").
    if (system.num_certified_equations() != n || static_cast<int>(x.size()) != n) return certificate;
    for (double radius = 1e-12; radius <= 1e-4; radius *= 10) {
      Box box;
      box.far_charts = far_charts;
      for (int i = 0; i < n; ++i) {
        box.lo.push_back(x[i] - radius * (1 + std::abs(x[i])));
        box.hi.push_back(x[i] + radius * (1 + std::abs(x[i])));
      }
      if (KrawczykProves(system, box)) {
        certificate.proven = certificate.unique = true;
        certificate.box = std::move(box);
        return certificate;
      }
    }
    return certificate;
  }
  // F(x), J(x) and the preconditioner A ≈ J(x)⁻¹, once for every radius below.
  const std::optional<KrawczykAtPoint> at_x = KrawczykAtPoint::At(system, far_charts, x);
  if (!at_x) return certificate;

  // The first radius tried: G_i at x itself, evaluated as below, lies within a bound
  // that the values on x_i's faces, about ±radius (1 + |x_i|) away, must clear; smaller
  // radii (below its magnitude) would fail and are skipped.
  double first_radius = 1e-12;
  for (int i = 0; i < n; ++i) {
    double magnitude = 0.0, sum = 0.0;
    for (int r = 0; r < n; ++r) {
      sum += at_x->precondition()(i, r) * at_x->value(r);
      magnitude += at_x->magnitude_of_precondition()(i, r) * at_x->error(r);
    }
    magnitude += std::abs(sum);
    while (first_radius < 1e-5 && first_radius * (1 + std::abs(x[i])) < magnitude) first_radius *= 10;
  }
  MirandaScratch scratch;
  for (double radius = first_radius; radius <= 1e-4; radius *= 10) {
    Box box;
    box.far_charts = far_charts;
    box.lo.resize(n);
    box.hi.resize(n);
    for (int i = 0; i < n; ++i) {
      box.lo[i] = x[i] - radius * (1 + std::abs(x[i]));
      box.hi[i] = x[i] + radius * (1 + std::abs(x[i]));
    }
    // Krawczyk's test first: about a tenth of Miranda's cost, and it holds for regular
    // roots; Miranda's, on the corners, where the spread bound is too coarse.
    certificate.unique = at_x->Holds(box);
    if (certificate.unique || MirandaHolds(system, far_charts, box, at_x->precondition(),
                                           at_x->magnitude_of_precondition(), &scratch)) {
      certificate.proven = true;
      certificate.box = std::move(box);
      return certificate;
    }
  }
  return certificate;
}

}  // namespace constraint
