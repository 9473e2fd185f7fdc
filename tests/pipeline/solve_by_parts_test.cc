// The CAD path (README, "The CAD path"): assemblies solved part by part at their
// placement. Expected poses come from plain 4×4 products (tests/model/motion_matrices.h)
// and from the four-bar's closed form (two circles), never from the code under test.
#include <cmath>
#include <map>
#include <optional>
#include <tuple>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../cases/dh_assembly.h"
#include "../model/motion_matrices.h"
#include "test_support.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint {
namespace {

using ::testing::HasSubstr;
using testing::Mat4;
using testing::Motion;
using testing::RotZ;
using testing::Trans;

constexpr double kPi = std::numbers::pi;

using testing::At;

double MaxDifference(const Mat4& a, const Mat4& b) { return (a - b).cwiseAbs().maxCoeff(); }

// A four-bar's bodies in one closed configuration, by intersecting two circles:
// ground pivots (x0, y0) and (x0 + g, y0); crank at angle phi; `branch` ±1 picks the
// intersection. Poses of crank, coupler, rocker (each body's x axis along its bar).
struct FourBarPose {
  Mat4 crank, coupler, rocker;
};
FourBarPose ClosedFourBar(double x0, double y0, double c, double l, double r, double g, double phi,
                          int branch) {
  const Eigen::Vector2d a(x0, y0), d(x0 + g, y0);
  const Eigen::Vector2d b = a + c * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  const double dist = (d - b).norm();
  const double along = (l * l - r * r + dist * dist) / (2 * dist);
  const double h = std::sqrt(l * l - along * along);
  const Eigen::Vector2d u = (d - b) / dist, n(-u.y(), u.x());
  const Eigen::Vector2d cpt = b + along * u + branch * h * n;
  auto angle = [](const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); };
  return {Trans(a.x(), a.y(), 0) * RotZ(phi), Trans(b.x(), b.y(), 0) * RotZ(angle(cpt - b)),
          Trans(d.x(), d.y(), 0) * RotZ(angle(cpt - d))};
}

// Adds a four-bar named by `tag` to the builder, ground pivots at (x0, y0) on "ground".
void AddFourBar(AssemblyBuilder* b, const std::string& tag, double x0, double y0, double c, double l,
                double r, double g, std::optional<double> crank_value) {
  b->AddBody({tag + "crank"}).AddBody({tag + "coupler"}).AddBody({tag + "rocker"});
  std::vector<JointVariableSetting> crank;
  if (crank_value) crank.push_back({.value = *crank_value});
  b->AddJoint({tag + "A", JointType::kRevolute, "ground", At(x0, y0), tag + "crank", At(0), crank});
  b->AddJoint({tag + "B", JointType::kRevolute, tag + "crank", At(c), tag + "coupler", At(0), {}});
  b->AddJoint({tag + "C", JointType::kRevolute, tag + "coupler", At(l), tag + "rocker", At(r), {}});
  b->AddJoint({tag + "D", JointType::kRevolute, "ground", At(x0 + g, y0), tag + "rocker", At(0), {}});
}

Problem AssemblyProblem(const AssemblyBuilder& b, std::vector<Mat4> placement) {
  StatusOr<Assembly> a = b.Build();
  EXPECT_TRUE(a.ok()) << a.status().message();
  Problem p;
  p.name = "test";
  p.assembly = a.value();
  p.placement = std::move(placement);
  return p;
}

int BodyIndex(const SolveReport& r, const std::string& name) {
  for (size_t b = 0; b < r.assembly->bodies.size(); ++b) {
    if (r.assembly->bodies[b] == name) return static_cast<int>(b);
  }
  ADD_FAILURE() << "no body " << name;
  return 0;
}

