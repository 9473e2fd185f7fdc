#include "constraint/algebra/rotation_triple.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace constraint {
namespace {

using Q = Quaternion<Interval>;

Q Point(double w, double x, double y, double z) { return {Interval(w), Interval(x), Interval(y), Interval(z)}; }

Q TurnZ(double theta) { return Point(std::cos(theta / 2), 0, 0, std::sin(theta / 2)); }
Q TurnX(double alpha) { return Point(std::cos(alpha / 2), std::sin(alpha / 2), 0, 0); }

Q Widened(const Q& q, double e) {
  const Interval w(-e, e);
  return {q.w + w, q.x + w, q.y + w, q.z + w};
}

Q RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  double q[4], norm = 0;
  for (double& c : q) c = n(rng), norm += c * c;
  norm = std::sqrt(norm);
  return Point(q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm);
}

bool Meets(Interval a, double x, double tolerance) { return a.lo() - tolerance <= x && x <= a.hi() + tolerance; }

bool Holds(const AngleEnclosure& e, double theta) {
  // θ's own cosine and sine are within an ulp of these; the enclosure is wider.
  return e.free || (Meets(e.cos, std::cos(theta), 1e-15) && Meets(e.sin, std::sin(theta), 1e-15));
}

bool OneRootHolds(const std::vector<std::array<AngleEnclosure, 3>>& roots, double a, double b, double c) {
  for (const auto& root : roots) {
    if (Holds(root[0], a) && Holds(root[1], b) && Holds(root[2], c)) return true;
  }
  return false;
}

// A root is checked independently of the closed form: its middle angles, composed in
// quaternions of doubles, must give the target back.
double Mid(Interval x) { return x.mid(); }

double MidAngle(const AngleEnclosure& e) { return std::atan2(Mid(e.sin), Mid(e.cos)); }

TEST(RotationTripleTest, EveryPlantedTripleIsEnclosedByOneRoot) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  int two_roots = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Q k1 = RandomRotation(rng), k2 = RandomRotation(rng);
    const double a = angle(rng), b = angle(rng), c = angle(rng);
    const double width = trial % 2 ? 0.0 : 1e-9;  // a phase-1 box's spread, or a point
    const Q h = Widened(TurnZ(a) * k1 * TurnZ(b) * k2 * TurnZ(c), width);
    const auto roots = EncloseRotationTriple(k1, k2, h);
    ASSERT_TRUE(roots.has_value()) << trial;
    ASSERT_LE(roots->size(), 2u);
    two_roots += roots->size() == 2;
    EXPECT_TRUE(OneRootHolds(*roots, a, b, c)) << "trial " << trial << ": a " << a << " b " << b << " c " << c;
    // Every root is a solution: its middle values turn k1, k2 into h (up to sign).
    for (const auto& root : *roots) {
      if (root[0].free || root[2].free) continue;
      const double ra = MidAngle(root[0]), rb = MidAngle(root[1]), rc = MidAngle(root[2]);
      const Q back = TurnZ(ra) * k1 * TurnZ(rb) * k2 * TurnZ(rc);
      const double dot = Mid(back.w) * Mid(h.w) + Mid(back.x) * Mid(h.x) + Mid(back.y) * Mid(h.y) +
                         Mid(back.z) * Mid(h.z);
      EXPECT_NEAR(std::abs(dot), 1.0, 1e-6) << trial;
    }
  }
  EXPECT_GT(two_roots, 1900);  // two wrist solutions, except near the singular ones
}

TEST(RotationTripleTest, AWideTargetStillHoldsItsTriple) {
  // Constants known within 1e-6 and a target spread over 1e-4: the enclosures widen
  // but never lose the triple.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int trial = 0; trial < 500; ++trial) {
    const Q k1 = RandomRotation(rng), k2 = RandomRotation(rng);
    const double a = angle(rng), b = angle(rng), c = angle(rng);
    const Q h = Widened(TurnZ(a) * k1 * TurnZ(b) * k2 * TurnZ(c), 1e-4);
    const auto roots = EncloseRotationTriple(Widened(k1, 1e-6), Widened(k2, 1e-6), h);
    if (!roots) continue;  // allowed: h may then be too wide to bound anything
    EXPECT_TRUE(OneRootHolds(*roots, a, b, c)) << trial;
  }
}

TEST(RotationTripleTest, ASingularWristFreesItsOuterAngles) {
  // Twists of ±90°: with b = 0 the outer axes line up, and only a + c is fixed.
  const Q k1 = TurnX(M_PI / 2), k2 = TurnX(-M_PI / 2);
  const Q h = TurnZ(0.3) * k1 * TurnZ(0.0) * k2 * TurnZ(0.4);
  const auto roots = EncloseRotationTriple(k1, k2, h);
  ASSERT_TRUE(roots.has_value());
  ASSERT_EQ(roots->size(), 1u);  // the two roots of b meet at 0
  EXPECT_TRUE(Holds((*roots)[0][1], 0.0));
  EXPECT_TRUE((*roots)[0][0].free);
  EXPECT_TRUE((*roots)[0][2].free);
}

