#include "constraint/search/krawczyk.h"

#include <array>
#include <bit>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "constraint/algebra/interval.h"
#include "constraint/system/coupling_equation.h"
#include "fixed_size.h"
#include "rounding_bounds.h"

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

// J⁻¹ unless J is singular or nearly so (rcond below 10⁻¹⁵, or NaN); N is J's size, or
// Eigen::Dynamic (WithFixedSize). Column by column: solves on vectors, which Eigen
// unrolls at fixed sizes (lu.inverse() took its blocked kernels, a fifth of the test).
template <int N>
bool Invert(const KrawczykAtPoint::Matrix& j, KrawczykAtPoint::Matrix* inverse) {
  constexpr int kMax = N == Eigen::Dynamic ? 20 : N;
  using Fixed = Eigen::Matrix<double, N, N, 0, kMax, kMax>;
  using Column = Eigen::Matrix<double, N, 1, 0, kMax, 1>;
  const Eigen::PartialPivLU<Fixed> lu{Fixed(j)};
  if (!(lu.rcond() >= 1e-15)) return false;
  const Eigen::Index n = j.rows();
  inverse->resize(n, n);
  for (Eigen::Index c = 0; c < n; ++c) {
    Column unit = Column::Zero(n);
    unit(c) = 1.0;
    const Column column = lu.solve(unit);
    inverse->col(c) = column;
  }
  return true;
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

void KrawczykRows(int m, int n, const double* y, const double* f, const double* f_err, const double* jac,
                  const double* jac_rad, const double* radius, double* shift, double* reach) {
  const double gamma_m = rounding::Gamma(m + 2);
  const auto at = [n](int q, int c) { return static_cast<size_t>(q * n + c); };
  for (int i = 0; i < n; ++i) {
    const auto yiq = [&](int q) { return y[static_cast<size_t>(q * n + i)]; };
    // (Y f(x̃))_i and its radius.
    double yf = 0.0, yf_abs = 0.0, yf_rad = 0.0;
    for (int q = 0; q < m; ++q) {
      yf += yiq(q) * f[q];
      yf_abs += std::abs(yiq(q) * f[q]);
      yf_rad += std::abs(yiq(q)) * f_err[q];
    }
    // Σ_c |(I − Y J(X))_ic| r_c, with the product's own rounding.
    double spread = 0.0;
    for (int c = 0; c < n; ++c) {
      double mc = i == c ? 1.0 : 0.0, m_abs = mc, m_rad = 0.0;
      for (int q = 0; q < m; ++q) {
        const double yq = yiq(q);
        mc -= yq * jac[at(q, c)];
        m_abs += std::abs(yq * jac[at(q, c)]);
        m_rad += std::abs(yq) * jac_rad[at(q, c)];
      }
      spread += (std::abs(mc) + m_rad + gamma_m * m_abs) * radius[c];
    }
    shift[i] = yf;
    reach[i] = rounding::Above(yf_rad + gamma_m * yf_abs + rounding::Above(spread));
  }
}

std::optional<KrawczykAtPoint> KrawczykAtPoint::At(const EquationSystem& system, Monomial far_charts,
                                                   std::vector<double> x) {
  const int n = system.num_variables();
  const std::vector<int>& primary = system.primary_equations();
  if (!system.couplings().empty() || static_cast<int>(primary.size()) != n || n == 0 || n > 20 ||
      static_cast<int>(x.size()) != n) {
    return std::nullopt;
  }
  // An equation that is not one component of its loop (a combination left by variable
  // elimination) has no bounded evaluation here: nothing is proven on it.
  for (int j : primary) {
    if (system.equations()[static_cast<size_t>(j)].component < 0) return std::nullopt;
  }
  KrawczykAtPoint k;
  k.system_ = &system;
  k.far_charts_ = far_charts;
  k.x_ = std::move(x);
  const size_t loops = system.loops().size();
  k.loop_at_x_.resize(loops);
  k.gradient_.resize(loops);
  Matrix jacobian(n, n);
  for (int r = 0; r < n; ++r) {
    const Equation& eq = system.equations()[static_cast<size_t>(primary[r])];
    const size_t l = static_cast<size_t>(eq.loop);
    if (k.gradient_[l].empty()) {
      system.loops()[l].EvaluateGradientBounded(k.x_, far_charts, &k.loop_at_x_[l], &k.gradient_[l]);
    }
    for (int i = 0; i < n; ++i) jacobian(r, i) = k.gradient_[l][static_cast<size_t>(i)].value.component(eq.component);
  }
  const bool inverted =
      WithFixedSize(n, [&](auto size) { return Invert<decltype(size)::value>(jacobian, &k.precondition_); });
  if (!inverted || !k.precondition_.allFinite()) return std::nullopt;
  k.magnitude_ = k.precondition_.cwiseAbs();
  return k;
}

double KrawczykAtPoint::value(int r) const {
  const Equation& eq = system_->equations()[static_cast<size_t>(system_->primary_equations()[static_cast<size_t>(r)])];
  return loop_at_x_[static_cast<size_t>(eq.loop)].value.component(eq.component);
}

double KrawczykAtPoint::error(int r) const {
  const Equation& eq = system_->equations()[static_cast<size_t>(system_->primary_equations()[static_cast<size_t>(r)])];
  return loop_at_x_[static_cast<size_t>(eq.loop)].error.component(eq.component);
}

std::vector<double> KrawczykAtPoint::NewtonPoint() const {
  const int n = static_cast<int>(x_.size());
  std::vector<double> next = x_;
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < n; ++r) next[static_cast<size_t>(i)] -= precondition_(i, r) * value(r);
  }
  return next;
}

