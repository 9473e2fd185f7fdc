// Compound joints in the STEP joints file (README, "STEP assemblies"; "Assembly form",
// compound joints): parts in memory, a perpendicular joint and a ball by frames, solved
// at the parts' placement; the solved pose holds the joint (plain matrices), and the
// virtual bodies have no part. A constant-velocity joint brings its coupling.
#include <gtest/gtest.h>

#ifdef CONSTRAINT_HAVE_STEP

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "constraint/pipeline/solve_mechanism.h"
#include "constraint/step/joint_file.h"
#include "constraint/step/step_mechanism.h"
#include "constraint/step/step_reader.h"

namespace constraint::step {
namespace {

StepAssembly TwoParts(const Eigen::Matrix4d& arm) {
  StepAssembly step;
  step.source = "two.stp";
  StepPart ground, part;
  ground.name = ground.product = ground.path = "base";
  part.name = part.product = part.path = "arm";
  part.placement = arm;
  step.parts = {ground, part};
  return step;
}

TEST(StepCompoundTest, APerpendicularJointByFramesHoldsAtTheSolvedPose) {
  // The arm turned a quarter about the world x: its z horizontal, perpendicular to the
  // base's z (each side's frame is its part's own: a side with no frame would take the
  // other's, which the placement puts parallel). The ball at the arm's point (1, 0, 0), at the
  // base's (1.2, 0, 0).
  Eigen::Matrix4d arm = Eigen::Matrix4d::Identity();
  arm(1, 1) = 0, arm(1, 2) = -1, arm(2, 1) = 1, arm(2, 2) = 0;
  arm(0, 3) = 0.2;
  const StepAssembly step = TwoParts(arm);
  const std::string text = R"({"format": "constraint-step-joints/1", "fixed": ["base"], "joints": [
      {"name": "perp", "type": "perpendicular", "a": {"part": "base", "frame": {}},
       "b": {"part": "arm", "frame": {"z": [0, 0, 1]}}, "range": [-5, 5]},
      {"name": "ball", "type": "spherical", "a": {"part": "base", "frame": {"origin": [1.2, 0, 0]}},
       "b": {"part": "arm", "frame": {"origin": [1, 0, 0]}}}]})";
  const StatusOr<JointFile> file = ParseJointFile(text, "j.json", step);
  ASSERT_TRUE(file.ok()) << file.status().message();
  const StatusOr<StepMechanism> m = MakeStepMechanism(step, file->joints, file->fixed_parts);
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->assembly.bodies().size(), 4u);  // base, arm, the chain's two links
  EXPECT_EQ(m->body_parts[2], -1);
  EXPECT_EQ(m->poses.size(), 4u);
  const Problem p = ToProblem(step, *m);
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  ASSERT_EQ(report->parts.size(), 1u);
  ASSERT_FALSE(report->parts[0].modes.empty());
  const Eigen::Matrix4d solved = report->assembly->configurations[0].poses[1];
  EXPECT_NEAR(solved(2, 2), 0.0, 1e-9);  // z_base · z_arm
  EXPECT_LT((solved * Eigen::Vector4d(1, 0, 0, 1) - Eigen::Vector4d(1.2, 0, 0, 1)).norm(), 1e-9);
  EXPECT_EQ(report->solutions.dimension, 2);  // 5 freedoms less the ball's 3
  // The parts' placements written back leave out the virtual bodies.
  const std::vector<Eigen::Matrix4d> placements =
      PartPlacements(step, *m, report->assembly->configurations[0].poses, {});
  ASSERT_EQ(placements.size(), 2u);
  EXPECT_LT((placements[1] - solved).cwiseAbs().maxCoeff(), 1e-12);
}

std::string Digits(double v) { return fmt::format("{:.17g}", v); }

