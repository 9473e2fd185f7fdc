// The .asmt joints the model's compound chains carry (compound_joint.h; README, "FreeCAD
// assembly files"): Angle, ParallelAxes, Perpendicular, NoRotation and LineInPlane, each
// with a ball at the same markers (a loop), solved at the file's placement; the solved
// poses satisfy OndselSolver's definition computed on plain matrices; the
// constant-velocity joint as its chain and coupling. The cams are refused by name with
// the reason.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "constraint/analyze/placement.h"
#include "constraint/asmt/asmt_file.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "plugins/asmt_minimal_file.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
using testing::MinimalFile;
using testing::Turn;

// A ball at the same two markers as the file's joint J.
const char kBall[] =
    "\t\t\tSphericalJoint\n\t\t\t\tName\n\t\t\t\t\tB\n\t\t\t\tMarkerI\n\t\t\t\t\t/A/M\n"
    "\t\t\t\tMarkerJ\n\t\t\t\t\t/A/P/M\n";

struct Solved {
  AsmtFile file;
  Eigen::Matrix4d part;  // the part's solved pose (the ground marker is the world frame)
  int dimension = -1;
};

std::optional<Solved> SolveMinimal(const std::string& type, const Eigen::Matrix3d& rotation,
                                   const std::string& fields) {
  StatusOr<AsmtFile> f = ParseAsmt(MinimalFile(type, "0\t0\t0", rotation, fields + kBall), "m.asmt");
  EXPECT_TRUE(f.ok()) << f.status().message();
  if (!f.ok()) return std::nullopt;
  // The placement closes every produced joint (the virtual bodies sit on their chain).
  const std::vector<double> q = JointValuesFromPlacements(f->assembly, f->placements);
  size_t k = 0;
  for (size_t j = 0; j < f->assembly.joints().size(); ++j) {
    const Joint& joint = f->assembly.joints()[j];
    const size_t n = JointVariables(joint.type).size();
    const Eigen::Matrix4d want = f->placements[static_cast<size_t>(f->assembly.BodyA(static_cast<int>(j)))].inverse() *
                                 f->placements[static_cast<size_t>(f->assembly.BodyB(static_cast<int>(j)))];
    const Eigen::Matrix4d got = JointTransform(joint, std::span<const double>(q).subspan(k, n));
    EXPECT_LT((want - got).cwiseAbs().maxCoeff(), 1e-9) << joint.name;
    k += n;
  }
  const Problem p = ToProblem(*f);
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  EXPECT_TRUE(report.ok()) << report.status().message();
  if (!report.ok() || !report->assembly || report->assembly->configurations.empty()) return std::nullopt;
  const std::optional<int> part = f->assembly.FindBody("P");
  EXPECT_TRUE(part.has_value());
  if (!part) return std::nullopt;
  return Solved{*f, report->assembly->configurations[0].poses[static_cast<size_t>(*part)],
                report->solutions.dimension};
}

TEST(AsmtCompoundTest, AxisJointsHoldOndselSolversDefinitionAtTheSolvedPose) {
  const Eigen::Vector3d tilt_axis(1, 2, 0.5);
  struct Case {
    std::string type, fields;
    Eigen::Matrix3d rotation;
    double expected_dot;  // z_I · z_J, NaN for "±1"
    int dimension;        // the joint's freedoms and the ball's 3 conditions
  };
  const double nan = std::nan("");
  const std::vector<Case> cases = {
      {"AngleJoint", "\t\t\t\ttheIzJz\n\t\t\t\t\t1.1\n", Turn(1.1, tilt_axis.cross(Eigen::Vector3d::UnitZ())), std::cos(1.1), 2},
      // OndselSolver holds cos(theIzJz): −1.1 is the same angle.
      {"AngleJoint", "\t\t\t\ttheIzJz\n\t\t\t\t\t-1.1\n", Turn(1.1, Eigen::Vector3d::UnitX()), std::cos(1.1), 2},
      {"AngleJoint", "\t\t\t\ttheIzJz\n\t\t\t\t\t0\n", Turn(0.7, Eigen::Vector3d::UnitZ()), 1.0, 1},
      {"AngleJoint", "\t\t\t\ttheIzJz\n\t\t\t\t\t3.141592653589793\n", Turn(kPi, Eigen::Vector3d::UnitX()), -1.0, 1},
      {"ParallelAxesJoint", "", Turn(0.4, Eigen::Vector3d::UnitZ()), nan, 1},
      {"ParallelAxesJoint", "", Turn(kPi, tilt_axis.cross(Eigen::Vector3d::UnitZ())), nan, 1},
      {"PerpendicularJoint", "", Turn(kPi / 2, tilt_axis.cross(Eigen::Vector3d::UnitZ())), 0.0, 2},
      {"NoRotationJoint", "", Turn(kPi, Eigen::Vector3d::UnitY()), nan, 0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.type + " " + c.fields);
    const std::optional<Solved> s = SolveMinimal(c.type, c.rotation, c.fields);
    ASSERT_TRUE(s.has_value());
    const double dot = s->part(2, 2);  // z_I is the world z
    if (std::isnan(c.expected_dot)) {
      EXPECT_NEAR(std::abs(dot), 1.0, 1e-9);
    } else {
      EXPECT_NEAR(dot, c.expected_dot, 1e-9);
    }
    if (c.type == "NoRotationJoint") {
      const Eigen::Matrix3d r = s->part.block<3, 3>(0, 0);
      EXPECT_LT((r - c.rotation).cwiseAbs().maxCoeff(), 1e-9);  // the placement's half turn
    }
    EXPECT_LT((s->part.block<3, 1>(0, 3).norm()), 1e-9);  // the ball
    EXPECT_EQ(s->dimension, c.dimension);
    EXPECT_TRUE(s->file.warnings.empty()) << s->file.warnings.front();
  }
}

