// A C++ host with a compound joint (README, "Embedding in a CAD host"): the host expands
// the joint with ExpandCompoundJoint, adds its virtual bodies and lower pairs to the
// assembly and their poses to its placement; the session's mode holds the joint
// (plain matrices), and a drag of the ball keeps it.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/host/assembly_session.h"
#include "constraint/model/compound_joint.h"

namespace constraint {
namespace {

using Mat4 = Eigen::Matrix4d;

Mat4 RotX(double a) {
  Mat4 m = Mat4::Identity();
  m(1, 1) = std::cos(a), m(1, 2) = -std::sin(a), m(2, 1) = std::sin(a), m(2, 2) = std::cos(a);
  return m;
}

TEST(CompoundSessionTest, AHostAddsAnAngleJointThroughItsChain) {
  const double angle = 0.8;
  const Mat4 arm = RotX(angle);
  CompoundJoint tilt;
  tilt.name = "tilt";
  tilt.type = CompoundJointType::kAngle;
  tilt.body_a = "ground", tilt.body_b = "arm";
  tilt.angle = angle;
  tilt.length_range = Range{-5, 5};
  const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(tilt, Mat4::Identity(), arm);
  ASSERT_TRUE(e.ok()) << e.status().message();
  AssemblyBuilder builder;
  builder.AddBody({"ground", true}).AddBody({"arm"});
  for (const Body& b : e->bodies) builder.AddBody(b);
  for (const Joint& j : e->joints) builder.AddJoint(j);
  Frame on_ground, on_arm;
  on_arm.origin = {1, 0, 0};
  on_ground.origin = {1, 0, 0};  // RotX keeps the arm's point (1, 0, 0)
  builder.AddJoint({"ball", JointType::kSpherical, "ground", on_ground, "arm", on_arm, {}});
  StatusOr<Assembly> assembly = builder.Build();
  ASSERT_TRUE(assembly.ok()) << assembly.status().message();
  // σ = 1e-2: the drag follows a part that moves, each step projected from its motion
  // set; the modes are refined by Newton beyond σ either way.
  SessionOptions options;
  options.solver.sigma = 1e-2;
  StatusOr<AssemblySession> session = AssemblySession::Create(std::move(assembly).value(), options);
  ASSERT_TRUE(session.ok()) << session.status().message();
  std::vector<Mat4> placement = {Mat4::Identity(), arm};
  placement.insert(placement.end(), e->poses.begin(), e->poses.end());
  ASSERT_TRUE(session->SetPlacement(placement).ok());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_TRUE(session->current().has_value());
  EXPECT_EQ(session->dimension(), 2);  // 5 freedoms less the ball's 3
  const Mat4 solved = session->current()->poses[1];
  EXPECT_NEAR(solved(2, 2), std::cos(angle), 1e-9);  // z_ground · z_arm
  EXPECT_LT((solved.block<3, 1>(0, 3)).norm(), 1e-9);
  // Turning the ball about its first axis keeps the angle.
  const StatusOr<DragResult> drag = session->Drag("ball.theta1", 0.5);
  ASSERT_TRUE(drag.ok()) << drag.status().message();
  const Mat4 dragged = session->current()->poses[1];
  EXPECT_NEAR(dragged(2, 2), std::cos(angle), 1e-9);
}

}  // namespace
}  // namespace constraint
