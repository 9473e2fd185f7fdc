// Couplings in the STEP joints file (README, "STEP assemblies"; "Couplings"): parts in
// memory, two gears on hinges to the base, read with the assembly form's coupling
// fields and solved at the parts' placement. The wheel's expected pose is the plain 4×4
// product of the coupling's relation, θ_W = ratio·θ_P + offset.
#include <gtest/gtest.h>

#ifdef CONSTRAINT_HAVE_STEP

#include <cmath>
#include <string>

#include "../model/motion_matrices.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "constraint/step/joint_file.h"
#include "constraint/step/step_mechanism.h"
#include "constraint/step/step_reader.h"

namespace constraint::step {
namespace {

using constraint::testing::Mat4;
using constraint::testing::RotZ;
using constraint::testing::Trans;

// The base, a pinion turned by 0.3 about its pivot at the origin, a wheel turned by 0.5
// about its pivot at (3, 0, 0).
StepAssembly Gears() {
  StepAssembly step;
  step.source = "gears.stp";
  StepPart base, pinion, wheel;
  base.name = base.product = base.path = "base";
  pinion.name = pinion.product = pinion.path = "pinion";
  pinion.placement = RotZ(0.3);
  wheel.name = wheel.product = wheel.path = "wheel";
  wheel.placement = Trans(3, 0, 0) * RotZ(0.5);
  step.parts = {base, pinion, wheel};
  return step;
}

// Each side's frame its part's own, so that a hinge's angle is its part's turn.
std::string JointsFile(const std::string& couplings) {
  return R"({"format": "constraint-step-joints/1", "fixed": ["base"], "joints": [
      {"name": "P", "type": "revolute", "a": {"part": "base", "frame": {}},
       "b": {"part": "pinion", "frame": {}}},
      {"name": "W", "type": "revolute", "a": {"part": "base", "frame": {"origin": [3, 0, 0]}},
       "b": {"part": "wheel", "frame": {}}}],
    "couplings": [)" + couplings + "]}";
}

TEST(StepCouplingTest, AGearCouplingTurnsTheWheelByTheRatio) {
  const StepAssembly step = Gears();
  const double ratio = -2.0, offset = 0.1;
  const StatusOr<JointFile> file = ParseJointFile(
      JointsFile(R"({"name": "mesh", "kind": "gear", "joint_a": "P", "joint_b": "W", "ratio": -2, "offset": 0.1})"),
      "j.json", step);
  ASSERT_TRUE(file.ok()) << file.status().message();
  ASSERT_EQ(file->couplings.size(), 1u);
  const StatusOr<StepMechanism> m = MakeStepMechanism(step, file->joints, file->fixed_parts, file->couplings);
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->assembly.couplings().size(), 1u);
  const Problem p = ToProblem(step, *m);
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  ASSERT_TRUE(report->assembly && !report->assembly->configurations.empty());
  const std::vector<Eigen::Matrix4d>& poses = report->assembly->configurations[0].poses;
  const std::vector<Eigen::Matrix4d> placements = PartPlacements(step, *m, poses, {});
  ASSERT_EQ(placements.size(), 3u);
  // The pinion stays where the file has it; the wheel follows the mesh.
  EXPECT_LT((placements[1] - RotZ(0.3)).cwiseAbs().maxCoeff(), 1e-9);
  const Mat4 wheel = Trans(3, 0, 0) * RotZ(ratio * 0.3 + offset);
  EXPECT_LT((placements[2] - wheel).cwiseAbs().maxCoeff(), 1e-9) << placements[2];
}

TEST(StepCouplingTest, WithoutAnOffsetThePlacementKeepsBothGears) {
  const StepAssembly step = Gears();
  const StatusOr<JointFile> file = ParseJointFile(
      JointsFile(R"({"name": "mesh", "kind": "gear", "joint_a": "P", "variable_a": "theta", "joint_b": "W", "ratio": -2})"),
      "j.json", step);
  ASSERT_TRUE(file.ok()) << file.status().message();
  const StatusOr<StepMechanism> m = MakeStepMechanism(step, file->joints, file->fixed_parts, file->couplings);
  ASSERT_TRUE(m.ok()) << m.status().message();
  const Problem p = ToProblem(step, *m);
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  const std::vector<Eigen::Matrix4d> placements =
      PartPlacements(step, *m, report->assembly->configurations[0].poses, {});
  EXPECT_LT((placements[2] - Trans(3, 0, 0) * RotZ(0.5)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(StepCouplingTest, BadCouplingsAreOneLineErrorsNamingTheCouplingAndTheField) {
  const StepAssembly step = Gears();
  // A joint the file does not have: named when the mechanism is built, as the builder
  // names it for the assembly form.
  const StatusOr<JointFile> file = ParseJointFile(
      JointsFile(R"({"name": "mesh", "kind": "gear", "joint_a": "P", "joint_b": "Wx", "ratio": -2})"), "j.json", step);
  ASSERT_TRUE(file.ok()) << file.status().message();
  const StatusOr<StepMechanism> m = MakeStepMechanism(step, file->joints, file->fixed_parts, file->couplings);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(), "coupling 'mesh': joint_b: no joint named 'Wx'");
  auto refused = [&](const std::string& coupling, const std::string& expected) {
    const StatusOr<JointFile> bad = ParseJointFile(JointsFile(coupling), "j.json", step);
    ASSERT_FALSE(bad.ok()) << expected;
    EXPECT_EQ(bad.status().message().rfind(expected, 0), 0u) << bad.status().message();
    EXPECT_EQ(bad.status().message().find('\n'), std::string::npos);
  };
  refused(R"({"name": "mesh", "kind": "worm", "joint_a": "P", "joint_b": "W", "ratio": -2})",
          "j.json: couplings[0] (mesh).kind: unknown coupling kind \"worm\"");
  refused(R"({"name": "mesh", "kind": "gear", "joint_a": "P", "joint_b": "W", "variable_b": "d", "ratio": -2})",
          "j.json: couplings[0] (mesh).variable_b: the revolute joint 'W' has no variable \"d\"");
  refused(R"({"name": "mesh", "kind": "gear", "joint_a": "P", "joint_b": "W"})", "j.json: couplings[0] (mesh).ratio");
  refused(R"({"name": "mesh", "kind": "gear", "joint_a": "P", "joint_b": "W", "ratio": -2, "ratoi": 1})",
          "j.json: couplings[0].ratoi: unknown field");
}

}  // namespace
}  // namespace constraint::step

#endif  // CONSTRAINT_HAVE_STEP