TEST(SolveByPartsTest, AnUndrivenFourBarHoldsOneFreedomAndItsNearestModeIsThePlacement) {
  const double c = 1.0, l = 3.0, r = 2.5, g = 3.5;
  for (const double phi : {0.3, 1.2, 2.5, -2.0}) {
    for (const int branch : {1, -1}) {
      AssemblyBuilder b;
      b.AddBody({"ground", true});
      AddFourBar(&b, "", 0, 0, c, l, r, g, std::nullopt);
      const FourBarPose pose = ClosedFourBar(0, 0, c, l, r, g, phi, branch);
      const Problem p = AssemblyProblem(b, {Mat4::Identity(), pose.crank, pose.coupler, pose.rocker});
      ASSERT_FALSE(p.wants_motion_set());
      const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
      ASSERT_TRUE(report.ok()) << report.status().message();
      ASSERT_EQ(report->parts.size(), 1u);
      const PartReport& part = report->parts[0];
      EXPECT_EQ(part.dimension, 1);
      EXPECT_EQ(part.held.size(), 1u);
      ASSERT_GE(part.modes.size(), 1u);
      EXPECT_LE(part.modes.size(), 2u);  // one freedom held: the two circle intersections at most
      EXPECT_LT(part.modes[0].distance, 1e-6);  // an angle from acos: ~1e-8 at zero
      EXPECT_TRUE(part.modes[0].certified);
      EXPECT_EQ(report->solutions.dimension, 1);
      ASSERT_EQ(report->assembly->configurations.size(), 1u);
      const std::vector<Mat4>& poses = report->assembly->configurations[0].poses;
      EXPECT_LT(MaxDifference(poses[1], pose.crank), 1e-8);
      EXPECT_LT(MaxDifference(poses[2], pose.coupler), 1e-8);
      EXPECT_LT(MaxDifference(poses[3], pose.rocker), 1e-8);
    }
  }
}

TEST(SolveByPartsTest, IndependentFourBarsAreSolvedAloneAndTheNearestIsEachPartsNearest) {
  // Three driven four-bars of different sizes on one ground: rigid, two modes each
  // (both circle intersections), nothing multiplied out.
  struct Bar {
    double x0, c, l, r, g, phi;
    int branch;
  };
  const std::vector<Bar> bars = {{0, 1, 3, 2.5, 3.5, 0.7, 1}, {10, 2, 4, 3, 4, -1.1, -1},
                                 {-10, 1.5, 2.5, 2.0, 2.2, 2.0, 1}};
  AssemblyBuilder b;
  b.AddBody({"ground", true});
  std::vector<Mat4> placement = {Mat4::Identity()};
  std::vector<FourBarPose> expected;
  for (size_t k = 0; k < bars.size(); ++k) {
    const Bar& bar = bars[k];
    AddFourBar(&b, "bar" + std::to_string(k) + ".", bar.x0, 0, bar.c, bar.l, bar.r, bar.g, bar.phi);
    expected.push_back(ClosedFourBar(bar.x0, 0, bar.c, bar.l, bar.r, bar.g, bar.phi, bar.branch));
    placement.insert(placement.end(), {expected.back().crank, expected.back().coupler, expected.back().rocker});
  }
  const Problem p = AssemblyProblem(b, placement);
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  ASSERT_EQ(report->parts.size(), bars.size());
  EXPECT_EQ(report->solutions.dimension, 0);
  EXPECT_EQ(report->solutions.solutions.size(), 1u);  // the nearest, not the 8 combinations
  for (size_t k = 0; k < bars.size(); ++k) {
    const PartReport& part = report->parts[k];
    EXPECT_EQ(part.dimension, 0);
    EXPECT_TRUE(part.held.empty());
    ASSERT_EQ(part.modes.size(), 2u) << "part " << k;
    // The other mode is the other intersection: the rocker's pose from the closed form.
    const FourBarPose other = ClosedFourBar(bars[k].x0, 0, bars[k].c, bars[k].l, bars[k].r,
                                            bars[k].g, bars[k].phi, -bars[k].branch);
    EXPECT_GT(part.modes[1].distance, part.modes[0].distance);
    EXPECT_LT(part.modes[0].distance, 1e-6);
    const std::vector<Mat4>& poses = report->assembly->configurations[0].poses;
    const std::string tag = "bar" + std::to_string(k) + ".";
    EXPECT_LT(MaxDifference(poses[BodyIndex(*report, tag + "rocker")], expected[k].rocker), 1e-8);
    EXPECT_GT(MaxDifference(other.rocker, expected[k].rocker), 1e-3);  // two distinct modes
  }
  // The same bars alone (the whole search of one four-bar) have the same number of modes.
  AssemblyBuilder one;
  one.AddBody({"ground", true});
  AddFourBar(&one, "", 0, 0, bars[1].c, bars[1].l, bars[1].r, bars[1].g, bars[1].phi);
  Problem alone = AssemblyProblem(one, {});
  ASSERT_TRUE(alone.wants_motion_set());  // no placement: the motion set, the whole search
  const StatusOr<SolveReport> single = SolveMechanism(alone, alone.solver);
  ASSERT_TRUE(single.ok()) << single.status().message();
  EXPECT_TRUE(single->parts.empty());
  EXPECT_EQ(single->solutions.solutions.size(), report->parts[1].modes.size());
}

