// Couplings through the CAD path (README, "Couplings"): gears, a rack and pinion, a screw
// and a four-bar whose coupling closes its freedom, solved part by part at a placement.
// Expected poses are plain 4×4 products of the coupling's own relation (tests/model/
// motion_matrices.h), and gear angles are read back from the 4×4 poses.
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../model/motion_matrices.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint {
namespace {

using testing::Mat4;
using testing::RotZ;
using testing::Trans;

constexpr double kPi = std::numbers::pi;

using testing::At;

double MaxDifference(const Mat4& a, const Mat4& b) { return (a - b).cwiseAbs().maxCoeff(); }
double AngleOf(const Mat4& m) { return std::atan2(m(1, 0), m(0, 0)); }

StatusOr<SolveReport> SolveAt(const AssemblyBuilder& b, std::vector<Mat4> placement) {
  StatusOr<Assembly> a = b.Build();
  EXPECT_TRUE(a.ok()) << a.status().message();
  Problem p;
  p.name = "coupling test";
  p.assembly = a.value();
  p.placement = std::move(placement);
  return SolveMechanism(p, p.solver);
}

TEST(CouplingsTest, AGearPairOnTwoRevolutesTurnsTheSecondByTheRatio) {
  // Pinion (radius 1) at the origin, gear (radius 2.5) at x = 3.5: θ_b = −θ_a/2.5 + c.
  const double ratio = -1.0 / 2.5, offset = 0.2;
  for (const double theta_a : {0.3, 2.0, -2.9}) {
    AssemblyBuilder b;
    b.AddBody({"ground", true}).AddBody({"pinion"}).AddBody({"gear"});
    b.AddJoint({"pa", JointType::kRevolute, "ground", At(0), "pinion", At(0), {}});
    b.AddJoint({"pb", JointType::kRevolute, "ground", At(3.5), "gear", At(0), {}});
    b.AddCoupling({"mesh", CouplingKind::kGear, "pa", 0, "pb", 0, ratio, offset});
    // The gear placed wrongly (at 1.0 rad): the coupling moves it.
    const StatusOr<SolveReport> r =
        SolveAt(b, {Mat4::Identity(), RotZ(theta_a), Trans(3.5, 0, 0) * RotZ(1.0)});
    ASSERT_TRUE(r.ok()) << r.status().message();
    ASSERT_EQ(r->parts.size(), 1u);
    EXPECT_EQ(r->parts[0].dimension, 1);
    ASSERT_EQ(r->parts[0].held.size(), 1u);
    EXPECT_EQ(r->parts[0].held[0], "pa.theta");
    ASSERT_EQ(r->assembly->configurations.size(), 1u);
    const std::vector<Mat4>& poses = r->assembly->configurations[0].poses;
    EXPECT_LT(MaxDifference(poses[1], RotZ(theta_a)), 1e-9);
    EXPECT_LT(MaxDifference(poses[2], Trans(3.5, 0, 0) * RotZ(ratio * theta_a + offset)), 1e-9);
    // The gear angles from the matrices satisfy the coupling.
    const double g = AngleOf(poses[2]) - ratio * AngleOf(poses[1]) - offset;
    EXPECT_LT(std::abs(std::remainder(g, 2 * kPi)), 1e-9);
  }
}

TEST(CouplingsTest, AGearTrainTakesItsOffsetsFromThePlacement) {
  // Three gears in a train, no offsets given: the placement satisfies both couplings by
  // construction, so it is the configuration.
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"g1"}).AddBody({"g2"}).AddBody({"g3"});
  b.AddJoint({"j1", JointType::kRevolute, "ground", At(0), "g1", At(0), {}});
  b.AddJoint({"j2", JointType::kRevolute, "ground", At(3), "g2", At(0), {}});
  b.AddJoint({"j3", JointType::kRevolute, "ground", At(5), "g3", At(0), {}});
  b.AddCoupling({"m12", CouplingKind::kGear, "j1", 0, "j2", 0, -0.5, std::nullopt});
  b.AddCoupling({"m23", CouplingKind::kGear, "j2", 0, "j3", 0, -2.0, std::nullopt});
  const std::vector<Mat4> placement = {Mat4::Identity(), RotZ(0.4), Trans(3, 0, 0) * RotZ(1.1),
                                       Trans(5, 0, 0) * RotZ(-0.7)};
  const StatusOr<SolveReport> r = SolveAt(b, placement);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->parts.size(), 1u);
  EXPECT_EQ(r->parts[0].dimension, 1);
  const std::vector<Mat4>& poses = r->assembly->configurations[0].poses;
  for (size_t k = 0; k < placement.size(); ++k) EXPECT_LT(MaxDifference(poses[k], placement[k]), 1e-9);
  EXPECT_LT(r->assembly->configurations[0].distance, 1e-9);
}

