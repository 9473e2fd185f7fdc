#include "constraint/search/krawczyk.h"

#include <bit>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "constraint/algebra/interval.h"
#include "constraint/system/coupling_equation.h"

namespace constraint {
namespace {

AngleChart ChartOf(Monomial far_charts, int v) {
  return ((far_charts >> v) & 1) ? AngleChart::kFar : AngleChart::kNear;
}

Interval Hull(Interval a, Interval b) {
  return {std::min(a.lo(), b.lo()), std::max(a.hi(), b.hi())};
}

// dθ/dt = 2 / (1 + t²) over t ∈ [lo, hi].
Interval AngleDerivative(double lo, double hi) {
  const double near = (lo <= 0 && hi >= 0) ? 0.0 : std::min(std::abs(lo), std::abs(hi));
  const double far = std::max(std::abs(lo), std::abs(hi));
  const Interval square((Interval(near) * Interval(near)).lo(), (Interval(far) * Interval(far)).hi());
  return Interval(2.0) / (Interval(1.0) + Interval(std::max(0.0, square.lo()), square.hi()));
}

// The values of one coupling side at [lo, hi] (a point when lo = hi).
Interval SideValues(const CouplingEquation& e, bool side_a, const std::vector<Variable>& variables,
                    Monomial far, double lo, double hi, int turns) {
  const int v = side_a ? e.a : e.b;
  if (v < 0) return Interval(side_a ? e.a_value : e.b_value);
  if (side_a || e.b_is_angle) {
    const Interval q = ChartAngleEnclosure(ChartOf(far, v), lo, hi);
    return q + Interval(static_cast<double>(turns)) * TwoPiInterval();
  }
  const double s = variables[static_cast<size_t>(v)].scale;
  return {(Interval(lo) * Interval(s)).lo(), (Interval(hi) * Interval(s)).hi()};
}

}  // namespace

bool KrawczykProves(const EquationSystem& system, const Box& box) {
  const int n = system.num_variables();
  const std::vector<int>& primary = system.primary_equations();
  const std::vector<CouplingEquation>& couplings = system.couplings();
  if (system.num_certified_equations() != n || n == 0 || n > 20 || box.size() != n) return false;
  for (int j : primary) {
    if (system.equations()[static_cast<size_t>(j)].component < 0) return false;
  }
  for (int i = 0; i < n; ++i) {
    if (!(box.hi[i] > box.lo[i]) || !std::isfinite(box.hi[i] - box.lo[i])) return false;
  }
  const Monomial far = box.far_charts;
  const std::vector<double> centre = box.Center();
  std::vector<Interval> f(static_cast<size_t>(n));
  std::vector<Interval> jac(static_cast<size_t>(n * n), Interval(0.0));
  auto J = [&](int r, int k) -> Interval& { return jac[static_cast<size_t>(r * n + k)]; };

  // Loop rows: the products at the box's corners and at its centre.
  std::vector<std::vector<DualQuaternion<Interval>>> corners(system.loops().size());
  std::vector<std::vector<DualQuaternion<Interval>>> at_centre(system.loops().size());
  std::vector<Interval> lo(box.lo.begin(), box.lo.end()), hi(box.hi.begin(), box.hi.end());
  std::vector<Interval> mid(centre.begin(), centre.end());
  int r = 0;
  for (int j : primary) {
    const Equation& eq = system.equations()[static_cast<size_t>(j)];
    const LoopClosure& loop = system.loops()[static_cast<size_t>(eq.loop)];
    if (corners[eq.loop].empty()) {
      corners[eq.loop] = loop.EvaluateCorners<Interval>(lo, hi, far);
      at_centre[eq.loop] = loop.EvaluateCorners<Interval>(mid, mid, far);
    }
    f[r] = at_centre[eq.loop][0].component(eq.component);
    std::vector<int> vars;
    for (Monomial m = loop.variables(); m != 0; m &= m - 1) vars.push_back(std::countr_zero(m));
    const int corners_count = 1 << vars.size();
    for (size_t p = 0; p < vars.size(); ++p) {
      const int k = vars[p];
      const Interval width = Interval(box.hi[k]) - Interval(box.lo[k]);
      Interval range;
      bool first = true;
      for (int c = 0; c < corners_count; ++c) {
        if ((c >> p) & 1) continue;
        const Interval diff = corners[eq.loop][static_cast<size_t>(c | (1 << p))].component(eq.component) -
                              corners[eq.loop][static_cast<size_t>(c)].component(eq.component);
        range = first ? diff : Hull(range, diff);
        first = false;
      }
      // f is affine in x_k: the difference quotient is its derivative exactly, and the
      // derivative is multi-affine in the others, so its extremes are at the corners.
      J(r, k) = range / width;
    }
    ++r;
  }
  // Coupling rows: g = q_b − ratio · q_a − offset − turns_b · 2π.
  for (const CouplingEquation& e : couplings) {
    int turns_a = 0;
    if (e.a >= 0) {
      const std::vector<TurnPiece> pieces =
          WithinTurn(ChartAngleEnclosure(ChartOf(far, e.a), box.lo[e.a], box.hi[e.a]), e.a_turn_start);
      if (pieces.size() != 1) return false;  // the driving angle's turn splits the box
      turns_a = pieces[0].turns;
    }
    const Interval ratio(e.ratio), offset(e.offset);
    auto side = [&](bool a, bool point) {
      const int v = a ? e.a : e.b;
      const double l = v < 0 ? 0.0 : (point ? centre[v] : box.lo[v]);
      const double h = v < 0 ? 0.0 : (point ? centre[v] : box.hi[v]);
      return SideValues(e, a, system.variables(), far, l, h, a ? turns_a : 0);
    };
    Interval g = side(false, true) - ratio * side(true, true) - offset;
    if (e.b_is_angle) {
      const double turns_b = std::round(g.mid() / (2 * std::numbers::pi));
      g = g - Interval(turns_b) * TwoPiInterval();
    }
    f[r] = g;
    if (e.a >= 0) J(r, e.a) = -ratio * AngleDerivative(box.lo[e.a], box.hi[e.a]);
    if (e.b >= 0) {
      J(r, e.b) = e.b_is_angle ? AngleDerivative(box.lo[e.b], box.hi[e.b])
                               : Interval(system.variables()[static_cast<size_t>(e.b)].scale);
    }
    ++r;
  }
  Eigen::MatrixXd middle(n, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) middle(i, k) = J(i, k).mid();
  }
  if (!middle.allFinite()) return false;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(middle);
  if (!lu.isInvertible()) return false;
  const Eigen::MatrixXd a = lu.inverse();
  if (!a.allFinite()) return false;
  for (int i = 0; i < n; ++i) {
    Interval k = Interval(centre[i]);
    for (int q = 0; q < n; ++q) k -= Interval(a(i, q)) * f[q];
    for (int j = 0; j < n; ++j) {
      Interval m = Interval(i == j ? 1.0 : 0.0);
      for (int q = 0; q < n; ++q) m -= Interval(a(i, q)) * J(q, j);
      k += m * (Interval(box.lo[j], box.hi[j]) - Interval(centre[j]));
    }
    if (!(k.lo() > box.lo[i] && k.hi() < box.hi[i])) return false;
  }
  return true;
}

}  // namespace constraint

