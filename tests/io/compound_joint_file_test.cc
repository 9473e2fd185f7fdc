// Compound joints in the assembly form (README, "Assembly form", compound joints): a file
// with an angle joint or a distance and a ball at the body's placement reads into the
// model's chain, solves, and the solved pose holds the joint (plain matrices); each bad
// number is refused with one line naming the file, the joint and the field. A
// constant-velocity joint brings its coupling.
#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

constexpr const char* kFile = "compound.json";

// ground and an arm at `pose`, joined by `joint` (between the two origins' frames) and
// a ball at the arm's point (1, 0, 0).
json Document(const json& joint, const Eigen::Matrix4d& pose) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({pose(r, 0), pose(r, 1), pose(r, 2), pose(r, 3)});
  const Eigen::Vector3d ball = (pose * Eigen::Vector4d(1, 0, 0, 1)).head<3>();
  return json{{"format", "constraint-mechanism/1"},
              {"bodies", {{{"name", "ground"}, {"fixed", true}}, {{"name", "arm"}, {"pose", rows}}}},
              {"joints",
               {joint,
                {{"name", "ball"},
                 {"type", "spherical"},
                 {"body_a", "ground"},
                 {"frame_a", {{"origin", {ball.x(), ball.y(), ball.z()}}}},
                 {"body_b", "arm"},
                 {"frame_b", {{"origin", {1, 0, 0}}}}}}}};
}

json Joint(const std::string& type, json fields) {
  json j = {{"name", "tilt"}, {"type", type}, {"body_a", "ground"}, {"body_b", "arm"}};
  for (auto it = fields.begin(); it != fields.end(); ++it) j[it.key()] = it.value();
  return j;
}

Eigen::Matrix4d RotX(double a) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(1, 1) = std::cos(a), m(1, 2) = -std::sin(a), m(2, 1) = std::sin(a), m(2, 2) = std::cos(a);
  return m;
}

Eigen::Matrix4d SolvedArm(const json& doc, int* dimension) {
  const StatusOr<Problem> p = ParseMechanism(doc.dump(1), kFile);
  EXPECT_TRUE(p.ok()) << p.status().message();
  if (!p.ok()) return Eigen::Matrix4d::Zero();
  EXPECT_EQ(p->placement.size(), p->assembly->bodies().size());
  const StatusOr<SolveReport> report = SolveMechanism(*p, p->solver);
  EXPECT_TRUE(report.ok()) << report.status().message();
  if (!report.ok() || report->assembly->configurations.empty()) return Eigen::Matrix4d::Zero();
  *dimension = report->solutions.dimension;
  return report->assembly->configurations[0].poses[1];
}

TEST(CompoundJointFileTest, AnAngleJointHoldsItsAngleAtTheSolvedPose) {
  for (const double angle : {0.0, 1.0, 1.5707963267948966, 3.141592653589793}) {
    SCOPED_TRACE(angle);
    int dimension = -1;
    const Eigen::Matrix4d arm =
        SolvedArm(Document(Joint("angle", {{"angle", angle}, {"range", {-10, 10}}}), RotX(angle)), &dimension);
    EXPECT_NEAR(arm(2, 2), std::cos(angle), 1e-9);  // z_ground · z_arm
    EXPECT_LT((arm * Eigen::Vector4d(1, 0, 0, 1) - RotX(angle) * Eigen::Vector4d(1, 0, 0, 1)).norm(), 1e-9);
    // 5 freedoms (4 at 0 and π) less the ball's 3.
    EXPECT_EQ(dimension, angle == 0.0 || angle == 3.141592653589793 ? 1 : 2);
  }
}

TEST(CompoundJointFileTest, DistancesHoldAtTheSolvedPose) {
  Eigen::Matrix4d lifted = Eigen::Matrix4d::Identity();
  lifted(2, 3) = 0.5;
  int dimension = -1;
  Eigen::Matrix4d arm = SolvedArm(
      Document(Joint("distance", {{"between", "point-plane"}, {"distance", 0.5}, {"range", {-10, 10}}}), lifted),
      &dimension);
  EXPECT_NEAR(arm(2, 3), 0.5, 1e-9);
  EXPECT_EQ(dimension, 2);
  arm = SolvedArm(Document(Joint("distance", {{"between", "point-point"}, {"distance", 0.5}}), lifted), &dimension);
  EXPECT_NEAR((arm.block<3, 1>(0, 3).norm()), 0.5, 1e-9);
  EXPECT_EQ(dimension, 2);
  arm = SolvedArm(Document(Joint("distance", {{"between", "plane-plane"}, {"distance", 0.5}, {"range", {-10, 10}}}),
                           lifted),
                  &dimension);
  EXPECT_NEAR(arm(2, 3), 0.5, 1e-9);
  EXPECT_NEAR(arm(2, 2), 1.0, 1e-9);
  EXPECT_EQ(dimension, 1);  // 3 freedoms less the ball's 3, but the turn about the vertical through the ball stays
}