TEST(AsmtCompoundTest, LineInPlaneKeepsTheLineInThePlaneAtTheOffset) {
  // The part's origin at height 0.25 with its z horizontal; the ball is at another
  // marker pair here, so the file gets its own placement.
  const Eigen::Matrix3d r = Turn(kPi / 2, Eigen::Vector3d(1, 1, 0));
  StatusOr<AsmtFile> f = ParseAsmt(
      MinimalFile("LineInPlaneJoint", "0.5\t-0.3\t0.25", r, "\t\t\t\toffset\n\t\t\t\t\t0.25\n"), "m.asmt");
  ASSERT_TRUE(f.ok()) << f.status().message();
  const Joint& first = f->assembly.joints()[0];
  EXPECT_EQ(first.name, "J/I");
  EXPECT_EQ(first.type, JointType::kPlanar);
  ASSERT_EQ(f->assembly.joints().size(), 2u);
  // Through the chain at any values, J's origin stays at height 0.25 with z_J horizontal.
  const Joint& second = f->assembly.joints()[1];
  for (const double a : {-2.0, 0.3, 1.7}) {
    const std::vector<double> q1 = {a, 0.4 * a, -0.2}, q2 = {2 * a};
    const Eigen::Matrix4d m = JointTransform(first, q1) * JointTransform(second, q2);
    EXPECT_NEAR(m(2, 3), 0.25, 1e-12);
    EXPECT_NEAR(m(2, 2), 0.0, 1e-12);
  }
}

TEST(AsmtCompoundTest, MotionsDriveTheVariableThatIsTheirMotionOrAreNotApplied) {
  const std::string slide =
      "\t\t\tTranslationalMotion\n\t\t\t\tName\n\t\t\t\t\tM\n\t\t\t\tMotionJoint\n"
      "\t\t\t\t\t/A/J\n\t\t\t\tTranslationZ\n\t\t\t\t\t0.75\n";
  const std::string turn =
      "\t\t\tRotationalMotion\n\t\t\t\tName\n\t\t\t\t\tM\n\t\t\t\tMotionJoint\n"
      "\t\t\t\t\t/A/J\n\t\t\t\tRotationZ\n\t\t\t\t\t0.25\n";
  // Parallel axes: the slide along z_I is the chain's prismatic, the turn about z_I its
  // planar's angle.
  StatusOr<AsmtFile> f = ParseAsmt(MinimalFile("ParallelAxesJoint", "0\t0\t0", Eigen::Matrix3d::Identity(), "", slide), "m.asmt");
  ASSERT_TRUE(f.ok()) << f.status().message();
  const std::optional<int> j = f->assembly.FindJoint("J/J");
  ASSERT_TRUE(j.has_value());
  EXPECT_EQ(f->assembly.joints()[static_cast<size_t>(*j)].setting(0).value, 0.75);
  f = ParseAsmt(MinimalFile("ParallelAxesJoint", "0\t0\t0", Eigen::Matrix3d::Identity(), "", turn), "m.asmt");
  ASSERT_TRUE(f.ok()) << f.status().message();
  EXPECT_EQ(f->assembly.joints()[static_cast<size_t>(*f->assembly.FindJoint("J/I"))].setting(0).value, 0.25);
  // An angle joint's chain has no variable that is J's turn about z_I: not applied, said.
  f = ParseAsmt(MinimalFile("AngleJoint", "0\t0\t0", Eigen::Matrix3d::Identity(), "\t\t\t\ttheIzJz\n\t\t\t\t\t0.5\n", turn), "m.asmt");
  ASSERT_TRUE(f.ok()) << f.status().message();
  for (const Joint& joint : f->assembly.joints()) {
    for (size_t v = 0; v < joint.variables.size(); ++v) EXPECT_FALSE(joint.setting(v).value.has_value()) << joint.name;
  }
  ASSERT_EQ(f->warnings.size(), 1u);
  EXPECT_NE(f->warnings[0].find("cannot drive joint 'J' (AngleJoint)"), std::string::npos) << f->warnings[0];
}

