#include "constraint/search/krawczyk_contractor.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "constraint/algebra/interval.h"
#include "constraint/search/krawczyk.h"
#include "fixed_size.h"
#include "rounding_bounds.h"

namespace constraint {
namespace {

using rounding::Above;
using rounding::Gamma;

// Products of x over a term's variables `vars` (s of them), with each left out in turn:
// out[p] = Π_{q ≠ p} x[vars[q]], and the whole product returned. Prefix and suffix
// products, so O(s).
double ProductsLeavingOneOut(const int* vars, int s, const double* x, double* out) {
  double prefix = 1.0;
  for (int p = 0; p < s; ++p) {
    out[p] = prefix;
    prefix *= x[vars[p]];
  }
  double suffix = 1.0;
  for (int p = s - 1; p >= 0; --p) {
    out[p] *= suffix;
    suffix *= x[vars[p]];
  }
  return prefix;
}

struct Scratch {
  std::vector<double> f, f_err, jac, jac_rad, centre, radius, centre_mag, box_mag, y, shift, reach;
  Box next;
  void Resize(int m, int n) {
    const auto um = static_cast<size_t>(m), un = static_cast<size_t>(n);
    f.resize(um);
    f_err.resize(um);
    jac.resize(um * un);
    jac_rad.resize(um * un);
    for (std::vector<double>* v : {&centre, &radius, &centre_mag, &box_mag, &shift, &reach}) v->resize(un);
    y.resize(un * um);
  }
};

// Y = (JᵀJ)⁻¹Jᵀ (n × m, column major) from J (m × n, row major): any Y keeps the roots,
// one near a left inverse contracts. N is n, or Eigen::Dynamic (WithFixedSize). False
// where J is not finite or JᵀJ not positive definite.
template <int N>
bool LeftInverse(const double* jac, int m, int n, double* y) {
  constexpr int kMax = N == Eigen::Dynamic ? kMaxVariables : N;
  using Square = Eigen::Matrix<double, N, N, 0, kMax, kMax>;
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, N, Eigen::RowMajor, Eigen::Dynamic, kMax>;
  const Eigen::Map<const Rows> middle(jac, m, n);
  if (!middle.allFinite()) return false;
  const Square normal = middle.transpose() * middle;
  const Eigen::LLT<Square> llt(normal);
  if (llt.info() != Eigen::Success) return false;
  // Column q of Y solves JᵀJ y = (row q of J)ᵀ: solves on vectors, which Eigen unrolls
  // at fixed sizes (on the identity as a matrix it took its blocked kernels at 4 × 4).
  using Column = Eigen::Matrix<double, N, 1, 0, kMax, 1>;
  for (int q = 0; q < m; ++q) {
    Column column = middle.row(q).transpose();
    llt.solveInPlace(column);
    for (int i = 0; i < n; ++i) y[static_cast<size_t>(q * n + i)] = column(i);
  }
  for (int k = 0; k < m * n; ++k) {
    if (!std::isfinite(y[k])) return false;
  }
  return true;
}

}  // namespace

KrawczykContractor::KrawczykContractor(const EquationSystem& system, double width)
    : system_(system), width_(width) {
  variables_ = 0;
  for (int i = 0; i < system.num_variables() && i < kMaxVariables; ++i) variables_ |= Monomial{1} << i;
}

const std::vector<KrawczykContractor::ChartEquation>& KrawczykContractor::InCharts(Monomial far_charts) const {
  {
    const std::lock_guard<std::mutex> guard(lock_);
    const auto found = charts_.find(far_charts);
    if (found != charts_.end()) return found->second;
  }
  const int n = system_.num_variables();
  std::vector<ChartEquation> equations(static_cast<size_t>(system_.num_equations()));
  for (int j = 0; j < system_.num_equations(); ++j) {
    const Equation& eq = system_.equations()[static_cast<size_t>(j)];
    ChartEquation& e = equations[static_cast<size_t>(j)];
    // EquationSystem::ChartPolynomial and ChartMagnitudes term by term, without building
    // the polynomials (this runs per search and chart combination).
    const Monomial flip = far_charts & system_.angle_variables() & system_.loops()[static_cast<size_t>(eq.loop)].variables();
    auto add = [&e, flip](const MultiAffinePolynomial& from, bool magnitudes, std::vector<Term>* to) {
      to->reserve(from.terms().size());
      from.ForEachTermFlipped(flip, [&](Monomial monomial, double coefficient) {
        const int first = static_cast<int>(e.variables.size());
        for (Monomial m = monomial; m != 0; m &= m - 1) e.variables.push_back(std::countr_zero(m));
        to->push_back({magnitudes ? std::abs(coefficient) : coefficient, first,
                       static_cast<int>(e.variables.size()) - first});
      });
    };
    e.variables.reserve(static_cast<size_t>(n) * (eq.polynomial.terms().size() + eq.magnitudes.terms().size()));
    add(eq.polynomial, false, &e.polynomial);
    add(eq.magnitudes, true, &e.magnitudes);
    e.coefficient_error = 2 * system_.loops()[static_cast<size_t>(eq.loop)].ExpansionRounding();
    // Each product a·Π x has at most n roundings and the sum one per term; a derivative's
    // radius below also subtracts two such products.
    e.evaluation_error = Gamma(static_cast<double>(e.polynomial.size() + 2 * n + 2));
  }
  const std::lock_guard<std::mutex> guard(lock_);
  return charts_.emplace(far_charts, std::move(equations)).first->second;  // or the one made meanwhile
}

PruneOutcome KrawczykContractor::DoContract(BoxView view, Monomial /*changed*/) const {
  const int n = view.num_variables();
  if (!(view.MaxWidth() <= width_)) return PruneOutcome::kReduced;
  thread_local Box box;  // reused: this runs on most small boxes of a search
  box.lo.assign(view.lo(), view.lo() + n);
  box.hi.assign(view.hi(), view.hi() + n);
  box.far_charts = view.far_charts();
  const Contraction c = Contract(&box);
  if (c == Contraction::kEmpty) return PruneOutcome::kEmpty;
  if (c == Contraction::kNarrowed) {
    std::copy(box.lo.begin(), box.lo.end(), view.lo());
    std::copy(box.hi.begin(), box.hi.end(), view.hi());
  }
  return PruneOutcome::kReduced;
}

void KrawczykContractor::EvaluateRow(const ChartEquation& e, int n, const double* centre, const double* centre_mag,
                                     const double* box_mag, double* value_out, double* value_error, double* jr,
                                     double* rr) {
  std::array<double, kMaxVariables> at_centre, at_centre_mag, at_box_mag;
  double value = 0.0, value_abs = 0.0;
  for (const Term& t : e.polynomial) {
    const int* vars = e.variables.data() + t.first;
    const int s = t.count;
    const double whole = ProductsLeavingOneOut(vars, s, centre, at_centre.data());
    ProductsLeavingOneOut(vars, s, centre_mag, at_centre_mag.data());
    const double whole_mag = ProductsLeavingOneOut(vars, s, box_mag, at_box_mag.data());
    const double a = std::abs(t.coefficient);
    value += t.coefficient * whole;
    value_abs += a * whole_mag;
    // f is affine in x_k: ∂f/∂x_k is its coefficient polynomial, and over X it lies
    // within |a|(Π(|x̃|+r) − Π|x̃|) of its value at x̃ for each term.
    for (int p = 0; p < s; ++p) {
      jr[vars[p]] += t.coefficient * at_centre[p];
      rr[vars[p]] += a * (at_box_mag[p] - at_centre_mag[p]) + 2 * e.evaluation_error * a * at_box_mag[p];
    }
  }
  double mag_box = 0.0;
  std::array<double, kMaxVariables> mag_derivative{};
  for (const Term& t : e.magnitudes) {
    const int* vars = e.variables.data() + t.first;
    mag_box += t.coefficient * ProductsLeavingOneOut(vars, t.count, box_mag, at_box_mag.data());
    for (int p = 0; p < t.count; ++p) mag_derivative[static_cast<size_t>(vars[p])] += t.coefficient * at_box_mag[p];
  }
  // γ·M bounds two errors: the coefficients' (expansion, constants' radii), at x̃, and
  // what elimination leaves at a root (the residue, a function of the eliminated
  // values, so only a bound at each root x* ∈ X). Both are below γ·M(|X|).
  *value_out = value;
  *value_error = Above(e.evaluation_error * value_abs + 2 * e.coefficient_error * mag_box);
  for (int k = 0; k < n; ++k) rr[k] = Above(rr[k] + e.coefficient_error * mag_derivative[static_cast<size_t>(k)]);
}

// A pass is kept only if it shrinks some side to below this share of its width. Where
// rounding stops the operator (about 5·10⁻¹⁰ wide on a wrist's reduced system) a pass only
// moves bounds by a few ulps, and each such move had the search prune the box again and
// call this again (3 % of a PUMA target's instructions).
constexpr double kKeptShrink = 15.0 / 16.0;

Contraction KrawczykContractor::Contract(Box* box, double enough) const {
  const int n = system_.num_variables();
  const int m = system_.num_equations();
  if (n == 0 || n > kMaxVariables || m < n || box->size() != n) return Contraction::kUnchanged;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(box->lo[i]) || !std::isfinite(box->hi[i])) return Contraction::kUnchanged;
  }
  const std::vector<ChartEquation>& equations = InCharts(box->far_charts);
  // Row j: f_j(x̃) within f_err[j]; J_jk over X within jac_rad[j n + k] of jac[j n + k].
  // Work space reused across calls on a thread (a search calls this on many boxes).
  thread_local Scratch scratch;
  scratch.Resize(m, n);
  std::vector<double>& f = scratch.f;
  std::vector<double>& f_err = scratch.f_err;
  std::vector<double>& jac = scratch.jac;
  std::vector<double>& jac_rad = scratch.jac_rad;
  std::vector<double>& centre = scratch.centre;
  std::vector<double>& radius = scratch.radius;
  std::vector<double>& centre_mag = scratch.centre_mag;
  std::vector<double>& box_mag = scratch.box_mag;
  Contraction outcome = Contraction::kUnchanged;
  constexpr int kMaxPasses = 8;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    for (int i = 0; i < n; ++i) {
      centre[i] = 0.5 * (box->lo[i] + box->hi[i]);
      // |x − x̃| ≤ radius over the box, rounded up.
      radius[i] = std::max((Interval(box->hi[i]) - Interval(centre[i])).hi(),
                           (Interval(centre[i]) - Interval(box->lo[i])).hi());
      centre_mag[i] = std::abs(centre[i]);
      box_mag[i] = (Interval(centre_mag[i]) + Interval(radius[i])).hi();
    }
    std::fill(jac.begin(), jac.end(), 0.0);
    std::fill(jac_rad.begin(), jac_rad.end(), 0.0);
    for (int j = 0; j < m; ++j) {
      EvaluateRow(equations[static_cast<size_t>(j)], n, centre.data(), centre_mag.data(), box_mag.data(), &f[j],
                  &f_err[j], &jac[static_cast<size_t>(j * n)], &jac_rad[static_cast<size_t>(j * n)]);
    }
    const bool inverted = WithFixedSize(n, [&](auto size) {
      return LeftInverse<decltype(size)::value>(jac.data(), m, n, scratch.y.data());
    });
    if (!inverted) return outcome;
    KrawczykRows(m, n, scratch.y.data(), f.data(), f_err.data(), jac.data(), jac_rad.data(), radius.data(),
                 scratch.shift.data(), scratch.reach.data());
    double old_width = 0.0, new_width = 0.0;
    bool narrower = false;
    Box& next = scratch.next;
    next = *box;
    for (int i = 0; i < n; ++i) {
      const double yf = scratch.shift[i], r = scratch.reach[i];
      const Interval k = Interval(centre[i]) - Interval(yf) + Interval(-r, r);
      next.lo[i] = std::max(box->lo[i], k.lo());
      next.hi[i] = std::min(box->hi[i], k.hi());
      if (!(next.lo[i] <= next.hi[i])) return Contraction::kEmpty;
      narrower = narrower || next.hi[i] - next.lo[i] < kKeptShrink * (box->hi[i] - box->lo[i]);
      old_width = std::max(old_width, box->hi[i] - box->lo[i]);
      new_width = std::max(new_width, next.hi[i] - next.lo[i]);
    }
    if (!narrower) return outcome;
    std::swap(*box, next);
    outcome = Contraction::kNarrowed;
    if (new_width > 0.5 * old_width || new_width <= enough) return outcome;
  }
  return outcome;
}

}  // namespace constraint
