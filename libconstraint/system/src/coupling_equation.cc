#include "constraint/system/coupling_equation.h"

#include <cmath>
#include <limits>

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

double Down(double x, int ulps) {
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, -kInf);
  return x;
}
double Up(double x, int ulps) {
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, kInf);
  return x;
}

Interval PiInterval() { return {Down(kPi, 1), Up(kPi, 1)}; }

bool IsFar(Monomial far_charts, int v) { return (far_charts >> v) & 1; }

}  // namespace

Interval TwoPiInterval() { return {Down(2 * kPi, 1), Up(2 * kPi, 1)}; }

Interval ChartAngleEnclosure(AngleChart chart, double t_lo, double t_hi) {
  // atan is monotone: the ends of [t_lo, t_hi] give the ends of its image. glibc's atan
  // is within one ulp; two ulps outward cover it, and doubling is exact.
  const Interval half(Down(std::atan(t_lo), 2), Up(std::atan(t_hi), 2));
  const Interval twice = Interval(2.0) * half;
  return chart == AngleChart::kFar ? twice + PiInterval() : twice;
}

bool NarrowChartToAngles(AngleChart chart, Interval theta, double* t_lo, double* t_hi,
                         int inward_ulps) {
  const Interval phi = chart == AngleChart::kFar ? theta - PiInterval() : theta;
  // tan(φ/2) is increasing on φ ∈ (−π, π), so a bound of φ there bounds t (one beyond
  // the chart's [−π/2, π/2] leaves the old bound); near ±π it bounds nothing.
  double lo = *t_lo, hi = *t_hi;
  if (phi.lo() > -kPi + 0.5) lo = std::max(lo, Up(Down(std::tan(0.5 * phi.lo()), 2), inward_ulps));
  if (phi.hi() < kPi - 0.5) hi = std::min(hi, Down(Up(std::tan(0.5 * phi.hi()), 2), inward_ulps));
  if (!(lo <= hi)) return false;
  *t_lo = lo;
  *t_hi = hi;
  return true;
}

bool PeriodicHull(Interval x, Interval period, Interval target, Interval* hull) {
  if (x.hi() - x.lo() >= period.lo()) {
    *hull = target;
    return true;
  }
  // k from about (target.lo − x.hi)/period to (target.hi − x.lo)/period, one more each
  // way for the rounding of the estimate (a k too many only adds an empty intersection).
  const double k_lo = std::floor((target.lo() - x.hi()) / period.hi()) - 1;
  const double k_hi = std::ceil((target.hi() - x.lo()) / period.lo()) + 1;
  if (!(k_hi - k_lo <= 4096)) {
    *hull = target;
    return true;
  }
  bool any = false;
  double lo = kInf, hi = -kInf;
  for (double k = k_lo; k <= k_hi; ++k) {
    const Interval shifted = x + Interval(k) * period;
    const double l = std::max(shifted.lo(), target.lo()), h = std::min(shifted.hi(), target.hi());
    if (l > h) continue;
    any = true;
    lo = std::min(lo, l);
    hi = std::max(hi, h);
  }
  if (any) *hull = Interval(lo, hi);
  return any;
}

std::vector<TurnPiece> WithinTurn(Interval q, double turn_start) {
  std::vector<TurnPiece> pieces;
  const Interval start(turn_start);
  const Interval end = start + TwoPiInterval();
  const Interval two_pi = TwoPiInterval();
  const double k_lo = std::floor((turn_start - q.hi()) / two_pi.hi()) - 1;
  const double k_hi = std::ceil((end.hi() - q.lo()) / two_pi.lo()) + 1;
  for (double k = k_lo; k <= k_hi && k - k_lo < 16; ++k) {
    const Interval shifted = q + Interval(k) * two_pi;
    const double l = std::max(shifted.lo(), start.lo()), h = std::min(shifted.hi(), end.hi());
    if (l > h) continue;
    pieces.push_back({Interval(l, h), static_cast<int>(k)});
  }
  return pieces;
}

double CouplingResidualAt(const CouplingEquation& e, const std::vector<Variable>& variables,
                          Monomial far_charts, std::span<const double> x, double* d_a,
                          double* d_b) {
  constexpr double kTurn = 2 * kPi;
  double qa = e.a_value, qb = e.b_value, da = 0.0, db = 0.0;
  if (e.a >= 0) {
    const double t = x[static_cast<size_t>(e.a)];
    qa = UnwrappedAngleFromChart(IsFar(far_charts, e.a) ? AngleChart::kFar : AngleChart::kNear, t);
    qa -= kTurn * std::floor((qa - e.a_turn_start) / kTurn);
    da = -e.ratio * 2 / (1 + t * t);
  }
  if (e.b >= 0) {
    const double t = x[static_cast<size_t>(e.b)];
    if (e.b_is_angle) {
      qb = UnwrappedAngleFromChart(IsFar(far_charts, e.b) ? AngleChart::kFar : AngleChart::kNear, t);
      db = 2 / (1 + t * t);
    } else {
      qb = variables[static_cast<size_t>(e.b)].scale * t;
      db = variables[static_cast<size_t>(e.b)].scale;
    }
  }
  if (d_a) *d_a = da;
  if (d_b) *d_b = db;
  const double g = qb - e.ratio * qa - e.offset;
  return e.b_is_angle ? std::remainder(g, kTurn) : g;
}

}  // namespace constraint