TEST(SolveByPartsTest, TheDimensionIsTheSumOverTheParts) {
  AssemblyBuilder b;
  b.AddBody({"ground", true});
  std::vector<Mat4> placement = {Mat4::Identity()};
  for (int k = 0; k < 4; ++k) {
    AddFourBar(&b, "bar" + std::to_string(k) + ".", 10.0 * k, 0, 1, 3, 2.5, 3.5, std::nullopt);
    const FourBarPose pose = ClosedFourBar(10.0 * k, 0, 1, 3, 2.5, 3.5, 0.4 * k, 1);
    placement.insert(placement.end(), {pose.crank, pose.coupler, pose.rocker});
  }
  // And a free hinge hanging off the ground: one more freedom, no search.
  b.AddBody({"flap"});
  b.AddJoint({"hinge", JointType::kRevolute, "ground", At(0, -5), "flap", At(0), {}});
  placement.push_back(Trans(0, -5, 0) * RotZ(0.9));
  const Problem p = AssemblyProblem(b, placement);
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_EQ(report->parts.size(), 5u);
  EXPECT_EQ(report->solutions.dimension, 5);
  EXPECT_EQ(report->assembly->mobility.found, 5);
  const std::vector<Mat4>& poses = report->assembly->configurations[0].poses;
  EXPECT_LT(MaxDifference(poses[BodyIndex(*report, "flap")], placement.back()), 1e-12);
}

// Random frames: origin in a cube of side `size`, z and x orthonormal.
Frame RandomFrame(std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Vector3d z(u(rng), u(rng), u(rng));
  z.normalize();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d(u(rng), u(rng), u(rng))).normalized();
  Frame f;
  f.origin = size * Eigen::Vector3d(u(rng), u(rng), u(rng));
  f.z = z;
  f.x = x;
  return f;
}

