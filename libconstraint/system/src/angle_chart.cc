#include "constraint/system/angle_chart.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = std::numbers::pi / 2;

// t = tan(φ/2) for φ ∈ [-π/2, π/2], rounded away from the interior by one ulp
// (std::tan is faithful, not exact) and exact at the chart ends ±1.
double ChartLower(double phi) {
  if (phi <= -kHalfPi) return -1.0;
  return std::max(-1.0, std::nextafter(std::tan(phi / 2), -2.0));
}
double ChartUpper(double phi) {
  if (phi >= kHalfPi) return 1.0;
  return std::min(1.0, std::nextafter(std::tan(phi / 2), 2.0));
}

}  // namespace

double WrapAngle(double theta) {
  double w = std::remainder(theta, 2 * kPi);  // in [-π, π]
  if (w <= -kPi) w += 2 * kPi;
  return w;
}

double UnwrappedAngleFromChart(AngleChart chart, double t) {
  return 2 * std::atan(t) + (chart == AngleChart::kFar ? kPi : 0.0);
}

double AngleFromChart(AngleChart chart, double t) {
  return WrapAngle(UnwrappedAngleFromChart(chart, t));
}

std::vector<ChartPiece> ChartPieces(const Range& range) {
  std::vector<ChartPiece> pieces;
  const bool degenerate = range.lo == range.hi;
  if (range.width() >= 2 * kPi) {
    pieces.push_back({AngleChart::kNear, -1.0, 1.0});
    pieces.push_back({AngleChart::kFar, -1.0, 1.0});
    return pieces;
  }
  // A slack of a few ulps keeps angles on the edge of the range inside the cover; it
  // also covers the rounding of the reduction below, whose error grows with |lo|.
  const double slack = 8 * std::numeric_limits<double>::epsilon() * (1 + std::abs(range.lo) +
                                                                    std::abs(range.hi));
  if (!(slack < 0.5)) {  // the range's ends are too large to place within a turn
    pieces.push_back({AngleChart::kNear, -1.0, 1.0});
    pieces.push_back({AngleChart::kFar, -1.0, 1.0});
    return pieces;
  }
  // The range modulo one turn: lo in about [-π, π], hi < lo + 2π.
  const double turns = std::round(range.lo / (2 * kPi));
  const double lo_reduced = range.lo - 2 * kPi * turns;
  const double hi_reduced = range.hi - 2 * kPi * turns;
  for (AngleChart chart : {AngleChart::kNear, AngleChart::kFar}) {
    const double shift = chart == AngleChart::kFar ? kPi : 0.0;
    std::vector<std::pair<double, double>> spans;  // φ spans within [-π/2, π/2]
    for (int k = -2; k <= 2; ++k) {
      const double lo = std::max(-kHalfPi, lo_reduced - slack + 2 * kPi * k - shift);
      const double hi = std::min(kHalfPi, hi_reduced + slack + 2 * kPi * k - shift);
      if (lo > hi) continue;
      if (!degenerate && hi - lo <= 2 * slack) continue;  // only touches the chart edge
      spans.emplace_back(lo, hi);
    }
    std::sort(spans.begin(), spans.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& s : spans) {
      if (!merged.empty() && s.first <= merged.back().second) {
        merged.back().second = std::max(merged.back().second, s.second);
      } else {
        merged.push_back(s);
      }
    }
    for (const auto& [lo, hi] : merged) pieces.push_back({chart, ChartLower(lo), ChartUpper(hi)});
    if (degenerate && !pieces.empty()) break;  // one chart suffices for a point
  }
  return pieces;
}

}  // namespace constraint