// OndselSolver's ConstantVelocityJoint: J's origin at I's, x_I·y_J + y_I·x_J = 0.
double ConstantVelocityResidual(const Eigen::Matrix4d& wi, const Eigen::Matrix4d& wj) {
  const double apart = (wj.block<3, 1>(0, 3) - wi.block<3, 1>(0, 3)).norm();
  const double axes = wi.block<3, 1>(0, 0).dot(wj.block<3, 1>(0, 1)) + wi.block<3, 1>(0, 1).dot(wj.block<3, 1>(0, 0));
  return std::max(apart, std::abs(axes));
}

TEST(AsmtCompoundTest, ConstantVelocityJointAssemblesAsItsChainAndCoupling) {
  // Straight (z_J = −z_I) with parallel axes at the same markers: rigid, one mode, a
  // square system (7 unknowns: 6 closure conditions and the coupling), certified.
  const std::string parallel =
      "\t\t\tParallelAxesJoint\n\t\t\t\tName\n\t\t\t\t\tQ\n\t\t\t\tMarkerI\n\t\t\t\t\t/A/M\n"
      "\t\t\t\tMarkerJ\n\t\t\t\t\t/A/P/M\n";
  const Eigen::Matrix3d straight = Turn(kPi, Eigen::Vector3d::UnitX()) * Turn(0.4, Eigen::Vector3d::UnitZ());
  StatusOr<AsmtFile> f =
      ParseAsmt(MinimalFile("ConstantVelocityJoint", "0\t0\t0", straight, parallel), "cv.asmt");
  ASSERT_TRUE(f.ok()) << f.status().message();
  ASSERT_EQ(f->assembly.couplings().size(), 1u);
  EXPECT_EQ(f->assembly.couplings()[0].name, "J/coupling");
  EXPECT_TRUE(f->assembly.FindJoint("J/I").has_value());
  Problem p = ToProblem(*f);
  StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  ASSERT_EQ(report->parts.size(), 1u);
  ASSERT_EQ(report->parts[0].modes.size(), 1u);
  EXPECT_TRUE(report->parts[0].modes[0].certified);
  Eigen::Matrix4d part = report->assembly->configurations[0].poses[1];
  EXPECT_LT(ConstantVelocityResidual(Eigen::Matrix4d::Identity(), part), 1e-9);
  EXPECT_NEAR(part(2, 2), -1.0, 1e-9);

  // Bent by 1.1 rad and shown a little off the joint's set: on no loop, so held where
  // the placement shows it, with the coupled turn following; the pose is on the set.
  const Eigen::Matrix3d bent = Turn(0.3, Eigen::Vector3d::UnitZ()) * Turn(kPi - 1.1, Eigen::Vector3d::UnitX()) *
                               Turn(0.3 + 1e-3, Eigen::Vector3d::UnitZ());
  f = ParseAsmt(MinimalFile("ConstantVelocityJoint", "0\t0\t0", bent), "cv.asmt");
  ASSERT_TRUE(f.ok()) << f.status().message();
  p = ToProblem(*f);
  report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  part = report->assembly->configurations[0].poses[1];
  EXPECT_LT(ConstantVelocityResidual(Eigen::Matrix4d::Identity(), part), 1e-9);
  EXPECT_LT((part.block<3, 3>(0, 0) - bent).cwiseAbs().maxCoeff(), 1e-2);  // near where it was shown
}

TEST(AsmtCompoundTest, CamsAreRefusedByNameWithTheReason) {
  StatusOr<AsmtFile> f = ParseAsmt(MinimalFile("CurveCurveContactJoint", "0\t0\t0", Eigen::Matrix3d::Identity()), "cam.asmt");
  ASSERT_FALSE(f.ok());
  const std::string& m = f.status().message();
  EXPECT_EQ(m.rfind("cam.asmt: ", 0), 0u) << m;
  EXPECT_NE(m.find("'J' (CurveCurveContactJoint, a cam: a contact between two curves is not a lower pair"),
            std::string::npos)
      << m;
  EXPECT_EQ(m.find('\n'), std::string::npos);
}

TEST(AsmtCompoundTest, BadAngleOrDistanceNamesFileJointAndField) {
  StatusOr<AsmtFile> f = ParseAsmt(
      MinimalFile("AngleJoint", "0\t0\t0", Eigen::Matrix3d::Identity(), "\t\t\t\ttheIzJz\n\t\t\t\t\tx\n"), "bad.asmt");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().message().rfind("bad.asmt: ", 0), 0u) << f.status().message();
  EXPECT_NE(f.status().message().find("joint 'J'"), std::string::npos) << f.status().message();
  EXPECT_NE(f.status().message().find("theIzJz"), std::string::npos) << f.status().message();
}

}  // namespace
}  // namespace constraint