TEST(SolveByPartsTest, LoopFreeTreesKeepThePlacementAsTheForwardProduct) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), half(-1.4, 1.4), length(-2, 2);
  for (const double size : {1e-3, 1.0, 250.0}) {
    for (int trial = 0; trial < 5; ++trial) {
      // ground -R- a -P- b -S- c, and a second branch ground -C- d -U- e.
      const std::vector<std::tuple<std::string, JointType, std::string, std::string>> joints = {
          {"r", JointType::kRevolute, "ground", "a"},   {"p", JointType::kPrismatic, "a", "b"},
          {"s", JointType::kSpherical, "b", "c"},       {"cy", JointType::kCylindrical, "ground", "d"},
          {"u", JointType::kUniversal, "d", "e"}};
      AssemblyBuilder b;
      b.AddBody({"ground", true});
      for (const char* n : {"a", "b", "c", "d", "e"}) b.AddBody({n});
      std::map<std::string, Mat4> pose = {{"ground", Mat4::Identity()}};
      std::map<std::string, std::vector<double>> values;
      for (const auto& [name, type, from, to] : joints) {
        const Frame fa = RandomFrame(rng, size), fb = RandomFrame(rng, size);
        std::vector<JointVariableSetting> settings(static_cast<size_t>(testing::VariableCount(type)));
        for (int i = 0; i < testing::VariableCount(type); ++i) {
          if (testing::IsLength(type, i)) settings[static_cast<size_t>(i)].range = Range{-10 * size, 10 * size};
        }
        b.AddJoint({name, type, from, fa, to, fb, settings});
        std::vector<double> q;
        for (int i = 0; i < testing::VariableCount(type); ++i) {
          q.push_back(testing::IsLength(type, i) ? size * length(rng)
                      : (type == JointType::kSpherical && i == 1) ? half(rng)
                                                                  : angle(rng));
        }
        values[name] = q;
        pose[to] = pose[from] * fa.Transform() * Motion(type, q) * testing::RigidInverse(fb.Transform());
      }
      std::vector<Mat4> placement;
      for (const char* n : {"ground", "a", "b", "c", "d", "e"}) placement.push_back(pose[n]);
      const Problem p = AssemblyProblem(b, placement);
      const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
      ASSERT_TRUE(report.ok()) << report.status().message();
      EXPECT_EQ(report->solutions.dimension, 1 + 1 + 3 + 2 + 2);
      ASSERT_EQ(report->solutions.solutions.size(), 1u);
      EXPECT_TRUE(report->solutions.solutions[0].certified);
      const AssemblyConfiguration& config = report->assembly->configurations[0];
      for (size_t k = 0; k < placement.size(); ++k) {
        EXPECT_LT(MaxDifference(config.poses[k], placement[k]), 1e-9 * std::max(1.0, size))
            << "body " << k << " size " << size;
      }
      // The joint values are the ones the placement was made from.
      size_t at = 0;
      for (const auto& [name, type, from, to] : joints) {
        for (int i = 0; i < testing::VariableCount(type); ++i, ++at) {
          const double got = config.joint_values[at], want = values[name][static_cast<size_t>(i)];
          const double diff = testing::IsLength(type, i) ? got - want : std::remainder(got - want, 2 * kPi);
          EXPECT_NEAR(diff, 0.0, 1e-9 * std::max(1.0, size)) << name << " " << i;
        }
      }
    }
  }
}

TEST(SolveByPartsTest, AFloatingPartStaysWhereThePlacementPutsIt) {
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"boat"}).AddBody({"rudder"}).AddBody({"post"});
  b.AddJoint({"post_fix", JointType::kRevolute, "ground", At(0), "post", At(0), {}});
  b.AddJoint({"rudder_pin", JointType::kRevolute, "boat", At(2, 0, 1), "rudder", At(0), {}});
  const Mat4 boat = Trans(5.3, -2.1, 0.7) * RotZ(0.8) * testing::RotX(0.3);
  const Mat4 rudder = boat * Trans(2, 0, 1) * RotZ(-0.4);
  const Problem p = AssemblyProblem(b, {Mat4::Identity(), boat, rudder, RotZ(1.0)});
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  const std::vector<Mat4>& poses = report->assembly->configurations[0].poses;
  EXPECT_LT(MaxDifference(poses[1], boat), 1e-12);
  EXPECT_LT(MaxDifference(poses[2], rudder), 1e-12);
  EXPECT_LT(MaxDifference(poses[3], RotZ(1.0)), 1e-12);
  EXPECT_TRUE(report->assembly->floating[1]);
  bool named = false;
  for (const std::string& w : report->warnings) named = named || w.find("'boat'") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(SolveByPartsTest, ConflictingMatesAreNamed) {
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"plate"});
  b.AddJoint({"bolt1", JointType::kFixed, "ground", At(0), "plate", At(0), {}});
  b.AddJoint({"bolt2", JointType::kFixed, "ground", At(1), "plate", At(0), {}});
  Problem p = AssemblyProblem(b, {Mat4::Identity(), Mat4::Identity()});
  StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_EQ(report->solutions.dimension, -1);
  ASSERT_EQ(report->parts.size(), 1u);
  EXPECT_THAT(report->parts[0].message, HasSubstr("inconsistent"));
  EXPECT_THAT(report->parts[0].message, HasSubstr("bolt1"));
  EXPECT_THAT(report->parts[0].message, HasSubstr("bolt2"));

  // The same two bolts where they agree: redundant, and fine.
  AssemblyBuilder agree;
  agree.AddBody({"ground", true}).AddBody({"plate"});
  agree.AddJoint({"bolt1", JointType::kFixed, "ground", At(1), "plate", At(0), {}});
  agree.AddJoint({"bolt2", JointType::kFixed, "ground", At(2), "plate", At(1), {}});
  p = AssemblyProblem(agree, {Mat4::Identity(), Trans(1, 0, 0)});
  report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_EQ(report->solutions.dimension, 0);
  EXPECT_LT(MaxDifference(report->assembly->configurations[0].poses[1], Trans(1, 0, 0)), 1e-12);
}