TEST(CouplingsTest, ARackAndPinionSlidesTheRackByThePitchRadius) {
  // Pinion about z at the origin; the rack slides along x (its frame's z turned onto x).
  Frame along_x;
  along_x.origin = {0, -1, 0};
  along_x.z = {1, 0, 0};
  along_x.x = {0, 0, -1};
  const double radius = 0.8, offset = 0.5, theta = 1.1;
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"pinion"}).AddBody({"rack"});
  b.AddJoint({"spin", JointType::kRevolute, "ground", At(0), "pinion", At(0), {}});
  Joint slide{"slide", JointType::kPrismatic, "ground", along_x, "rack", along_x, {}};
  slide.variables = {{.range = Range{-10, 10}}};
  b.AddJoint(slide);
  b.AddCoupling({"teeth", CouplingKind::kRackPinion, "spin", 0, "slide", 0, radius, offset});
  const StatusOr<SolveReport> r = SolveAt(b, {Mat4::Identity(), RotZ(theta), Mat4::Identity()});
  ASSERT_TRUE(r.ok()) << r.status().message();
  const std::vector<Mat4>& poses = r->assembly->configurations[0].poses;
  EXPECT_LT(MaxDifference(poses[1], RotZ(theta)), 1e-9);
  EXPECT_LT(MaxDifference(poses[2], Trans(radius * theta + offset, 0, 0)), 1e-9);
  EXPECT_EQ(r->solutions.dimension, 1);
}

TEST(CouplingsTest, AScrewCouplesTheSlideOfACylindricalJointToItsAngle) {
  const double lead = 0.25 / (2 * kPi), offset = 0.1, theta = 2.0;
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"nut"});
  Joint screw{"screw", JointType::kCylindrical, "ground", At(0), "nut", At(0), {}};
  screw.variables = {{}, {.range = Range{-5, 5}}};
  b.AddJoint(screw);
  b.AddCoupling({"thread", CouplingKind::kScrew, "screw", 0, "screw", 1, lead, offset});
  const StatusOr<SolveReport> r = SolveAt(b, {Mat4::Identity(), Trans(0, 0, 3) * RotZ(theta)});
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->parts.size(), 1u);
  EXPECT_EQ(r->parts[0].dimension, 1);
  const std::vector<Mat4>& poses = r->assembly->configurations[0].poses;
  EXPECT_LT(MaxDifference(poses[1], Trans(0, 0, lead * theta + offset) * RotZ(theta)), 1e-9);
}

