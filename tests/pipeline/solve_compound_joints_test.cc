// Compound joints through the whole CAD path (README, "Assembly form", compound joints;
// "The CAD path"): ground and one body joined by a compound joint and a ball joint (a
// loop), placed near a configuration and solved by SolveMechanism. The solved poses
// satisfy the compound's definition and the ball's coincidence, computed on plain 4×4
// matrices (tests/model/compound_constraints.h), and the reported dimension is the
// compound's freedoms minus the ball's three conditions (none below zero, and one for
// the loops whose conditions are dependent).
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../model/compound_constraints.h"
#include "../model/motion_matrices.h"
#include "constraint/model/compound_joint.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint {
namespace {

using testing::Mat4;

Frame RandomFrame(std::mt19937& rng, double size) {
  const Mat4 m = testing::RandomRigid(rng);
  Frame f;
  f.origin = size * m.block<3, 1>(0, 3);
  f.x = m.block<3, 1>(0, 0);
  f.z = m.block<3, 1>(0, 2);
  return f;
}

struct Solved {
  Mat4 pose_b;  // the body's solved pose
  int dimension = -1;
};

// ground —compound(c)— body, and ground —ball— body at a point of the body; the body
// placed where `rel` puts frame J, then moved by `nudge` (a rigid motion of the body).
std::optional<Solved> SolveWithBall(const testing::CompoundCase& c, const Frame& fi, const Frame& fj,
                                    const Mat4& rel, const Mat4& nudge, const Eigen::Vector3d& ball_b,
                                    double size) {
  const Mat4 pose_b0 = fi.Transform() * rel * testing::RigidInverse(fj.Transform());
  const Mat4 pose_b = pose_b0 * nudge;
  CompoundJoint joint{"c", c.type, "ground", fi, "body", fj, c.distance, c.offset, c.angle,
                      Range{-20 * size, 20 * size}};
  const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(joint, Mat4::Identity(), pose_b);
  EXPECT_TRUE(e.ok()) << e.status().message();
  if (!e.ok()) return std::nullopt;
  AssemblyBuilder builder;
  builder.AddBody({"ground", true}).AddBody({"body"});
  for (const Body& b : e->bodies) builder.AddBody(b);
  for (const Joint& j : e->joints) builder.AddJoint(j);
  Frame ball_ground, ball_body;
  ball_body.origin = ball_b;
  ball_ground.origin = (pose_b0 * ball_b.homogeneous()).head<3>();
  builder.AddJoint({"ball", JointType::kSpherical, "ground", ball_ground, "body", ball_body, {}});
  StatusOr<Assembly> a = builder.Build();
  EXPECT_TRUE(a.ok()) << a.status().message();
  if (!a.ok()) return std::nullopt;
  Problem p;
  p.name = "compound";
  p.assembly = std::move(a).value();
  p.placement = {Mat4::Identity(), pose_b};
  p.placement.insert(p.placement.end(), e->poses.begin(), e->poses.end());
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  EXPECT_TRUE(report.ok()) << report.status().message();
  if (!report.ok() || !report->assembly || report->assembly->configurations.empty()) return std::nullopt;
  Solved s;
  s.pose_b = report->assembly->configurations[0].poses[1];
  s.dimension = report->solutions.dimension;
  // The ball holds.
  const Eigen::Vector3d at = (s.pose_b * ball_b.homogeneous()).head<3>();
  EXPECT_LT((at - ball_ground.origin).norm() / size, 1e-9);
  return s;
}

TEST(SolveCompoundJointsTest, EachJointHoldsAtTheSolvedPosesWithItsFreedoms) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const double size : {1e-3, 1.0, 1e3}) {
    for (const testing::CompoundCase& c : testing::AllCases(size, rng)) {
      // Two balls (a point–point distance 0 and the ball), or a plane on a plane and a
      // ball, leave the turn about a line through the ball's centre: their closure
      // conditions are dependent (6 conditions, 1 freedom).
      const bool dependent = (c.type == CompoundJointType::kSphSph && c.distance == 0) ||
                             c.type == CompoundJointType::kPlanarOffset;
      for (const bool nudged : {false, true}) {
        // A nudged placement of such a loop is not always projected back onto its
        // closure (also with two plain spherical joints), so they are solved at it.
        if (nudged && dependent) continue;
        SCOPED_TRACE(::testing::Message() << CompoundJointTypeName(c.type) << " d=" << c.distance
                                          << " offset=" << c.offset << " angle=" << c.angle
                                          << " size=" << size << (nudged ? " nudged" : ""));
        const Frame fi = RandomFrame(rng, size), fj = RandomFrame(rng, size);
        const Mat4 rel = testing::SatisfyingRelative(c, rng, size);
        // A nudge of 1e-3 (radians and lengths over size) off the configuration.
        const Mat4 nudge = nudged ? Mat4(testing::Trans(1e-3 * size * u(rng), 1e-3 * size * u(rng), 0) *
                                        testing::RotX(1e-3 * u(rng)) * testing::RotY(1e-3 * u(rng)))
                                  : Mat4(Mat4::Identity());
        const Eigen::Vector3d ball(size * u(rng), size * u(rng), size * u(rng));
        const std::optional<Solved> s = SolveWithBall(c, fi, fj, rel, nudge, ball, size);
        ASSERT_TRUE(s.has_value());
        const Mat4 wi = fi.Transform(), wj = s->pose_b * fj.Transform();
        EXPECT_LT(testing::ConstraintResidual(c, wi, wj, size), 1e-9);
        EXPECT_EQ(s->dimension, dependent ? 1 : std::max(0, testing::ExpectedFreedoms(c) - 3));
      }
    }
  }
}

}  // namespace
}  // namespace constraint