namespace constraint {
namespace {

// One equation's polynomial and magnitudes in a box's charts, with its rounding factor.
struct ChartEquation {
  MultiAffinePolynomial polynomial, magnitudes;
  double gamma;
};

// Upper bound of γ·M(|x|) with |x_i| ≤ bound[i], over the terms of M that hold `with`
// (every term when `with` is 0), the variable `without` left out of each product.
double RoundingBound(const ChartEquation& e, const std::vector<double>& bound, Monomial with, int without) {
  Interval sum(0.0);
  for (const auto& term : e.magnitudes.terms()) {
    if ((term.monomial & with) != with) continue;
    Interval v(term.coefficient);
    for (Monomial m = term.monomial; m != 0; m &= m - 1) {
      const int i = std::countr_zero(m);
      if (i != without) v *= Interval(bound[static_cast<size_t>(i)]);
    }
    sum += v;
  }
  return (Interval(e.gamma) * Interval(sum.hi())).hi();
}

}  // namespace

Contraction KrawczykContract(const EquationSystem& system, Box* box) {
  const int n = system.num_variables();
  const int m = system.num_equations();
  if (n == 0 || m < n || box->size() != n) return Contraction::kUnchanged;
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(box->lo[i]) || !std::isfinite(box->hi[i])) return Contraction::kUnchanged;
  }
  std::vector<ChartEquation> equations;
  equations.reserve(static_cast<size_t>(m));
  for (int j = 0; j < m; ++j) {
    const Equation& eq = system.equations()[static_cast<size_t>(j)];
    equations.push_back({system.ChartPolynomial(j, box->far_charts), system.ChartMagnitudes(j, box->far_charts),
                         2 * system.loops()[static_cast<size_t>(eq.loop)].ExpansionRounding()});
  }
  std::vector<Interval> f(static_cast<size_t>(m)), jac(static_cast<size_t>(m * n));
  std::vector<double> centre_mag(static_cast<size_t>(n)), box_mag(static_cast<size_t>(n));
  Contraction outcome = Contraction::kUnchanged;
  constexpr int kMaxPasses = 8;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    const std::vector<double> centre = box->Center();
    for (int i = 0; i < n; ++i) {
      centre_mag[i] = std::abs(centre[i]);
      box_mag[i] = std::max(std::abs(box->lo[i]), std::abs(box->hi[i]));
    }
    std::fill(jac.begin(), jac.end(), Interval(0.0));
    for (int j = 0; j < m; ++j) {
      const ChartEquation& e = equations[static_cast<size_t>(j)];
      Interval value(0.0);
      for (const auto& term : e.polynomial.terms()) {
        Interval v(term.coefficient);
        for (Monomial s = term.monomial; s != 0; s &= s - 1) v *= Interval(centre[std::countr_zero(s)]);
        value += v;
        // f is affine in each x_k: ∂f/∂x_k over X is its coefficient polynomial there.
        for (Monomial s = term.monomial; s != 0; s &= s - 1) {
          const int k = std::countr_zero(s);
          Interval d(term.coefficient);
          for (Monomial o = term.monomial & ~(Monomial{1} << k); o != 0; o &= o - 1) {
            const int i = std::countr_zero(o);
            d *= Interval(box->lo[i], box->hi[i]);
          }
          jac[static_cast<size_t>(j * n + k)] += d;
        }
      }
      const double e0 = RoundingBound(e, centre_mag, 0, -1);
      f[static_cast<size_t>(j)] = value + Interval(-e0, e0);
      for (int k = 0; k < n; ++k) {
        const double ek = RoundingBound(e, box_mag, Monomial{1} << k, k);
        if (ek > 0) jac[static_cast<size_t>(j * n + k)] += Interval(-ek, ek);
      }
    }
    Eigen::MatrixXd middle(m, n);
    for (int j = 0; j < m; ++j) {
      for (int k = 0; k < n; ++k) middle(j, k) = jac[static_cast<size_t>(j * n + k)].mid();
    }
    if (!middle.allFinite()) return outcome;
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(middle);
    if (cod.rank() < n) return outcome;
    const Eigen::MatrixXd y = cod.pseudoInverse();
    if (!y.allFinite()) return outcome;
    double old_width = 0.0, new_width = 0.0;
    bool narrower = false;
    Box next = *box;
    for (int i = 0; i < n; ++i) {
      Interval k(centre[i]);
      for (int q = 0; q < m; ++q) k -= Interval(y(i, q)) * f[static_cast<size_t>(q)];
      for (int c = 0; c < n; ++c) {
        Interval a(i == c ? 1.0 : 0.0);
        for (int q = 0; q < m; ++q) a -= Interval(y(i, q)) * jac[static_cast<size_t>(q * n + c)];
        k += a * (Interval(box->lo[c], box->hi[c]) - Interval(centre[c]));
      }
      next.lo[i] = std::max(box->lo[i], k.lo());
      next.hi[i] = std::min(box->hi[i], k.hi());
      if (!(next.lo[i] <= next.hi[i])) return Contraction::kEmpty;
      narrower = narrower || next.lo[i] > box->lo[i] || next.hi[i] < box->hi[i];
      old_width = std::max(old_width, box->hi[i] - box->lo[i]);
      new_width = std::max(new_width, next.hi[i] - next.lo[i]);
    }
    if (!narrower) return outcome;
    *box = std::move(next);
    outcome = Contraction::kNarrowed;
    if (new_width > 0.5 * old_width) return outcome;
  }
  return outcome;
}

}  // namespace constraint
