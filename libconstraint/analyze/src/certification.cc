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

constexpr double kUnit = 0x1p-53;  // the unit roundoff of double

using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 20, 20>;
using Column = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 20, 1>;

// Krawczyk's test on `box` around x for the primary equations F (ARCHITECTURE,
// "Rounding"): K = x − Y F(x) + (I − Y J)(box − x) inside the box's interior proves
// that F has exactly one root in it, for any Y, if J holds every derivative of F over
// the box. F(x) and J(x) are the loops' bounded values and derivatives at x; elsewhere
// in the box a derivative differs from J(x) by at most Σ_j ρ_j |∂²F/∂x_i∂x_j| (F is
// affine in each variable, so a step along one axis at a time changes ∂F/∂x_i by the
// step times ∂²F/∂x_i∂x_j somewhere in the box), bounded by the factors' norms
// (LoopClosure::SecondDerivativeBounds). K's rows, their roundings included, from
// KrawczykRows. About n³ operations, against the 2ⁿ corner products of Miranda's test
// below.
bool KrawczykHolds(const EquationSystem& system, Monomial far_charts, const std::vector<double>& x,
                   const Box& box, const Square& precondition,
                   const std::vector<LoopClosure::BoundedProduct>& loop_at_x,
                   const std::vector<std::vector<LoopClosure::BoundedProduct>>& gradient) {
  const std::vector<int>& primary = system.primary_equations();
  const int n = system.num_variables();
  const size_t un = static_cast<size_t>(n);
  // ρ_j: the farther face of x_j, rounded up.
  std::array<double, 20> reach, value, error, shift, width;
  for (size_t j = 0; j < un; ++j) {
    reach[j] = std::max(x[j] - box.lo[j], box.hi[j] - x[j]) * (1 + 4 * kUnit);
  }
  std::vector<std::vector<std::array<double, 2>>> curvature(system.loops().size());
  std::array<double, 400> derivative, spread;  // row major, n × n
  for (size_t r = 0; r < un; ++r) {
    const Equation& eq = system.equations()[static_cast<size_t>(primary[r])];
    const size_t l = static_cast<size_t>(eq.loop);
    if (curvature[l].empty()) curvature[l] = system.loops()[l].SecondDerivativeBounds(box.lo, box.hi, far_charts);
    const size_t part = eq.component < 4 ? 0 : 1;
    value[r] = loop_at_x[l].value.component(eq.component);
    error[r] = loop_at_x[l].error.component(eq.component);
    for (size_t i = 0; i < un; ++i) {
      const LoopClosure::BoundedProduct& d = gradient[l][i];
      // A sum of nonnegative terms: 10⁻¹² relative covers its n + 1 roundings.
      double s = d.error.component(eq.component);
      for (size_t j = 0; j < un; ++j) s += reach[j] * curvature[l][i * un + j][part];
      derivative[r * un + i] = d.value.component(eq.component);
      spread[r * un + i] = s * (1 + 1e-12);
    }
  }
  KrawczykRows(n, n, precondition.data(), value.data(), error.data(), derivative.data(), spread.data(),
               reach.data(), shift.data(), width.data());
  for (size_t i = 0; i < un; ++i) {
    const Interval k = Interval(x[i]) - Interval(shift[i]) + Interval(-width[i], width[i]);
    if (!(k.lo() > box.lo[i] && k.hi() < box.hi[i])) return false;  // NaN fails too
  }
  return true;
}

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
  const double gamma_n = n * kUnit / (1 - n * kUnit);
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
      b += 2 * kUnit * (std::abs(sum[c]) + b);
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
  const std::vector<int>& primary = system.primary_equations();
  if (static_cast<int>(primary.size()) != n || n == 0 || n > 20) return certificate;
  // An equation that is not one component of its loop (a combination left by variable
  // elimination) has no exact interval evaluation here: nothing is proven on it.
  for (int j : primary) {
    if (system.equations()[j].component < 0) return certificate;
  }

  // Per loop: its product and derivatives at x in double with bounds on their errors,
  // for Krawczyk's test; the preconditioner only needs to be near J(x)⁻¹. Matrices of at
  // most 20 × 20 (the limit above) live on the stack.
  const size_t loops = system.loops().size();
  std::vector<LoopClosure::BoundedProduct> loop_at_x(loops);
  std::vector<std::vector<LoopClosure::BoundedProduct>> gradient(loops);
  Square jacobian(n, n);
  for (int r = 0; r < n; ++r) {
    const Equation& eq = system.equations()[primary[r]];
    if (gradient[eq.loop].empty()) {
      system.loops()[eq.loop].EvaluateGradientBounded(x, far_charts, &loop_at_x[eq.loop], &gradient[eq.loop]);
    }
    for (int i = 0; i < n; ++i) {
      jacobian(r, i) = gradient[eq.loop][static_cast<size_t>(i)].value.component(eq.component);
    }
  }
  const Eigen::PartialPivLU<Square> lu(jacobian);
  if (!(lu.rcond() >= 1e-15)) return certificate;  // singular or nearly so (NaN too)
  const Square precondition = lu.inverse();
  if (!precondition.allFinite()) return certificate;
  const Square magnitude_of_precondition = precondition.cwiseAbs();

  // The first radius tried: G_i at x itself, evaluated as below, lies within a bound
  // that the values on x_i's faces, about ±radius (1 + |x_i|) away, must clear; smaller
  // radii (below its magnitude) would fail and are skipped.
  double first_radius = 1e-12;
  {
    Column value(n), error(n);
    for (int r = 0; r < n; ++r) {
      const Equation& eq = system.equations()[primary[r]];
      value[r] = loop_at_x[eq.loop].value.component(eq.component);
      error[r] = loop_at_x[eq.loop].error.component(eq.component);
    }
    const Column magnitude = (precondition * value).cwiseAbs() + magnitude_of_precondition * error;
    for (int i = 0; i < n; ++i) {
      while (first_radius < 1e-5 && first_radius * (1 + std::abs(x[i])) < magnitude[i]) first_radius *= 10;
    }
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
    certificate.unique = KrawczykHolds(system, far_charts, x, box, precondition, loop_at_x, gradient);
    if (certificate.unique ||
        MirandaHolds(system, far_charts, box, precondition, magnitude_of_precondition, &scratch)) {
      certificate.proven = true;
      certificate.box = std::move(box);
      return certificate;
    }
  }
  return certificate;
}

}  // namespace constraint
