#include "constraint/search/coupling_contractor.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace constraint {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

AngleChart ChartOf(Monomial far_charts, int v) {
  return ((far_charts >> v) & 1) ? AngleChart::kFar : AngleChart::kNear;
}

double Shift(double x, int ulps, double towards) {
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, towards);
  return x;
}

// The joint values scale × [lo, hi] of a length's search coordinates.
Interval LengthEnclosure(double lo, double hi, double scale) {
  return {(Interval(lo) * Interval(scale)).lo(), (Interval(hi) * Interval(scale)).hi()};
}

}  // namespace

CouplingContractor::CouplingContractor(const EquationSystem& system, int coupling,
                                       CouplingContractorOptions options)
    : options_(options) {
  if (coupling < 0 || coupling >= static_cast<int>(system.couplings().size())) {
    throw std::invalid_argument("CouplingContractor: no coupling " + std::to_string(coupling));
  }
  equation_ = system.couplings()[static_cast<size_t>(coupling)];
  if (equation_.a >= 0) mask_ |= Monomial{1} << equation_.a;
  if (equation_.b >= 0) {
    mask_ |= Monomial{1} << equation_.b;
    scale_b_ = system.variables()[static_cast<size_t>(equation_.b)].scale;
  }
}

bool CouplingContractor::ContractBounds(double* lo, double* hi, Monomial far_charts) const {
  const CouplingEquation& e = equation_;
  const int inward = options_.inward_ulps;
  std::vector<TurnPiece> a_pieces;
  if (e.a >= 0) {
    a_pieces = WithinTurn(ChartAngleEnclosure(ChartOf(far_charts, e.a), lo[e.a], hi[e.a]),
                          e.a_turn_start);
    if (a_pieces.empty()) return true;  // cannot happen (every angle has a turn); no claim
  } else {
    a_pieces.push_back({Interval(e.a_value), 0});
  }
  auto b_values = [&] {
    if (e.b < 0) return Interval(e.b_value);
    if (e.b_is_angle) return ChartAngleEnclosure(ChartOf(far_charts, e.b), lo[e.b], hi[e.b]);
    return LengthEnclosure(lo[e.b], hi[e.b], scale_b_);
  };
  const Interval ratio(e.ratio), offset(e.offset);
  if (e.b >= 0) {  // b from a: q_b ∈ ratio · q_a + offset (+ turns)
    const Interval target_b = b_values();
    double h_lo = kInf, h_hi = -kInf;
    for (const TurnPiece& p : a_pieces) {
      const Interval image = ratio * p.values + offset;
      Interval hull;
      if (e.b_is_angle) {
        if (!PeriodicHull(image, TwoPiInterval(), target_b, &hull)) continue;
      } else {
        const double l = std::max(image.lo(), target_b.lo()), h = std::min(image.hi(), target_b.hi());
        if (l > h) continue;
        hull = Interval(l, h);
      }
      h_lo = std::min(h_lo, hull.lo());
      h_hi = std::max(h_hi, hull.hi());
    }
    if (h_lo > h_hi) return false;
    if (e.b_is_angle) {
      if (!NarrowChartToAngles(ChartOf(far_charts, e.b), Interval(h_lo, h_hi), &lo[e.b], &hi[e.b], inward)) {
        return false;
      }
    } else {
      const double l = Shift((Interval(h_lo) / Interval(scale_b_)).lo(), inward, kInf);
      const double h = Shift((Interval(h_hi) / Interval(scale_b_)).hi(), inward, -kInf);
      lo[e.b] = std::max(lo[e.b], l);
      hi[e.b] = std::min(hi[e.b], h);
      if (!(lo[e.b] <= hi[e.b])) return false;
    }
  }
  if (e.a >= 0) {  // a from b: q_a ∈ (q_b − offset) / ratio (+ turns of b / |ratio|)
    const Interval qb = b_values();
    const Interval pre = (qb - offset) / ratio;
    const Interval period = TwoPiInterval() / Interval(std::abs(e.ratio));
    double h_lo = kInf, h_hi = -kInf;
    for (const TurnPiece& p : a_pieces) {
      Interval hull;
      if (e.b_is_angle) {
        if (!PeriodicHull(pre, period, p.values, &hull)) continue;
      } else {
        const double l = std::max(pre.lo(), p.values.lo()), h = std::min(pre.hi(), p.values.hi());
        if (l > h) continue;
        hull = Interval(l, h);
      }
      // Back from the turn to the chart's unwrapped angles.
      const Interval unwrapped = hull - Interval(static_cast<double>(p.turns)) * TwoPiInterval();
      h_lo = std::min(h_lo, unwrapped.lo());
      h_hi = std::max(h_hi, unwrapped.hi());
    }
    if (h_lo > h_hi) return false;
    if (!NarrowChartToAngles(ChartOf(far_charts, e.a), Interval(h_lo, h_hi), &lo[e.a], &hi[e.a], inward)) {
      return false;
    }
  }
  return true;
}

PruneOutcome CouplingContractor::DoContract(BoxView box, Monomial /*changed*/) const {
  return ContractBounds(box.lo(), box.hi(), box.far_charts()) ? PruneOutcome::kReduced
                                                              : PruneOutcome::kEmpty;
}

std::vector<std::unique_ptr<Contractor>> CouplingContractors(const EquationSystem& system,
                                                             CouplingContractorOptions options) {
  std::vector<std::unique_ptr<Contractor>> contractors;
  for (size_t c = 0; c < system.couplings().size(); ++c) {
    contractors.push_back(std::make_unique<CouplingContractor>(system, static_cast<int>(c), options));
  }
  return contractors;
}

}  // namespace constraint