TEST(RotationTripleTest, AnUnreachableTiltHasNoRoot) {
  // Twists of 0.3 rad each: a's and c's axes stay within 0.6 rad of each other, so a
  // target that tilts c's axis by 1.5 rad from a's has no triple.
  const Q k = TurnX(0.3);
  const auto roots = EncloseRotationTriple(k, k, TurnX(1.5));
  ASSERT_TRUE(roots.has_value());
  EXPECT_TRUE(roots->empty());
}

TEST(RotationTripleTest, AMiddleAxisParallelToAnOuterOneHasNoClosedForm) {
  std::mt19937 rng(3);
  const Q k = RandomRotation(rng);
  EXPECT_FALSE(EncloseRotationTriple(TurnZ(0.7), k, k).has_value());
  EXPECT_FALSE(EncloseRotationTriple(k, Point(0, 1, 0, 0) * TurnZ(0.2), k).has_value());  // z to −z
  EXPECT_FALSE(EncloseRotationTriple(k, k, Point(0, 0, 0, 0)).has_value());
}

using D = DualQuaternion<Interval>;

// A rigid motion: rotation q, then translation (x, y, z): q + ε ½ p q.
D Motion(const Q& q, double x, double y, double z) {
  const Q p{Interval(0.0), Interval(x), Interval(y), Interval(z)};
  const Q half{Interval(0.5), Interval(0.0), Interval(0.0), Interval(0.0)};
  return {q, half * p * q};
}

D Turn(double theta) { return {TurnZ(theta), Q{}}; }

D WidenedMotion(const D& g, double e) { return {Widened(g.real, e), Widened(g.dual, e)}; }

TEST(RotationTripleTest, EveryPlantedPlanarTripleIsEnclosedByOneRoot) {
  // Three parallel axes: links turning about z by a constant, with lengths across the
  // axes and offsets along them; the target is the chain's motion (within 1e-9, or not).
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), length(-2, 2);
  int two_roots = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const D k1 = Motion(TurnZ(angle(rng)), length(rng), length(rng), length(rng));
    const D k2 = Motion(TurnZ(angle(rng)), length(rng), length(rng), length(rng));
    const double a = angle(rng), b = angle(rng), c = angle(rng);
    const D h = WidenedMotion(Turn(a) * k1 * Turn(b) * k2 * Turn(c), trial % 2 ? 0.0 : 1e-9);
    const auto roots = EncloseParallelTriple(k1, k2, h);
    ASSERT_TRUE(roots.has_value()) << trial;
    ASSERT_LE(roots->size(), 2u);
    two_roots += roots->size() == 2;
    EXPECT_TRUE(OneRootHolds(*roots, a, b, c)) << "trial " << trial << ": a " << a << " b " << b << " c " << c;
    for (const auto& root : *roots) {  // every root is a solution: it closes the chain
      if (root[0].free || root[2].free) continue;
      const double ra = MidAngle(root[0]), rb = MidAngle(root[1]), rc = MidAngle(root[2]);
      const D back = Turn(ra) * k1 * Turn(rb) * k2 * Turn(rc);
      double dot = 0;  // the same motion is ±back
      for (int i = 0; i < 4; ++i) dot += Mid(back.component(i)) * Mid(h.component(i));
      const double sign = dot < 0 ? -1.0 : 1.0;
      for (int i = 0; i < 8; ++i) EXPECT_NEAR(sign * Mid(back.component(i)), Mid(h.component(i)), 1e-5) << trial;
    }
  }
  EXPECT_GT(two_roots, 1900);  // elbow up and down, except near the stretched ones
}

TEST(RotationTripleTest, APlanarTripleNeedsExactlyParallelAxesAndLengths) {
  const D k = Motion(TurnZ(0.4), 1.0, 0.5, 0.2);
  const D h = Turn(0.1) * k * Turn(0.2) * k * Turn(0.3);
  EXPECT_TRUE(EncloseParallelTriple(k, k, h).has_value());
  const D tilted = Motion(TurnX(1e-9) * TurnZ(0.4), 1.0, 0.5, 0.2);  // not about z exactly
  EXPECT_FALSE(EncloseParallelTriple(tilted, k, h).has_value());
  const D along = Motion(TurnZ(0.4), 0.0, 0.0, 0.7);  // no length across the axes
  EXPECT_FALSE(EncloseParallelTriple(along, k, Turn(0.1) * along * Turn(0.2) * k * Turn(0.3)).has_value());
  // Out of reach: links of lengths 1 and 1 cannot put c's axis 3 away from a's.
  const D unit = Motion(TurnZ(0.0), 1.0, 0.0, 0.0);
  const auto none = EncloseParallelTriple(unit, unit, Motion(TurnZ(0.5), 3.0, 0.0, 0.0));
  ASSERT_TRUE(none.has_value());
  EXPECT_TRUE(none->empty());
}

}  // namespace
}  // namespace constraint