TEST(CompoundJointFileTest, AConstantVelocityJointCarriesItsCouplingAndHoldsAtTheSolvedPose) {
  // The arm on the joint's set (Rz(α)·Rx(β)·Rz(α), OndselSolver's x_I·y_J + y_I·x_J = 0),
  // bent by π − β = 0.8 from straight; the ball at (1, 0, 0) leaves it no freedom.
  auto turn_z = [](double a) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m(0, 0) = std::cos(a), m(0, 1) = -std::sin(a), m(1, 0) = std::sin(a), m(1, 1) = std::cos(a);
    return m;
  };
  const Eigen::Matrix4d placed = turn_z(0.5) * RotX(3.141592653589793 - 0.8) * turn_z(0.5);
  const json doc = Document(Joint("constant_velocity", json::object()), placed);
  const StatusOr<Problem> p = ParseMechanism(doc.dump(1), kFile);
  ASSERT_TRUE(p.ok()) << p.status().message();
  ASSERT_EQ(p->assembly->couplings().size(), 1u);
  EXPECT_EQ(p->assembly->couplings()[0].name, "tilt/coupling");
  int dimension = -1;
  const Eigen::Matrix4d arm = SolvedArm(doc, &dimension);
  EXPECT_EQ(dimension, 0);
  const double apart = arm.block<3, 1>(0, 3).norm();
  EXPECT_LT(apart, 1e-9);                                 // J's origin at I's
  EXPECT_NEAR(arm(0, 1) + arm(1, 0), 0.0, 1e-9);          // x_I·y_J + y_I·x_J
  EXPECT_LT((arm - placed).cwiseAbs().maxCoeff(), 1e-9);  // where it was placed
}

TEST(CompoundJointFileTest, ChainsAddTheirVirtualBodiesAfterTheFilesWithPoses) {
  const StatusOr<Problem> p =
      ParseMechanism(Document(Joint("perpendicular", {{"range", {-10, 10}}}), RotX(1.5707963267948966)).dump(), kFile);
  ASSERT_TRUE(p.ok()) << p.status().message();
  const std::vector<Body>& bodies = p->assembly->bodies();
  ASSERT_EQ(bodies.size(), 4u);
  EXPECT_EQ(bodies[2].name, "tilt/link1");
  EXPECT_EQ(bodies[3].name, "tilt/link2");
  EXPECT_EQ(p->placement.size(), 4u);
  EXPECT_TRUE(p->assembly->FindJoint("tilt/I").has_value());
  EXPECT_TRUE(p->assembly->FindJoint("tilt/J").has_value());
}

TEST(CompoundJointFileTest, BadNumbersAreOneLineNamingFileJointAndField) {
  const Eigen::Matrix4d id = Eigen::Matrix4d::Identity();
  auto refused = [&](const json& joint, const std::string& expected) {
    const StatusOr<Problem> p = ParseMechanism(Document(joint, id).dump(), kFile);
    ASSERT_FALSE(p.ok()) << expected;
    EXPECT_THAT(p.status().message(), HasSubstr(expected));
    EXPECT_EQ(p.status().message().rfind(std::string(kFile) + ": ", 0), 0u) << p.status().message();
    EXPECT_EQ(p.status().message().find('\n'), std::string::npos);
  };
  refused(Joint("angle", {{"range", {-1, 1}}}), "joints[0] (tilt).angle: missing");
  refused(Joint("angle", {{"angle", 3.5}, {"range", {-1, 1}}}), "joints[0] (tilt).angle: must be in [0, π]");
  refused(Joint("angle", {{"angle", -0.1}, {"range", {-1, 1}}}), "joints[0] (tilt).angle: must be in [0, π]");
  refused(Joint("sph_sph", {}), "joints[0] (tilt).distance: missing");
  refused(Joint("sph_sph", {{"distance", -2}}), "joints[0] (tilt).distance: must be ≥ 0, got -2");
  refused(Joint("distance", {{"distance", 1}}), "joints[0] (tilt).between: missing (one of point-point");
  refused(Joint("distance", {{"between", "point-curve"}, {"distance", 1}}),
          "joints[0] (tilt).between: unknown \"point-curve\"");
  refused(Joint("distance", {{"between", "point-plane"}, {"distance", -1}, {"range", {-1, 1}}}),
          "joints[0] (tilt).distance: must be ≥ 0");
  refused(Joint("parallel", {}), "joints[0] (tilt).range: missing: a parallel joint slides");
  refused(Joint("parallel", {{"range", {-1, 1}}, {"value", 0.2}}), "joints[0] (tilt).value: unknown field");
  refused(Joint("parallel", {{"range", {-1, 1}}, {"angle", 0.2}}), "joints[0] (tilt).angle: unknown field");
  refused(Joint("gear", {}), "joints[0] (tilt).type: unknown joint type \"gear\"");
}

}  // namespace
}  // namespace constraint
