#include "constraint/system/loop_closure.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/algebra/interval.h"

namespace constraint {
namespace {

using LongQuaternion = Quaternion<long double>;
using LongDualQuaternion = DualQuaternion<long double>;

// Many constants merged into one factor (AppendConstant) must still hold the exact
// product of the exact constants: cos and sin of the given angles, computed here in
// long double, and the translations as given. Without the radii the merged product is
// a point tens of ulps from the exact one, beyond the widening of one interval product.
TEST(LoopClosureTest, MergedConstantsEncloseTheExactProduct) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), length(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<LoopFactor> factors;
    LongDualQuaternion exact{LongQuaternion{1, 0, 0, 0}, LongQuaternion{0, 0, 0, 0}};
    for (int k = 0; k < 24; ++k) {
      const double theta = angle(rng);
      const long double h = static_cast<long double>(theta) / 2;
      if (k % 3 == 2) {
        const double a = length(rng);
        AppendConstant(&factors, ConstantTranslation(a, 0, 0));
        exact = exact * LongDualQuaternion{LongQuaternion{1, 0, 0, 0},
                                           LongQuaternion{0, static_cast<long double>(a) / 2, 0, 0}};
      } else if (k % 3 == 1) {
        const DualQuaternion<double> g = ConstantRotationX(theta);
        AppendConstant(&factors, g, RoundingRadius(g, 2));
        exact = exact * LongDualQuaternion{LongQuaternion{std::cos(h), std::sin(h), 0, 0}, {}};
      } else {
        const DualQuaternion<double> g = ConstantRotationZ(theta);
        AppendConstant(&factors, g, RoundingRadius(g, 2));
        exact = exact * LongDualQuaternion{LongQuaternion{std::cos(h), 0, 0, std::sin(h)}, {}};
      }
    }
    ASSERT_EQ(factors.size(), 1u);  // one merged constant
    const LoopClosure loop(factors);
    const std::vector<Interval> none;
    const DualQuaternion<Interval> enclosure = loop.Evaluate<Interval>(none, 0);
    for (int c = 0; c < 8; ++c) {
      const long double e = exact.component(c);
      const long double slack = 1e-18L * (1 + std::abs(e));  // the long double product's own error
      EXPECT_LE(static_cast<long double>(enclosure.component(c).lo()), e + slack)
          << "trial " << trial << " component " << c;
      EXPECT_GE(static_cast<long double>(enclosure.component(c).hi()), e - slack)
          << "trial " << trial << " component " << c;
      // Interval products widen a little with each merge (wrapping); a loop merges
      // a handful, this one 24.
      EXPECT_LT(enclosure.component(c).radius(), 1e-11);
    }
  }
}

// The radius of a computed constant covers `ulps` units in the last place of each
// component, and an exact zero stays exact.
TEST(LoopClosureTest, RoundingRadiusIsInUnitsInTheLastPlace) {
  const DualQuaternion<double> g{{1.0, 0.0, -0.5, 3.0}, {0.0, 0.0, 0.0, 1e-300}};
  const DualQuaternion<double> r = RoundingRadius(g, 2);
  EXPECT_EQ(r.component(0), 2 * (std::nextafter(1.0, 2.0) - 1.0));
  EXPECT_EQ(r.component(1), 0.0);
  EXPECT_EQ(r.component(2), 2 * (std::nextafter(0.5, 1.0) - 0.5));
  EXPECT_GT(r.component(7), 0.0);
}

}  // namespace
}  // namespace constraint
