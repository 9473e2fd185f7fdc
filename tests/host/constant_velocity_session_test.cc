// The constant-velocity joint in a host session (README, "Assembly form", the
// constant-velocity joint; "Embedding in a CAD host"): two shafts on revolutes to the
// ground, their axes meeting at a point at a bend angle, joined there by the joint,
// expanded by ExpandCompoundJoint and added with its bodies, joints and coupling.
// Dragging the input shaft turns the output shaft by the same angle about its own
// direction at every bend (homokinetic). The angles are read from the session's 4×4
// poses about the axes the test placed, and the joint's own equations are checked on
// the poses with the frames the test gave it.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../model/motion_matrices.h"
#include "constraint/host/assembly_session.h"
#include "constraint/model/compound_joint.h"

namespace constraint {
namespace {

using testing::Mat4;
using testing::RandomRigid;
using testing::RotX;
using testing::RotY;
using testing::RotZ;
using testing::Trans;

constexpr double kPi = std::numbers::pi;

double Wrapped(double a) { return std::remainder(a, 2 * kPi); }

// The angle by which `rotation` turns about the unit `axis`, for a rotation about it.
double TurnAbout(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& axis) {
  const Eigen::Vector3d v = axis.unitOrthogonal();
  const Eigen::Vector3d turned = rotation * v;
  return std::atan2(axis.cross(v).dot(turned), v.dot(turned));
}

struct Shafts {
  double bend = 0;   // the angle between the shafts' directions
  double size = 1;   // the distance of each shaft's origin from the joint's centre
  Mat4 world;        // where the joint's centre and the input's axis (its z) are
  bool other_sheet = false;  // the output placed a half turn about its axis away
};

// The shafts' directions: the input's u = z of `world`, toward the joint, and the
// output's w, away from it, u turned by the bend about y of `world`.
Eigen::Vector3d InputDirection(const Shafts& s) { return s.world.block<3, 1>(0, 2); }
Eigen::Vector3d OutputDirection(const Shafts& s) {
  return (s.world * RotY(s.bend)).block<3, 1>(0, 2);
}
// The ground's frames of the two revolutes: on each shaft's axis, `size` from the centre.
Mat4 InputBearing(const Shafts& s) { return s.world * Trans(0, 0, -s.size); }
Mat4 OutputBearing(const Shafts& s) { return s.world * RotY(s.bend) * Trans(0, 0, s.size); }
// The joint's frames on the shafts (body coordinates; a shaft's body frame is its
// bearing's frame turned by its angle): I at the centre with z_I = u, J at the centre
// with z_J = −w, so that the shafts are straight where z_J = −z_I.
Mat4 FrameI(const Shafts& s) { return Trans(0, 0, s.size); }
Mat4 FrameJ(const Shafts& s) { return Trans(0, 0, -s.size) * RotX(kPi); }

void ExpectHomokinetic(const Shafts& s, std::mt19937& rng) {
  SCOPED_TRACE("bend " + std::to_string(s.bend) + ", size " + std::to_string(s.size) +
               (s.other_sheet ? ", other sheet" : ""));
  CompoundJoint cv;
  cv.name = "cv";
  cv.type = CompoundJointType::kConstantVelocity;
  cv.body_a = "input", cv.frame_a = Frame::FromTransform(FrameI(s));
  cv.body_b = "output", cv.frame_b = Frame::FromTransform(FrameJ(s));

  // A placement on the joint: turning the input by a turns the output by a (plus a half
  // turn on the other sheet).
  std::uniform_real_distribution<double> start(-1, 1);
  const double in0 = start(rng);
  const double out0 = in0 + (s.other_sheet ? kPi : 0.0);
  const Mat4 input0 = InputBearing(s) * RotZ(in0);
  const Mat4 output0 = OutputBearing(s) * RotZ(out0);
  const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(cv, input0, output0);
  ASSERT_TRUE(e.ok()) << e.status().message();
  EXPECT_EQ(e->couplings.size(), 1u);  // θ₃ = θ₁

  AssemblyBuilder builder;
  builder.AddBody({"ground", true}).AddBody({"input"}).AddBody({"output"});
  builder.AddJoint({"in", JointType::kRevolute, "ground", Frame::FromTransform(InputBearing(s)),
                    "input", Frame{}, {}});
  builder.AddJoint({"out", JointType::kRevolute, "ground", Frame::FromTransform(OutputBearing(s)),
                    "output", Frame{}, {}});
  for (const Body& b : e->bodies) builder.AddBody(b);
  for (const Joint& j : e->joints) builder.AddJoint(j);
  for (const Coupling& c : e->couplings) builder.AddCoupling(c);
  StatusOr<Assembly> assembly = builder.Build();
  ASSERT_TRUE(assembly.ok()) << assembly.status().message();

  SessionOptions options;
  options.solver.sigma = 1e-2;  // the modes and drag steps are refined by Newton beyond σ
  options.max_drag_step = 0.2;  // the motion is smooth; fewer solves keep it fast under ASan
  StatusOr<AssemblySession> session = AssemblySession::Create(std::move(assembly).value(), options);
  ASSERT_TRUE(session.ok()) << session.status().message();
  std::vector<Mat4> placement = {Mat4::Identity(), input0, output0};
  placement.insert(placement.end(), e->poses.begin(), e->poses.end());
  ASSERT_TRUE(session->SetPlacement(placement).ok());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_TRUE(session->current().has_value());
  // One freedom: the input's turn (five turns less the spherical closure's three, less
  // the coupling).
  StatusOr<AssemblyDiagnostics> diagnosed = session->Diagnose();
  ASSERT_TRUE(diagnosed.ok()) << diagnosed.status().message();
  EXPECT_EQ(diagnosed->degrees_of_freedom, 1) << diagnosed->summary;

  const Eigen::Vector3d u = InputDirection(s), w = OutputDirection(s);
  const Eigen::Vector3d centre = s.world.block<3, 1>(0, 3);
  const double length_tolerance = 1e-9 * std::max(1.0, s.size);
  // Through ±π/2 and π both ways, ending at a random angle.
  const std::vector<double> targets = {kPi / 2, kPi, 3.6, 1.0, -kPi / 2, -2.0,
                                       std::uniform_real_distribution<double>(-kPi, kPi)(rng)};
  for (const double target : targets) {
    SCOPED_TRACE("input dragged to " + std::to_string(target));
    StatusOr<DragResult> drag = session->Drag("in.theta", target);
    ASSERT_TRUE(drag.ok()) << drag.status().message();
    ASSERT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
    const std::vector<Mat4>& q = session->current()->poses;
    const Mat4& input = q[1];
    const Mat4& output = q[2];
    // Each shaft only turns on its axis (its revolute), by these angles since the start.
    const Eigen::Matrix3d turn_in = input.block<3, 3>(0, 0) * input0.block<3, 3>(0, 0).transpose();
    const Eigen::Matrix3d turn_out = output.block<3, 3>(0, 0) * output0.block<3, 3>(0, 0).transpose();
    EXPECT_LT((turn_in * u - u).norm(), 1e-9);
    EXPECT_LT((turn_out * w - w).norm(), 1e-9);
    EXPECT_LT((input.block<3, 1>(0, 3) - input0.block<3, 1>(0, 3)).norm(), length_tolerance);
    EXPECT_LT((output.block<3, 1>(0, 3) - output0.block<3, 1>(0, 3)).norm(), length_tolerance);
    const double phi_in = TurnAbout(turn_in, u);
    const double phi_out = TurnAbout(turn_out, w);
    EXPECT_NEAR(Wrapped(phi_in - (target - in0)), 0.0, 1e-9);
    // Homokinetic: the output turns about its own direction w = −z_J as the input about u.
    EXPECT_NEAR(Wrapped(phi_out - phi_in), 0.0, 1e-9);
    // The joint's own equations on the poses: J's origin = I's, x_I·y_J + y_I·x_J = 0.
    const Mat4 i = input * FrameI(s), j = output * FrameJ(s);
    EXPECT_LT((i.block<3, 1>(0, 3) - centre).norm(), length_tolerance);
    EXPECT_LT((j.block<3, 1>(0, 3) - i.block<3, 1>(0, 3)).norm(), length_tolerance);
    const Eigen::Vector3d x_i = i.block<3, 1>(0, 0), y_i = i.block<3, 1>(0, 1);
    const Eigen::Vector3d x_j = j.block<3, 1>(0, 0), y_j = j.block<3, 1>(0, 1);
    EXPECT_NEAR(x_i.dot(y_j) + y_i.dot(x_j), 0.0, 1e-9);
  }
}

TEST(ConstantVelocitySessionTest, TheOutputShaftTurnsAsTheInputAtEveryBend) {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> bend(0.05, 2.6);  // short of folded back (π)
  for (const double b : {0.0, kPi / 6, kPi / 2, bend(rng)}) {
    for (const double size : {1e-3, 1.0, 1e3}) {
      Shafts s;
      s.bend = b;
      s.size = size;
      s.world = RandomRigid(rng);
      s.world.block<3, 1>(0, 3) *= size;
      s.other_sheet = (rng() % 2) == 1;
      ExpectHomokinetic(s, rng);
    }
  }
}

}  // namespace
}  // namespace constraint