TEST(StepCompoundTest, AConstantVelocityJointBringsItsCouplingAndHoldsAtTheSolvedPose) {
  // The arm on the joint's set, R = Rz(0.5)·Rx(π − 0.8)·Rz(0.5) (OndselSolver's
  // x_I·y_J + y_I·x_J = 0), each side's frame its part's own; the ball at the arm's
  // (1, 0, 0) leaves it no freedom.
  auto turn_z = [](double a) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m(0, 0) = std::cos(a), m(0, 1) = -std::sin(a), m(1, 0) = std::sin(a), m(1, 1) = std::cos(a);
    return m;
  };
  Eigen::Matrix4d tilt = Eigen::Matrix4d::Identity();
  const double b = std::numbers::pi - 0.8;
  tilt(1, 1) = std::cos(b), tilt(1, 2) = -std::sin(b), tilt(2, 1) = std::sin(b), tilt(2, 2) = std::cos(b);
  const Eigen::Matrix4d arm = turn_z(0.5) * tilt * turn_z(0.5);
  const StepAssembly step = TwoParts(arm);
  const Eigen::Vector4d ball = arm * Eigen::Vector4d(1, 0, 0, 1);
  const std::string text = R"({"format": "constraint-step-joints/1", "fixed": ["base"], "joints": [
      {"name": "cv", "type": "constant_velocity", "a": {"part": "base", "frame": {}},
       "b": {"part": "arm", "frame": {}}},
      {"name": "ball", "type": "spherical", "a": {"part": "base", "frame": {"origin": [)" +
                           Digits(ball.x()) + ", " + Digits(ball.y()) + ", " + Digits(ball.z()) + R"(]}},
       "b": {"part": "arm", "frame": {"origin": [1, 0, 0]}}}]})";
  const StatusOr<JointFile> file = ParseJointFile(text, "j.json", step);
  ASSERT_TRUE(file.ok()) << file.status().message();
  const StatusOr<StepMechanism> m = MakeStepMechanism(step, file->joints, file->fixed_parts);
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->assembly.couplings().size(), 1u);
  EXPECT_EQ(m->assembly.couplings()[0].name, "cv/coupling");
  const Problem p = ToProblem(step, *m);
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  ASSERT_TRUE(report->assembly.has_value());
  ASSERT_FALSE(report->assembly->configurations.empty()) << (report->parts.empty() ? "" : report->parts[0].message);
  const Eigen::Matrix4d solved = report->assembly->configurations[0].poses[1];
  const double apart = solved.block<3, 1>(0, 3).norm();
  EXPECT_LT(apart, 1e-9);                                 // J's origin at I's
  EXPECT_NEAR(solved(0, 1) + solved(1, 0), 0.0, 1e-9);    // x_I·y_J + y_I·x_J
  EXPECT_LT((solved * Eigen::Vector4d(1, 0, 0, 1) - ball).norm(), 1e-9);  // the ball
}

TEST(StepCompoundTest, BadNumbersNameTheFileTheJointAndTheField) {
  const StepAssembly step = TwoParts(Eigen::Matrix4d::Identity());
  auto refused = [&](const std::string& joint, const std::string& expected) {
    const std::string text =
        R"({"format": "constraint-step-joints/1", "fixed": ["base"], "joints": [)" + joint + "]}";
    const StatusOr<JointFile> file = ParseJointFile(text, "j.json", step);
    ASSERT_FALSE(file.ok()) << expected;
    EXPECT_NE(file.status().message().find(expected), std::string::npos) << file.status().message();
  };
  refused(R"({"name": "t", "type": "angle", "a": "base", "b": "arm"})", "j.json: joints[0] (t).angle: missing");
  refused(R"({"name": "t", "type": "angle", "angle": 7, "a": "base", "b": "arm"})",
          "j.json: joints[0] (t).angle: must be in [0, π]");
  refused(R"({"name": "t", "type": "distance", "between": "point-point", "distance": -1, "a": "base", "b": "arm"})",
          "j.json: joints[0] (t).distance: must be ≥ 0");
  refused(R"({"name": "t", "type": "parallel", "value": 1, "a": "base", "b": "arm"})",
          "j.json: joints[0] (t).value: unknown field");
}

}  // namespace
}  // namespace constraint::step

#endif  // CONSTRAINT_HAVE_STEP
