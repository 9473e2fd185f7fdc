#include "constraint/algebra/interval.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

namespace constraint {
namespace {

TEST(IntervalTest, SumOfTenthsEnclosesExactValue) {
  // 0.1 is not representable; ten additions in double miss 1 but the enclosure must not.
  Interval sum(0.0);
  for (int i = 0; i < 10; ++i) sum += Interval(0.1);
  EXPECT_LE(sum.lo(), 10 * 0.1000000000000000055511151231257827);
  EXPECT_GE(sum.hi(), 1.0);
  EXPECT_LT(sum.hi() - sum.lo(), 1e-14);
}

TEST(IntervalTest, ProductTakesAllSignCombinations) {
  const Interval p = Interval(-2, 3) * Interval(-5, 1);
  EXPECT_LE(p.lo(), -15);
  EXPECT_GE(p.hi(), 10);
  EXPECT_GT(p.lo(), -15.000001);
}

TEST(IntervalTest, ExactZeroAnnihilates) {
  const Interval p = Interval(0.0) * Interval(-1e300, 1e300);
  EXPECT_EQ(p.lo(), 0.0);
  EXPECT_EQ(p.hi(), 0.0);
}

TEST(IntervalTest, ProductOfEverySignPatternHoldsEveryProduct) {
  // Random ends of each sign; the product must hold all four end products (computed in
  // long double, exact for doubles' products) and be no wider than a few ulps beyond.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 20000; ++trial) {
    double a0 = u(rng), a1 = u(rng), b0 = u(rng), b1 = u(rng);
    if (trial % 4 == 1) a0 = 0.0;  // an end at zero
    if (trial % 8 == 3) b1 = 0.0;
    const Interval a(std::min(a0, a1), std::max(a0, a1)), b(std::min(b0, b1), std::max(b0, b1));
    const long double p[4] = {static_cast<long double>(a.lo()) * b.lo(), static_cast<long double>(a.lo()) * b.hi(),
                              static_cast<long double>(a.hi()) * b.lo(), static_cast<long double>(a.hi()) * b.hi()};
    const long double lo = std::min({p[0], p[1], p[2], p[3]}), hi = std::max({p[0], p[1], p[2], p[3]});
    const Interval c = a * b;
    ASSERT_LE(static_cast<long double>(c.lo()), lo) << trial;
    ASSERT_GE(static_cast<long double>(c.hi()), hi) << trial;
    EXPECT_LT(static_cast<long double>(c.hi()) - static_cast<long double>(c.lo()) - (hi - lo),
              1e-14L * (1 + std::abs(hi) + std::abs(lo)));
  }
}

TEST(IntervalTest, SqrtEnclosesTheRootsOfTheNonnegativePart) {
  const Interval r = Sqrt(Interval(2.0, 9.0));
  EXPECT_LT(r.lo(), 1.4142135623730951);  // √2 rounds up to this double
  EXPECT_GE(r.hi(), 3.0);
  EXPECT_LT(r.hi() - r.lo(), 1.6);
  const Interval clipped = Sqrt(Interval(-1.0, 4.0));  // only [0, 4] has roots
  EXPECT_EQ(clipped.lo(), 0.0);
  EXPECT_GE(clipped.hi(), 2.0);
}

}  // namespace
}  // namespace constraint
