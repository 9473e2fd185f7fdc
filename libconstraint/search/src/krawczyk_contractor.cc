#include "constraint/search/krawczyk_contractor.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <span>

#include <Eigen/Dense>

#include "constraint/algebra/interval.h"
#include "constraint/search/krawczyk.h"
#include "corner_kernels.h"
#include "fixed_size.h"
#include "rounding_bounds.h"

namespace constraint {
namespace {

using rounding::Above;
using rounding::Gamma;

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

// The values and gradients of four dense multi-affine polynomials on the same k axes,
// each at its own point: lane l of `coefficients` (4 per monomial) at lane l of
// x (4 per axis), into `value` (4) and `gradient` (4 per axis).
// DenseMultiAffine::EvaluateWithGradient's fold, lane by lane, so each lane has the
// roundings bounded there (at most 2k along any coefficient's path). `v` and `d` are
// work space of 4 × 2^k doubles each.
CONSTRAINT_HOT_CLONES
void FoldFour(const double* coefficients, int k, const double* x, double* value, double* gradient, double* v,
              double* d) {
  using kernels::Load;
  using kernels::Store;
  const size_t size = size_t{1} << k;
  std::copy(coefficients, coefficients + 4 * size, v);
  // d[2^b, 2^(b+1)): ∂/∂x_b folded so far. When axis a is folded, ∂/∂x_a is f₁ of
  // that axis, and every earlier derivative folds along.
  for (int a = k - 1; a >= 0; --a) {
    const size_t h = size_t{1} << a;
    const kernels::V4 xa = Load(x + 4 * a);
    for (int b = a + 1; b < k; ++b) {
      double* db = d + 4 * (size_t{1} << b);
      for (size_t i = 0; i < h; ++i) Store(db + 4 * i, Load(db + 4 * i) + xa * Load(db + 4 * (i + h)));
    }
    double* da = d + 4 * h;
    for (size_t i = 0; i < h; ++i) {
      const kernels::V4 high = Load(v + 4 * (i + h));
      Store(da + 4 * i, high);
      Store(v + 4 * i, Load(v + 4 * i) + xa * high);
    }
  }
  for (int b = 0; b < k; ++b) std::copy_n(d + 4 * (size_t{1} << b), 4, gradient + 4 * b);
  std::copy_n(v, 4, value);
}

}  // namespace

KrawczykContractor::KrawczykContractor(const EquationSystem& system, double width, int max_folded_variables)
    : system_(system),
      width_(width),
      max_folded_variables_(std::min(max_folded_variables, DenseMultiAffine::kMaxDenseVariables)) {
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
    // EquationSystem::ChartPolynomial and ChartMagnitudes, made dense from the flipped
    // terms without building the polynomials (this runs per search and chart
    // combination). An equation of more variables than max_folded_variables_ keeps its
    // terms.
    const Monomial flip = far_charts & system_.angle_variables() & system_.loops()[static_cast<size_t>(eq.loop)].variables();
    Monomial own = 0;
    eq.polynomial.ForEachTermFlipped(flip, [&own](Monomial m, double) { own |= m; });
    eq.magnitudes.ForEachTermFlipped(flip, [&own](Monomial m, double) { own |= m; });
    const size_t terms = eq.polynomial.terms().size();
    if (std::popcount(own) > max_folded_variables_) {
      e.polynomial = system_.ChartPolynomial(j, far_charts);
      e.abs_polynomial = e.polynomial.Abs();
      e.magnitudes = system_.ChartMagnitudes(j, far_charts);
    } else {
      std::array<int, kMaxVariables> axis_of{};
      std::vector<int> variables;
      for (Monomial m = own; m != 0; m &= m - 1) {
        axis_of[static_cast<size_t>(std::countr_zero(m))] = static_cast<int>(variables.size());
        variables.push_back(std::countr_zero(m));
      }
      const auto index = [&axis_of](Monomial monomial) {
        size_t c = 0;
        for (Monomial m = monomial; m != 0; m &= m - 1) {
          c |= size_t{1} << axis_of[static_cast<size_t>(std::countr_zero(m))];
        }
        return c;
      };
      e.folded.assign(size_t{4} << variables.size(), 0.0);
      eq.polynomial.ForEachTermFlipped(flip, [&](Monomial m, double a) {
        double* lanes = e.folded.data() + 4 * index(m);
        lanes[0] = a;
        lanes[1] = lanes[2] = std::abs(a);
      });
      eq.magnitudes.ForEachTermFlipped(flip, [&](Monomial m, double a) { e.folded[4 * index(m) + 3] = std::abs(a); });
      e.variables = std::move(variables);
    }
    e.coefficient_error = 2 * system_.loops()[static_cast<size_t>(eq.loop)].ExpansionRounding();
    // Folded, each value or derivative of k variables has at most 2k roundings along
    // any coefficient's path (k multiplications, k additions); term by term, k + terms.
    // A derivative's radius (EvaluateRow) takes the difference of two computed values of
    // ∂|P| and the error of ∂P at the centre: 2e ≥ 3γ_{2k} + 2u and 3γ_{k+terms} + 2u
    // hold with this e (k ≤ n).
    e.evaluation_error = Gamma(static_cast<double>(2 * terms + 3 * n + 2));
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
  const auto un = static_cast<size_t>(n);
  std::array<double, kMaxVariables> at_centre, abs_at_box, abs_at_centre, mag_derivative;
  double value = 0.0, value_abs = 0.0, mag_box = 0.0;
  if (!e.folded.empty()) {
    std::fill_n(at_centre.begin(), un, 0.0);
    std::fill_n(abs_at_box.begin(), un, 0.0);
    std::fill_n(abs_at_centre.begin(), un, 0.0);
    std::fill_n(mag_derivative.begin(), un, 0.0);
    std::array<double, 4 * kMaxVariables> x, gradient;
    const int k = static_cast<int>(e.variables.size());
    for (int a = 0; a < k; ++a) {
      const auto v = static_cast<size_t>(e.variables[static_cast<size_t>(a)]);
      const double lanes[4] = {centre[v], box_mag[v], centre_mag[v], box_mag[v]};
      std::copy_n(lanes, 4, x.data() + 4 * a);
    }
    thread_local std::vector<double> work;  // reused: this runs per row of every pass
    if (work.size() < (size_t{8} << k)) work.resize(size_t{8} << k);
    double values[4];
    FoldFour(e.folded.data(), k, x.data(), values, gradient.data(), work.data(), work.data() + (size_t{4} << k));
    value = values[0];
    value_abs = values[1];
    mag_box = values[3];
    for (int a = 0; a < k; ++a) {
      const auto v = static_cast<size_t>(e.variables[static_cast<size_t>(a)]);
      const double* g = gradient.data() + 4 * a;
      at_centre[v] = g[0];
      abs_at_box[v] = g[1];
      abs_at_centre[v] = g[2];
      mag_derivative[v] = g[3];
    }
  } else {
    const std::span<double> g_centre(at_centre.data(), un), g_box(abs_at_box.data(), un),
        g_centre_mag(abs_at_centre.data(), un), g_mag(mag_derivative.data(), un);
    value = e.polynomial.EvaluateWithGradient({centre, un}, g_centre);
    value_abs = e.abs_polynomial.EvaluateWithGradient({box_mag, un}, g_box);
    e.abs_polynomial.EvaluateWithGradient({centre_mag, un}, g_centre_mag);
    mag_box = e.magnitudes.EvaluateWithGradient({box_mag, un}, g_mag);
  }
  // γ·M bounds two errors: the coefficients' (expansion, constants' radii), at x̃, and
  // what elimination leaves at a root (the residue, a function of the eliminated
  // values, so only a bound at each root x* ∈ X). Both are below γ·M(|X|).
  *value_out = value;
  *value_error = Above(e.evaluation_error * value_abs + 2 * e.coefficient_error * mag_box);
  // P is affine in x_k: ∂P/∂x_k is its coefficient polynomial, and over X it lies within
  // ∂|P|/∂x_k(|x̃| + r) − ∂|P|/∂x_k(|x̃|) of its value at x̃.
  for (size_t k = 0; k < un; ++k) {
    jr[k] = at_centre[k];
    rr[k] = Above(abs_at_box[k] - abs_at_centre[k] + 2 * e.evaluation_error * abs_at_box[k] +
                  e.coefficient_error * mag_derivative[k]);
  }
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