// F(x) and J(x) are the loops' bounded values and derivatives at x; elsewhere in the box
// a derivative differs from J(x) by at most Σ_j ρ_j |∂²F/∂x_i∂x_j| (F is affine in each
// variable, so a step along one axis at a time changes ∂F/∂x_i by the step times
// ∂²F/∂x_i∂x_j somewhere in the box), bounded by the factors' norms. K's rows, their
// roundings included, from KrawczykRows.
bool KrawczykAtPoint::Holds(const Box& box, Box* image) const {
  const EquationSystem& system = *system_;
  const std::vector<int>& primary = system.primary_equations();
  const int n = system.num_variables();
  const size_t un = static_cast<size_t>(n);
  if (box.size() != n || box.far_charts != far_charts_) return false;
  // ρ_j: the farther face of x_j, rounded up.
  std::array<double, 20> reach, value, error, shift, width;
  for (size_t j = 0; j < un; ++j) {
    reach[j] = std::max(x_[j] - box.lo[j], box.hi[j] - x_[j]) * (1 + 4 * kUnitRoundoff);
  }
  std::vector<std::vector<std::array<double, 2>>> curvature(system.loops().size());
  std::array<double, 400> derivative, spread;  // row major, n × n
  for (size_t r = 0; r < un; ++r) {
    const Equation& eq = system.equations()[static_cast<size_t>(primary[r])];
    const size_t l = static_cast<size_t>(eq.loop);
    if (curvature[l].empty()) curvature[l] = system.loops()[l].SecondDerivativeBounds(box.lo, box.hi, far_charts_);
    const size_t part = eq.component < 4 ? 0 : 1;
    value[r] = loop_at_x_[l].value.component(eq.component);
    error[r] = loop_at_x_[l].error.component(eq.component);
    for (size_t i = 0; i < un; ++i) {
      const LoopClosure::BoundedProduct& d = gradient_[l][i];
      // A sum of nonnegative terms: 10⁻¹² relative covers its n + 1 roundings.
      double s = d.error.component(eq.component);
      for (size_t j = 0; j < un; ++j) s += reach[j] * curvature[l][i * un + j][part];
      derivative[r * un + i] = d.value.component(eq.component);
      spread[r * un + i] = s * (1 + 1e-12);
    }
  }
  KrawczykRows(n, n, precondition_.data(), value.data(), error.data(), derivative.data(), spread.data(),
               reach.data(), shift.data(), width.data());
  if (image) {
    image->far_charts = box.far_charts;
    image->lo.resize(un);
    image->hi.resize(un);
  }
  for (size_t i = 0; i < un; ++i) {
    const Interval k = Interval(x_[i]) - Interval(shift[i]) + Interval(-width[i], width[i]);
    if (!(k.lo() > box.lo[i] && k.hi() < box.hi[i])) return false;  // NaN fails too
    if (image) image->lo[i] = k.lo(), image->hi[i] = k.hi();
  }
  return true;
}

}  // namespace constraint
