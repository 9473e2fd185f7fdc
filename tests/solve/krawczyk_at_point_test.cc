// Krawczyk's test around one point (KrawczykAtPoint): it proves a root only in boxes
// that hold one, its image holds that root, and it refuses what it cannot test.
#include "constraint/search/krawczyk.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "constraint/formulate/dh_closure.h"
#include "constraint/search/newton.h"
#include "test_support.h"

namespace constraint {
namespace {

using testing::TwistedChain;

// The chart coordinates t = tan(q/2) of joint values q, each moved by `offset`.
std::vector<double> Chart(const std::vector<double>& q, double offset = 0.0) {
  std::vector<double> t;
  for (double v : q) t.push_back(std::tan(v / 2) + offset);
  return t;
}

Box Around(const std::vector<double>& x, double radius) {
  Box box;
  for (double v : x) {
    box.lo.push_back(v - radius);
    box.hi.push_back(v + radius);
  }
  return box;
}

struct Posed {
  EquationSystem system;
  std::vector<double> root;  // Newton's limit from the posing configuration
};

Posed PosedArm(const std::vector<double>& q) {
  DhChain chain = TwistedChain();
  chain.target = ForwardKinematics(chain, q);
  EquationSystem system = BuildDhSystem(chain);
  std::vector<MultiAffinePolynomial> eqs;
  for (int j : system.primary_equations()) eqs.push_back(system.ChartPolynomial(j, 0));
  const NewtonResult newton = NewtonSolve(eqs, Chart(q));
  EXPECT_TRUE(newton.converged);
  return {std::move(system), newton.x};
}

// From a point 10⁻⁸ off the root, boxes of radius 10⁻⁶ to 10⁻⁴ around it are proven,
// and K(box) holds the root (which the posing configuration gives independently).
TEST(KrawczykAtPointTest, ProvesTheRootInBoxesAroundIt) {
  const std::vector<double> q = {0.3, -0.8, 1.2, 0.5, -0.4, 0.9};
  const Posed arm = PosedArm(q);
  const std::optional<KrawczykAtPoint> at = KrawczykAtPoint::At(arm.system, 0, Chart(q, 1e-8));
  ASSERT_TRUE(at.has_value());
  for (double radius : {1e-6, 1e-5, 1e-4}) {
    Box image;
    ASSERT_TRUE(at->Holds(Around(at->x(), radius), &image)) << radius;
    const std::vector<double> exact = Chart(q);
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(image.lo[i], exact[i] + 1e-15) << radius;
      EXPECT_GE(image.hi[i], exact[i] - 1e-15) << radius;
      EXPECT_LE(image.lo[i], arm.root[i]);
      EXPECT_GE(image.hi[i], arm.root[i]);
    }
  }
  // The Newton point from there is the root to within rounding.
  const std::vector<double> next = at->NewtonPoint();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(next[i], arm.root[i], 1e-12);
}

// From 10⁻⁵ off, Newton's point misses the root by about 10⁻¹⁰, and only the widening of
// J over the box (the second derivatives) keeps the root inside K(box): a test that
// left it out would claim a box that misses the root.
TEST(KrawczykAtPointTest, ItsImageHoldsTheRootFromFartherOff) {
  const std::vector<double> q = {0.3, -0.8, 1.2, 0.5, -0.4, 0.9};
  const Posed arm = PosedArm(q);
  const std::vector<double> exact = Chart(q);
  const std::optional<KrawczykAtPoint> at = KrawczykAtPoint::At(arm.system, 0, Chart(q, 1e-5));
  ASSERT_TRUE(at.has_value());
  for (double radius : {1e-4, 3e-4}) {
    Box image;
    ASSERT_TRUE(at->Holds(Around(at->x(), radius), &image)) << radius;
    for (int i = 0; i < 6; ++i) {
      EXPECT_LE(image.lo[i], exact[i]) << radius;
      EXPECT_GE(image.hi[i], exact[i]) << radius;
    }
  }
}

// A box that holds no root is never proven, however small, with x at its centre or
// Newton's limit nearby: here boxes 10⁻⁶ and 10⁻⁴ wide around a point 10⁻³ from the
// posed root (an arm's other roots are far from it). And a box that holds the root but
// not x, or in other charts, is refused.
TEST(KrawczykAtPointTest, RefusesBoxesWithoutTheRoot) {
  const std::vector<double> q = {0.3, -0.8, 1.2, 0.5, -0.4, 0.9};
  const Posed arm = PosedArm(q);
  const std::optional<KrawczykAtPoint> off = KrawczykAtPoint::At(arm.system, 0, Chart(q, 1e-3));
  ASSERT_TRUE(off.has_value());
  for (double radius : {1e-6, 1e-4}) EXPECT_FALSE(off->Holds(Around(off->x(), radius))) << radius;
  const std::optional<KrawczykAtPoint> near = KrawczykAtPoint::At(arm.system, 0, Chart(q, 1e-8));
  ASSERT_TRUE(near.has_value());
  Box charts = Around(near->x(), 1e-5);
  charts.far_charts = 1;
  EXPECT_FALSE(near->Holds(charts));
}

TEST(KrawczykAtPointTest, NeedsASquareRegularSystem) {
  DhChain chain = TwistedChain();
  chain.links.pop_back();  // five joints, six equations
  const std::vector<double> five = {0.1, 0.2, 0.3, 0.4, 0.5};
  chain.target = ForwardKinematics(chain, five);
  EXPECT_FALSE(KrawczykAtPoint::At(BuildDhSystem(chain), 0, Chart(five)).has_value());
  // A wrist at its singularity (θ5 = 0 with the axes of θ4 and θ6 aligned): J(x) is
  // singular.
  DhChain wrist;
  wrist.links = {DhLink::Revolute(0.3, 0.8, -0.5), DhLink::Revolute(-0.2, -1.4, 0.7),
                 DhLink::Revolute(0.6, 2.1, 0.4), DhLink::Revolute(0.5, std::numbers::pi / 2, 0.0),
                 DhLink::Revolute(0.0, std::numbers::pi / 2, 0.0), DhLink::Revolute(-0.4, 0.9, 0.3)};
  const std::vector<double> singular = {0.7, -1.1, 0.4, 1.3, 0.0, -0.9};
  wrist.target = ForwardKinematics(wrist, singular);
  EXPECT_FALSE(KrawczykAtPoint::At(BuildDhSystem(wrist), 0, Chart(singular)).has_value());
}

}  // namespace
}  // namespace constraint