TEST(CouplingsTest, ACoupledFourBarIsRigidAndItsModeIsTheConfigurationThatSatisfiesIt) {
  // A four-bar (one freedom) with its crank and rocker geared: no freedom is left.
  const double c = 1.0, l = 3.0, r = 2.5, g = 3.5, ratio = -0.5, phi = 0.9;
  const Eigen::Vector2d a(0, 0), d(g, 0);
  const Eigen::Vector2d bp = a + c * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  const double dist = (d - bp).norm();
  const double along = (l * l - r * r + dist * dist) / (2 * dist);
  const double h = std::sqrt(l * l - along * along);
  const Eigen::Vector2d u = (d - bp) / dist, n(-u.y(), u.x());
  const Eigen::Vector2d p = bp + along * u + h * n;
  const double coupler = std::atan2((p - bp).y(), (p - bp).x()), rocker = std::atan2((p - d).y(), (p - d).x());
  const Mat4 crank_pose = RotZ(phi), coupler_pose = Trans(bp.x(), bp.y(), 0) * RotZ(coupler),
             rocker_pose = Trans(g, 0, 0) * RotZ(rocker);
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"coupler"}).AddBody({"rocker"});
  b.AddJoint({"A", JointType::kRevolute, "ground", At(0), "crank", At(0), {}});
  b.AddJoint({"B", JointType::kRevolute, "crank", At(c), "coupler", At(0), {}});
  b.AddJoint({"C", JointType::kRevolute, "coupler", At(l), "rocker", At(r), {}});
  b.AddJoint({"D", JointType::kRevolute, "ground", At(g), "rocker", At(0), {}});
  b.AddCoupling({"gear", CouplingKind::kGear, "A", 0, "D", 0, ratio, rocker - ratio * phi});
  // Placed a little off the configuration (the crank 0.01 rad away).
  const StatusOr<SolveReport> rep =
      SolveAt(b, {Mat4::Identity(), RotZ(phi + 0.01), coupler_pose, rocker_pose});
  ASSERT_TRUE(rep.ok()) << rep.status().message();
  ASSERT_EQ(rep->parts.size(), 1u);
  const PartReport& part = rep->parts[0];
  EXPECT_EQ(part.dimension, 0) << part.message;
  EXPECT_TRUE(part.held.empty());
  ASSERT_GE(part.modes.size(), 1u);
  EXPECT_TRUE(part.modes[0].certified);
  const std::vector<Mat4>& poses = rep->assembly->configurations[0].poses;
  EXPECT_LT(MaxDifference(poses[1], crank_pose), 1e-9);
  EXPECT_LT(MaxDifference(poses[2], coupler_pose), 1e-9);
  EXPECT_LT(MaxDifference(poses[3], rocker_pose), 1e-9);
  const double gear = AngleOf(poses[3]) - ratio * AngleOf(poses[1]) - (rocker - ratio * phi);
  EXPECT_LT(std::abs(std::remainder(gear, 2 * kPi)), 1e-9);
  // Every mode satisfies the loop and the coupling.
  for (const PartReport::Mode& m : part.modes) EXPECT_LT(m.residual, 1e-9);
}

TEST(CouplingsTest, AGearTrainFromCrankToRockerClosesTheFourBar) {
  // Two idler gears on the ground between the crank and the rocker: their revolutes are
  // on no loop, but the couplings make them close it (searched with it, not set after).
  const double c = 1.0, l = 3.0, r = 2.5, g = 3.5, phi = 0.9;
  const Eigen::Vector2d a(0, 0), d(g, 0);
  const Eigen::Vector2d bp = a + c * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  const double dist = (d - bp).norm();
  const double along = (l * l - r * r + dist * dist) / (2 * dist);
  const double h = std::sqrt(l * l - along * along);
  const Eigen::Vector2d u = (d - bp) / dist, n(-u.y(), u.x());
  const Eigen::Vector2d p = bp + along * u + h * n;
  const double coupler = std::atan2((p - bp).y(), (p - bp).x()), rocker = std::atan2((p - d).y(), (p - d).x());
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"coupler"}).AddBody({"rocker"});
  b.AddBody({"idler1"}).AddBody({"idler2"});
  b.AddJoint({"A", JointType::kRevolute, "ground", At(0), "crank", At(0), {}});
  b.AddJoint({"B", JointType::kRevolute, "crank", At(c), "coupler", At(0), {}});
  b.AddJoint({"C", JointType::kRevolute, "coupler", At(l), "rocker", At(r), {}});
  b.AddJoint({"D", JointType::kRevolute, "ground", At(g), "rocker", At(0), {}});
  b.AddJoint({"I1", JointType::kRevolute, "ground", At(1, -2), "idler1", At(0), {}});
  b.AddJoint({"I2", JointType::kRevolute, "ground", At(2.5, -2), "idler2", At(0), {}});
  b.AddCoupling({"m1", CouplingKind::kGear, "A", 0, "I1", 0, -2.0, std::nullopt});
  b.AddCoupling({"m2", CouplingKind::kGear, "I1", 0, "I2", 0, -1.0, std::nullopt});
  b.AddCoupling({"m3", CouplingKind::kGear, "I2", 0, "D", 0, -0.25, std::nullopt});
  const std::vector<Mat4> placement = {Mat4::Identity(), RotZ(phi), Trans(bp.x(), bp.y(), 0) * RotZ(coupler),
                                       Trans(g, 0, 0) * RotZ(rocker), Trans(1, -2, 0) * RotZ(0.3),
                                       Trans(2.5, -2, 0) * RotZ(-1.2)};
  const StatusOr<SolveReport> rep = SolveAt(b, placement);
  ASSERT_TRUE(rep.ok()) << rep.status().message();
  ASSERT_EQ(rep->parts.size(), 1u);
  EXPECT_EQ(rep->parts[0].dimension, 0) << rep->parts[0].message;
  ASSERT_GE(rep->parts[0].modes.size(), 1u);
  EXPECT_TRUE(rep->parts[0].modes[0].certified);
  const std::vector<Mat4>& poses = rep->assembly->configurations[0].poses;
  for (size_t k = 0; k < placement.size(); ++k) EXPECT_LT(MaxDifference(poses[k], placement[k]), 1e-9) << k;
}

