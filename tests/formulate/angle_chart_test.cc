#include "constraint/system/angle_chart.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;

bool Covered(const std::vector<ChartPiece>& pieces, double theta) {
  for (const ChartPiece& p : pieces) {
    const double shift = p.chart == AngleChart::kFar ? kPi : 0.0;
    const double phi = WrapAngle(theta - shift);
    if (std::abs(phi) > kPi / 2) continue;
    const double t = std::tan(phi / 2);
    if (t >= p.t_lo && t <= p.t_hi) return true;
  }
  return false;
}

TEST(AngleChartTest, FullCircleIsTwoUnitCharts) {
  const auto pieces = ChartPieces({-kPi, kPi});
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].t_lo, -1.0);
  EXPECT_EQ(pieces[1].t_hi, 1.0);
  for (double theta : {-kPi, -kPi / 2, 0.0, kPi / 2, kPi, 3.0}) EXPECT_TRUE(Covered(pieces, theta));
}

TEST(AngleChartTest, RangesAreCoveredAndCutTheDomain) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-4, 4), w(0, 6);
  for (int trial = 0; trial < 200; ++trial) {
    const double lo = u(rng);
    const Range range{lo, lo + w(rng)};
    const auto pieces = ChartPieces(range);
    for (int s = 0; s <= 50; ++s) {
      const double theta = range.lo + range.width() * s / 50;
      EXPECT_TRUE(Covered(pieces, theta)) << range.lo << " " << range.hi << " " << theta;
    }
    // A point well outside the range is not covered.
    if (range.width() < 5.5) {
      const double outside = range.hi + (2 * kPi - range.width()) / 2;
      EXPECT_FALSE(Covered(pieces, outside)) << range.lo << " " << range.hi;
    }
  }
}

TEST(AngleChartTest, ChartAnglesRoundTrip) {
  EXPECT_NEAR(AngleFromChart(AngleChart::kNear, std::tan(0.4)), 0.8, 1e-15);
  EXPECT_NEAR(AngleFromChart(AngleChart::kFar, 0.0), kPi, 1e-15);
  EXPECT_NEAR(AngleFromChart(AngleChart::kFar, std::tan(0.6)), 1.2 + kPi - 2 * kPi, 1e-14);
  EXPECT_NEAR(UnwrappedAngleFromChart(AngleChart::kFar, 0.5), 2 * std::atan(0.5) + kPi, 1e-15);
}

}  // namespace
}  // namespace constraint
