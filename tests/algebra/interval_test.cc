#include "constraint/algebra/interval.h"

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