TEST(SolveByPartsTest, TheSmallestSetOfConflictingJointsIsNamed) {
  // Two hinges put the arm's origin at (0,0) and at (5,0): they conflict. A third hinge
  // and a ball joint close a second loop through them (one part), and are not to blame.
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"arm"}).AddBody({"link"});
  b.AddJoint({"hinge1", JointType::kRevolute, "ground", At(0), "arm", At(0), {}});
  b.AddJoint({"hinge2", JointType::kRevolute, "ground", At(5), "arm", At(0), {}});
  // The ball's centre: 3 from (2.5, 3) on the link, 2 from the arm's origin; either
  // hinge alone lets it close (|(2.5, 3)| = |(2.5, 3) − (5, 0)| = 3.9, between 1 and 5).
  b.AddJoint({"hinge3", JointType::kRevolute, "ground", At(2.5, 3), "link", At(0), {}});
  b.AddJoint({"ball", JointType::kSpherical, "link", At(3), "arm", At(0, 2), {}});
  const Problem p = AssemblyProblem(b, {Mat4::Identity(), Mat4::Identity(), Trans(2.5, 3, 0)});
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_EQ(report->solutions.dimension, -1);
  ASSERT_EQ(report->parts.size(), 1u);
  const std::string& message = report->parts[0].message;
  EXPECT_THAT(message, HasSubstr("the joints hinge1, hinge2 conflict"));
  EXPECT_THAT(message, ::testing::Not(HasSubstr("hinge3")));
  EXPECT_THAT(message, ::testing::Not(HasSubstr("ball")));
}

TEST(SolveByPartsTest, CoaxialJointsFarFromTheOriginCloseAtOnePoint) {
  // A rod turning in one hole (revolute, driven) and turning and sliding in another on
  // the same axis (cylindrical), far from the origin: the loop's constants cancel to
  // rounding, which must not set the length unit (a unit of 2^-46 made d's range
  // astronomically wide in search units).
  for (const double far : {0.0, 75.0, 1e4}) {
    Frame axis;
    axis.origin = {-10, far, 60};
    axis.z = {1, 0, 0};
    axis.x = {0, 1, 0};
    Frame own;
    own.z = {1, 0, 0};
    own.x = {0, 1, 0};
    AssemblyBuilder b;
    b.AddBody({"ground", true}).AddBody({"rod"});
    b.AddJoint({"A", JointType::kRevolute, "ground", axis, "rod", own, {{.value = 0.5}}});
    b.AddJoint({"B", JointType::kCylindrical, "ground", axis, "rod", own, {{}, {.range = Range{-50, 50}}}});
    const Mat4 rod = axis.Transform() * testing::RotZ(0.5) * testing::RigidInverse(own.Transform());
    const Problem p = AssemblyProblem(b, {Mat4::Identity(), rod});
    const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
    ASSERT_TRUE(report.ok()) << report.status().message();
    ASSERT_EQ(report->parts.size(), 1u);
    ASSERT_EQ(report->parts[0].modes.size(), 1u) << "far " << far;
    EXPECT_TRUE(report->parts[0].modes[0].certified);
    EXPECT_NEAR(report->parts[0].modes[0].values[0], 0.5, 1e-9);  // B.theta
    EXPECT_NEAR(report->parts[0].modes[0].values[1], 0.0, 1e-9);  // B.d
    EXPECT_LT(report->summary.processed_boxes, 100);
  }
}