TEST(CouplingsTest, CouplingsAreValidatedWithOneLineErrors) {
  auto build = [](Coupling c) {
    AssemblyBuilder b;
    b.AddBody({"ground", true}).AddBody({"x"}).AddBody({"y"});
    b.AddJoint({"r", JointType::kRevolute, "ground", At(0), "x", At(0), {}});
    Joint s{"s", JointType::kPrismatic, "ground", At(0), "y", At(0), {}};
    s.variables = {{.range = Range{-1, 1}}};
    b.AddJoint(s);
    b.AddCoupling(std::move(c));
    return b.Build();
  };
  StatusOr<Assembly> unknown = build({"k", CouplingKind::kGear, "r", 0, "nope", 0, 1.0});
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message(), "coupling 'k': joint_b: no joint named 'nope'");
  StatusOr<Assembly> kind = build({"k", CouplingKind::kGear, "r", 0, "s", 0, 1.0});
  ASSERT_FALSE(kind.ok());
  EXPECT_EQ(kind.status().message(),
            "coupling 'k': variable_b: a gear coupling needs an angle here, and 's.d' is a length");
  StatusOr<Assembly> zero = build({"k", CouplingKind::kRackPinion, "r", 0, "s", 0, 0.0});
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.status().message(), "coupling 'k': ratio: expected a finite non-zero number, got 0");
  EXPECT_TRUE(build({"k", CouplingKind::kRackPinion, "r", 0, "s", 0, 0.5}).ok());
}

TEST(CouplingsTest, TheMotionSetOfACoupledFourBarIsItsIsolatedConfigurations) {
  // Without a placement (the motion-set path) the coupling is searched with the loop.
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"coupler"}).AddBody({"rocker"});
  b.AddJoint({"A", JointType::kRevolute, "ground", At(0), "crank", At(0), {}});
  b.AddJoint({"B", JointType::kRevolute, "crank", At(1), "coupler", At(0), {}});
  b.AddJoint({"C", JointType::kRevolute, "coupler", At(3), "rocker", At(2.5), {}});
  b.AddJoint({"D", JointType::kRevolute, "ground", At(3.5), "rocker", At(0), {}});
  b.AddCoupling({"gear", CouplingKind::kGear, "A", 0, "D", 0, -0.5, 1.0});
  StatusOr<Assembly> a = b.Build();
  ASSERT_TRUE(a.ok());
  Problem p;
  p.name = "coupled four-bar";
  p.assembly = a.value();
  ASSERT_TRUE(p.wants_motion_set());
  const StatusOr<SolveReport> r = SolveMechanism(p, p.solver);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r->summary.complete());
  EXPECT_EQ(r->solutions.dimension, 0);
  ASSERT_FALSE(r->solutions.solutions.empty());
  for (const Solution& s : r->solutions.solutions) {
    // values: A, B, C, D; the gear relation holds at each.
    const double g = s.values[3] - (-0.5) * s.values[0] - 1.0;
    EXPECT_LT(std::abs(std::remainder(g, 2 * kPi)), 1e-8);
    EXPECT_TRUE(s.certified);
  }
}

}  // namespace
}  // namespace constraint