// A general 6R loop as an assembly, placed at identity: a rigid part whose search (16
// modes) takes about a millisecond, far longer than 10 µs.
Problem SixRAssembly() {
  const Problem dh = testing::LoadMechanism("6r-16-solutions");
  const Assembly a = testing::DhAsAssembly(dh.chain);
  Problem p;
  p.name = "6r";
  p.assembly = a;
  p.placement.assign(a.bodies().size(), Mat4::Identity());
  return p;
}

TEST(SolveByPartsTest, ATimeLimitStopsThePartsSearchAndSaysSo) {
  const Problem p = SixRAssembly();
  SolverOptions options = p.solver;
  options.time_limit_s = 1e-5;  // its whole solve takes about a millisecond
  const StatusOr<SolveReport> report = SolveMechanism(p, options);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_FALSE(report->summary.complete());
  EXPECT_EQ(report->summary.termination, Termination::kTimeLimit);
  ASSERT_EQ(report->parts.size(), 1u);
  EXPECT_FALSE(report->parts[0].complete());
}

TEST(SolveByPartsTest, ACancelStopsThePartsSearch) {
  const Problem p = SixRAssembly();
  SolverOptions options = p.solver;
  options.cancel.Cancel();  // before the call: stops it at its first box
  const StatusOr<SolveReport> report = SolveMechanism(p, options);
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kCancelled);
}

TEST(SolveByPartsTest, ProgressOverThePartsRisesToOne) {
  AssemblyBuilder b;
  b.AddBody({"ground", true});
  std::vector<Mat4> placement = {Mat4::Identity()};
  for (int k = 0; k < 3; ++k) {
    AddFourBar(&b, "bar" + std::to_string(k) + ".", 10.0 * k, 0, 1, 3, 2.5, 3.5, 0.3 * k);
    const FourBarPose pose = ClosedFourBar(10.0 * k, 0, 1, 3, 2.5, 3.5, 0.3 * k, 1);
    placement.insert(placement.end(), {pose.crank, pose.coupler, pose.rocker});
  }
  const Problem p = AssemblyProblem(b, placement);
  SolverOptions options = p.solver;
  std::vector<double> seen;
  options.progress = [&](double share) { seen.push_back(share); };
  const StatusOr<SolveReport> report = SolveMechanism(p, options);
  ASSERT_TRUE(report.ok()) << report.status().message();
  ASSERT_FALSE(seen.empty());
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_EQ(seen.back(), 1.0);
  for (double share : seen) EXPECT_TRUE(share >= 0 && share <= 1) << share;
}

TEST(SolveByPartsTest, AFourBarThatCannotCloseAtTheDrivenAngleSaysSo) {
  AssemblyBuilder far;
  far.AddBody({"ground", true});
  AddFourBar(&far, "", 0, 0, 5.0, 1.0, 1.0, 1.0, 0.0);  // |B−D| = 4 > 2: cannot close
  const Problem q = AssemblyProblem(far, {Mat4::Identity(), Mat4::Identity(), Mat4::Identity(), Mat4::Identity()});
  const StatusOr<SolveReport> report = SolveMechanism(q, q.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_EQ(report->solutions.dimension, -1);
  EXPECT_TRUE(report->summary.complete());
  ASSERT_EQ(report->parts.size(), 1u);
  EXPECT_THAT(report->parts[0].message, HasSubstr("cannot close"));
}

}  // namespace
}  // namespace constraint
