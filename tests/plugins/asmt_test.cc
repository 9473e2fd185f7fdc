// The OndselSolver (.asmt) reader: every sample loads or is refused by name, the file's
// placement closes the joints it declares, the mode nearest it reproduces it, the
// compound joints keep OndselSolver's definitions, and no input crashes the reader.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "constraint/asmt/asmt_file.h"
#include "constraint/asmt/asmt_reader.h"
#include "constraint/host/assembly_session.h"
#include "constraint/analyze/placement.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "plugins/asmt_minimal_file.h"
#include "test_support.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
using testing::MinimalFile;
using testing::Turn;

std::string Sample(const std::string& name) { return testing::DataPath("asmt/" + name); }

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

AsmtFile Load(const std::string& name, const AsmtReadOptions& options = {}) {
  StatusOr<AsmtFile> file = ReadAsmtFile(Sample(name), options);
  EXPECT_TRUE(file.ok()) << file.status().message();
  return file.ok() ? file.value() : AsmtFile{};
}

Eigen::Matrix4d Inverse(const Eigen::Matrix4d& t) {
  Eigen::Matrix4d inv = Eigen::Matrix4d::Identity();
  inv.block<3, 3>(0, 0) = t.block<3, 3>(0, 0).transpose();
  inv.block<3, 1>(0, 3) = -inv.block<3, 3>(0, 0) * t.block<3, 1>(0, 3);
  return inv;
}

// F_a⁻¹ X_a⁻¹ X_b F_b for joint j in the placement: the joint's motion M(q) if the
// placement satisfies it.
Eigen::Matrix4d Relative(const AsmtFile& f, size_t j) {
  const Joint& joint = f.assembly.joints()[j];
  const Eigen::Matrix4d xa =
      f.placements[static_cast<size_t>(f.assembly.BodyA(static_cast<int>(j)))];
  const Eigen::Matrix4d xb =
      f.placements[static_cast<size_t>(f.assembly.BodyB(static_cast<int>(j)))];
  return Inverse(xa * joint.frame_a.Transform()) * xb * joint.frame_b.Transform();
}

double MaxPoseDifference(const std::vector<Eigen::Matrix4d>& a,
                         const std::vector<Eigen::Matrix4d>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    d = std::max(d, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return a.size() == b.size() ? d : 1e300;
}

const char* kSamples[] = {"CylSphJt.asmt",         "RevCylJt.asmt",     "RevRevJt.asmt",
                          "SphSphJt.asmt",         "cirpendu.asmt",     "crank_slider.asmt",
                          "dragCrankSlider.asmt",  "fixplnplnpln.asmt", "fourbar.asmt",
                          "limits.asmt",           "part32.asmt",       "piston.asmt",
                          "pistonWithLimits.asmt", "rackPinion.asmt"};

TEST(AsmtTest, EverySampleLoadsOrIsRefusedNamingTheUnsupportedJoint) {
  for (const char* name : kSamples) {
    SCOPED_TRACE(name);
    StatusOr<AsmtFile> file = ReadAsmtFile(Sample(name));
    ASSERT_TRUE(file.ok()) << file.status().message();
    EXPECT_EQ(file->placements.size(), file->assembly.bodies().size());
    EXPECT_TRUE(file->assembly.bodies()[0].fixed);
  }
}

// rackPinion.asmt with its coupling turned into a joint type that is not mapped (a cam,
// CurveCurveContactJoint), for the refusal and skip tests.
std::string WithUnsupportedJoint(const testing::ScratchDir& dir) {
  std::ifstream in(Sample("rackPinion.asmt"));
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string from = "\t\t\tRackPinionJoint\n";
  s.replace(s.find(from), from.size(), "\t\t\tCurveCurveContactJoint\n");
  return dir.Write("unsupported.asmt", s);
}

TEST(AsmtTest, AnUnsupportedJointIsRefusedByNameOnOneLine) {
  testing::ScratchDir dir;
  const std::string path = WithUnsupportedJoint(dir);
  StatusOr<AsmtFile> file = ReadAsmtFile(path);
  ASSERT_FALSE(file.ok());
  const std::string& m = file.status().message();
  EXPECT_NE(m.find(path + ": "), std::string::npos) << m;
  EXPECT_NE(m.find("'rackPinion#RackPinion' (CurveCurveContactJoint, a cam"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(AsmtTest, SkippingUnsupportedJointsWarnsForEachByName) {
  testing::ScratchDir dir;
  AsmtReadOptions options;
  options.skip_unsupported_joints = true;
  StatusOr<AsmtFile> read = ReadAsmtFile(WithUnsupportedJoint(dir), options);
  ASSERT_TRUE(read.ok()) << read.status().message();
  const AsmtFile& f = *read;
  EXPECT_EQ(f.assembly.joints().size(), 5u);  // the grounding, three revolutes, the slider
  bool named = false;
  for (const std::string& w : f.warnings)
    named |= w.find("'rackPinion#RackPinion'") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_FALSE(f.assembly.FindJoint("rackPinion#RackPinion").has_value());
  EXPECT_TRUE(f.assembly.couplings().empty());
}

TEST(AsmtTest, RackPinionCouplesThePinionsRevoluteToTheRacksSlider) {
  const AsmtFile f = Load("rackPinion.asmt");
  ASSERT_EQ(f.assembly.couplings().size(), 1u);
  const Coupling& c = f.assembly.couplings()[0];
  EXPECT_EQ(c.name, "rackPinion#RackPinion");
  EXPECT_EQ(c.kind, CouplingKind::kRackPinion);
  EXPECT_EQ(c.joint_a, "rackPinion#Revolute");
  EXPECT_EQ(c.joint_b, "rackPinion#Slider");
  EXPECT_FALSE(c.offset.has_value());  // taken from the placement
  // pitchRadius 1, the slide along x of the pinion's marker: |ratio| = 1.
  EXPECT_NEAR(std::abs(c.ratio), 1.0, 1e-9);
}

TEST(AsmtTest, ASessionDragsThePinionAndTheRackSlidesByThePitchRadius) {
  // rackPinion.asmt in a host session: turning the pinion by Δθ slides the rack by
  // pitchRadius · Δθ = Δθ (the file's pitchRadius is 1), read from the rack's 4×4 pose.
  const AsmtFile f = Load("rackPinion.asmt");
  ASSERT_EQ(f.assembly.couplings().size(), 1u);
  const std::optional<int> rack = f.assembly.FindBody("rackPinion#Box");
  ASSERT_TRUE(rack.has_value());
  SessionOptions options;
  options.solver.sigma = 1e-2;
  StatusOr<AssemblySession> session = AssemblySession::Create(f.assembly, options);
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->SetPlacement(f.placements).ok());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_TRUE(session->current().has_value());
  EXPECT_LT(MaxPoseDifference(session->current()->poses, f.placements), 1e-9);
  const Eigen::Vector3d rack0 = session->current()->poses[static_cast<size_t>(*rack)].block<3, 1>(0, 3);
  const std::string pinion = "rackPinion#Revolute.theta";
  double theta0 = 0;
  size_t at = 0;
  for (const Joint& joint : f.assembly.joints()) {
    for (size_t v = 0; v < JointVariables(joint.type).size(); ++v, ++at) {
      if (JointVariableName(joint, v) == pinion) theta0 = session->current()->joint_values[at];
    }
  }
  for (const double turn : {0.3, 0.7, -0.4}) {
    StatusOr<DragResult> drag = session->Drag(pinion, theta0 + turn);
    ASSERT_TRUE(drag.ok()) << drag.status().message();
    ASSERT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
    const Eigen::Vector3d moved = session->current()->poses[static_cast<size_t>(*rack)].block<3, 1>(0, 3);
    EXPECT_NEAR((moved - rack0).norm(), std::abs(turn), 1e-9) << turn;
  }
}

// rackPinion.asmt with its RackPinionJoint replaced by `joint` (the text of one joint).
std::string WithCoupling(const testing::ScratchDir& dir, const std::string& joint) {
  std::ifstream in(Sample("rackPinion.asmt"));
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const size_t from = s.find("\t\t\tRackPinionJoint\n");
  const size_t to = s.find("\t\tMotions\n");
  s.replace(from, to - from, joint);
  return dir.Write("coupled.asmt", s);
}

TEST(AsmtTest, AGearJointCouplesTwoRevolutesToACommonBody) {
  // The two free wheels of rackPinion.asmt geared, markers on their revolutes' axes.
  testing::ScratchDir dir;
  const std::string path = WithCoupling(dir,
      "\t\t\tGearJoint\n\t\t\t\tName\n\t\t\t\t\tgear\n"
      "\t\t\t\tMarkerI\n\t\t\t\t\t/OndselAssembly/rackPinion#Cylinder001/rackPinion#Revolute001\n"
      "\t\t\t\tMarkerJ\n\t\t\t\t\t/OndselAssembly/rackPinion#Cylinder002/rackPinion#Revolute002\n"
      "\t\t\t\tradiusI\n\t\t\t\t\t1\n\t\t\t\tradiusJ\n\t\t\t\t\t2\n");
  StatusOr<AsmtFile> f = ReadAsmtFile(path);
  ASSERT_TRUE(f.ok()) << f.status().message();
  ASSERT_EQ(f->assembly.couplings().size(), 1u);
  const Coupling& c = f->assembly.couplings()[0];
  EXPECT_EQ(c.kind, CouplingKind::kGear);
  EXPECT_EQ(c.joint_a, "rackPinion#Revolute001");
  EXPECT_EQ(c.joint_b, "rackPinion#Revolute002");
  EXPECT_NEAR(std::abs(c.ratio), 0.5, 1e-15);
  Problem p;
  p.name = "geared";
  p.assembly = f->assembly;
  p.placement = f->placements;
  const StatusOr<SolveReport> r = SolveMechanism(p, p.solver);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->solutions.dimension, 3);  // the pinion, the rack (uncoupled here), the geared pair
  EXPECT_EQ(r->parts.size(), 3u);
  EXPECT_LT(r->assembly->configurations[0].distance, 1e-9);
}

TEST(AsmtTest, AScrewJointCouplesTheSlideOfTheCylindricalJointBetweenItsBodies) {
  // rackPinion.asmt with one wheel's revolute made cylindrical and screwed (pitch 0.5).
  testing::ScratchDir dir;
  std::ifstream in(WithCoupling(dir,
      "\t\t\tScrewJoint\n\t\t\t\tName\n\t\t\t\t\tscrew\n"
      "\t\t\t\tMarkerI\n\t\t\t\t\t/OndselAssembly/rackPinion#Cylinder001/rackPinion#Revolute001\n"
      "\t\t\t\tMarkerJ\n\t\t\t\t\t/OndselAssembly/rackPinion#Box001/rackPinion#Revolute001\n"
      "\t\t\t\tpitch\n\t\t\t\t\t0.5\n"));
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string from = "\t\t\tRevoluteJoint\n\t\t\t\tName\n\t\t\t\t\trackPinion#Revolute001\n";
  s.replace(s.find(from), from.size(), "\t\t\tCylindricalJoint\n\t\t\t\tName\n\t\t\t\t\trackPinion#Revolute001\n");
  StatusOr<AsmtFile> f = ReadAsmtFile(dir.Write("screw.asmt", s));
  ASSERT_TRUE(f.ok()) << f.status().message();
  ASSERT_EQ(f->assembly.couplings().size(), 1u);
  const Coupling& c = f->assembly.couplings()[0];
  EXPECT_EQ(c.kind, CouplingKind::kScrew);
  EXPECT_EQ(c.joint_a, "rackPinion#Revolute001");
  EXPECT_EQ(c.joint_b, "rackPinion#Revolute001");
  EXPECT_EQ(c.variable_a, 0);
  EXPECT_EQ(c.variable_b, 1);
  EXPECT_NEAR(c.ratio, 0.5 / (2 * std::numbers::pi), 1e-15);
  Problem p;
  p.name = "screwed";
  p.assembly = f->assembly;
  p.placement = f->placements;
  const StatusOr<SolveReport> r = SolveMechanism(p, p.solver);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->solutions.dimension, 4);  // pinion, rack (uncoupled here), the screw, the wheel
  for (const PartReport& part : r->parts) {
    if (part.joints == std::vector<std::string>{"rackPinion#Revolute001"}) {
      EXPECT_EQ(part.held, std::vector<std::string>{"rackPinion#Revolute001.theta"});
    }
  }
  EXPECT_LT(r->assembly->configurations[0].distance, 1e-9);
}

TEST(AsmtTest, AGearOnABodyThatSlidesIsRefusedByNameWithTheReason) {
  testing::ScratchDir dir;
  const std::string path = WithCoupling(dir,
      "\t\t\tGearJoint\n\t\t\t\tName\n\t\t\t\t\tgear\n"
      "\t\t\t\tMarkerI\n\t\t\t\t\t/OndselAssembly/rackPinion#Cylinder/rackPinion#RackPinion\n"
      "\t\t\t\tMarkerJ\n\t\t\t\t\t/OndselAssembly/rackPinion#Box/rackPinion#RackPinion\n"
      "\t\t\t\tradiusI\n\t\t\t\t\t1\n\t\t\t\tradiusJ\n\t\t\t\t\t2\n");
  StatusOr<AsmtFile> f = ReadAsmtFile(path);
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("joint 'gear'"), std::string::npos) << f.status().message();
  EXPECT_NE(f.status().message().find("is on the prismatic joint 'rackPinion#Slider', which has no rotation to couple"),
            std::string::npos)
      << f.status().message();
}

TEST(AsmtTest, RackPinionAssemblesToItsPlacementWithEveryModeListed) {
  const AsmtFile f = Load("rackPinion.asmt");
  Problem p;
  p.name = "rackPinion";
  p.assembly = f.assembly;
  p.placement = f.placements;
  const StatusOr<SolveReport> r = SolveMechanism(p, p.solver);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r->summary.complete());
  EXPECT_EQ(r->solutions.dimension, 3);  // pinion (the rack follows), two free wheels
  ASSERT_EQ(r->parts.size(), 3u);
  EXPECT_EQ(r->parts[0].joints, (std::vector<std::string>{"rackPinion#Revolute", "rackPinion#Slider"}));
  EXPECT_EQ(r->parts[0].held, (std::vector<std::string>{"rackPinion#Revolute.theta"}));
  for (const PartReport& part : r->parts) {
    ASSERT_EQ(part.modes.size(), 1u);
    EXPECT_TRUE(part.modes[0].certified);
  }
  ASSERT_EQ(r->assembly->configurations.size(), 1u);
  EXPECT_LT(r->assembly->configurations[0].distance, 1e-9);
  const std::vector<Eigen::Matrix4d>& poses = r->assembly->configurations[0].poses;
  for (size_t b = 0; b < poses.size(); ++b) {
    EXPECT_LT((poses[b] - f.placements[b]).cwiseAbs().maxCoeff(), 1e-9) << f.assembly.bodies()[b].name;
  }
}

TEST(AsmtTest, FourBarReadsPartsMarkersAndTheMotion) {
  const AsmtFile f = Load("fourbar.asmt");
  ASSERT_EQ(f.assembly.bodies().size(), 4u);
  EXPECT_EQ(f.name, "Assembly1");
  EXPECT_EQ(f.assembly.bodies()[0].name, "Assembly1");
  EXPECT_EQ(f.assembly.bodies()[2].name, "Part2");
  // Part2's placement as printed in the file (rows of its RotationMatrix).
  const Eigen::Matrix4d& p2 = f.placements[2];
  EXPECT_NEAR(p2(0, 3), 0.80296435866847, 1e-12);
  EXPECT_NEAR(p2(1, 3), -0.1413902845944, 1e-12);
  EXPECT_NEAR(p2(0, 0), 0.69212962962963, 1e-12);
  EXPECT_NEAR(p2(0, 1), -0.72177321631434, 1e-12);
  EXPECT_NEAR(p2(1, 0), 0.72177321631434, 1e-12);
  ASSERT_EQ(f.assembly.joints().size(), 4u);
  for (const Joint& j : f.assembly.joints()) EXPECT_EQ(j.type, JointType::kRevolute) << j.name;
  // Joint2: Part1's Marker2 is RefPoint (0, 0, 0.1) then (0.9, 0.1, 0).
  const Joint& j2 = f.assembly.joints()[1];
  EXPECT_EQ(j2.body_a, "Part1");
  EXPECT_TRUE(j2.frame_a.origin.isApprox(Eigen::Vector3d(0.9, 0.1, 0.1)));
  // Motion1 drives Joint1 at 2π·time, time 0.
  ASSERT_TRUE(f.assembly.joints()[0].setting(0).value.has_value());
  EXPECT_NEAR(*f.assembly.joints()[0].setting(0).value, 0.0, 1e-15);
}

TEST(AsmtTest, FourBarPlacementClosesEveryJoint) {
  const AsmtFile f = Load("fourbar.asmt");
  ASSERT_EQ(f.assembly.joints().size(), 4u);
  for (size_t j = 0; j < 4; ++j) {
    const Eigen::Matrix4d m = Relative(f, j);
    // A revolute: a rotation about z, nothing else.
    const double offset = m.block<3, 1>(0, 3).norm();
    EXPECT_LT(offset, 1e-9) << j;
    EXPECT_NEAR(m(2, 2), 1.0, 1e-9) << j;
    EXPECT_NEAR(std::hypot(m(0, 2), m(1, 2)), 0.0, 1e-9) << j;
  }
}

TEST(AsmtTest, FourBarWithItsCrankFreeIsAOneDimensionalMotion) {
  AsmtReadOptions options;
  options.apply_motions = false;
  const AsmtFile f = Load("fourbar.asmt", options);
  ASSERT_FALSE(f.assembly.joints()[0].setting(0).value.has_value());
  EXPECT_FALSE(f.warnings.empty());  // the motion not applied is said
  SolverOptions solver;
  solver.sigma = 0.05;
  StatusOr<SolveReport> report = SolveAssembly(f.assembly, solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_TRUE(report->summary.complete());
  EXPECT_EQ(report->solutions.dimension, 1);
}

// With the motion applied (the crank at its time-0 angle) the assembly is rigid; the
// mode nearest the file's placement is that placement.
// (The crank-slider modes, with a cylindrical joint whose spin is locked, are found and
// refined to a residual near 1e-16 but not certified by this version: not checked.)
void ExpectNearestModeIsThePlacement(const std::string& name, size_t expected_modes,
                                     bool certified) {
  SCOPED_TRACE(name);
  const AsmtFile f = Load(name);
  ASSERT_FALSE(f.assembly.joints().empty());
  // The file's placement closes its loops: every joint's relative placement is the
  // motion of its own joint values.
  const std::vector<double> q = JointValuesFromPlacements(f.assembly, f.placements);
  size_t k = 0;
  for (size_t j = 0; j < f.assembly.joints().size(); ++j) {
    const Joint& joint = f.assembly.joints()[j];
    const size_t n = JointVariables(joint.type).size();
    const Eigen::Matrix4d m =
        JointMotionMatrix(joint.type, std::span<const double>(q).subspan(k, n));
    const double gap = (Relative(f, j) - m).cwiseAbs().maxCoeff();
    EXPECT_LT(gap, 1e-9) << joint.name;
    k += n;
  }
  SessionOptions options;
  options.solver.sigma = 1e-2;
  StatusOr<AssemblySession> session = AssemblySession::Create(f.assembly, options);
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->SetPlacement(f.placements).ok());
  ASSERT_TRUE(session->Solve().ok());
  EXPECT_EQ(session->dimension(), 0);
  EXPECT_EQ(session->modes().size(), expected_modes);
  ASSERT_TRUE(session->current().has_value());
  if (certified) {
    EXPECT_TRUE(session->current()->certified);
  }
  EXPECT_LT(MaxPoseDifference(session->current()->poses, f.placements), 1e-6);
}

TEST(AsmtTest, FourBarNearestModeReproducesTheFilePlacement) {
  ExpectNearestModeIsThePlacement("fourbar.asmt", 2, true);
}

TEST(AsmtTest, CrankSliderNearestModeReproducesTheFilePlacement) {
  ExpectNearestModeIsThePlacement("crank_slider.asmt", 2, false);
}

TEST(AsmtTest, PistonNearestModeReproducesTheFilePlacement) {
  ExpectNearestModeIsThePlacement("piston.asmt", 2, false);
}

TEST(AsmtTest, NearlyOrthonormalRotationsAreProjectedWithOneWarning) {
  // cirpendu.asmt prints its rotations scaled by 1.0000005.
  const AsmtFile f = Load("cirpendu.asmt");
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("9 rotation matrices were not orthonormal"), std::string::npos)
      << f.warnings[0];
  EXPECT_NE(f.warnings[0].find("part 'Part3': marker 'Marker1'"), std::string::npos)
      << f.warnings[0];
  for (const Eigen::Matrix4d& p : f.placements) {
    const Eigen::Matrix3d r = p.block<3, 3>(0, 0);
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(AsmtTest, LimitsBecomeRanges) {
  const AsmtFile f = Load("pistonWithLimits.asmt");
  const std::optional<int> j1 = f.assembly.FindJoint("Joint1");
  const std::optional<int> j4 = f.assembly.FindJoint("Joint4");
  ASSERT_TRUE(j1 && j4);
  const std::optional<Range> r1 = f.assembly.joints()[static_cast<size_t>(*j1)].setting(0).range;
  ASSERT_TRUE(r1.has_value());
  EXPECT_DOUBLE_EQ(r1->lo, 0.0);  // θ ≥ 0, completed by π
  EXPECT_DOUBLE_EQ(r1->hi, kPi);
  const std::optional<Range> r4 = f.assembly.joints()[static_cast<size_t>(*j4)].setting(1).range;
  ASSERT_TRUE(r4.has_value());
  EXPECT_DOUBLE_EQ(r4->hi, 1.2);  // d ≤ 1.2
  EXPECT_DOUBLE_EQ(r4->lo, -f.length_bound);
  // An unlimited slide is bounded by the assembly's size.
  const AsmtFile c = Load("crank_slider.asmt");
  const std::optional<Range> d = c.assembly.joints()[3].setting(1).range;
  ASSERT_TRUE(d.has_value());
  EXPECT_GT(c.length_bound, 1.0);
  EXPECT_DOUBLE_EQ(d->lo, -c.length_bound);
  EXPECT_DOUBLE_EQ(d->hi, c.length_bound);
}

// OndselSolver's definitions (RevRevJoint.cpp etc.): distancexy is the distance of J's
// origin from I's z axis; RevRev and RevCyl keep z_J ∥ z_I, RevRev also J in I's plane;
// SphSph keeps the distance of the origins. Marker J relative to the first joint's
// frame_a (marker I, for SphSph turned about its origin) is M₁ · F₁b⁻¹ · F₂a · M₂.
TEST(AsmtTest, CompoundJointsKeepOndselSolversDefinitions) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  struct Case {
    const char* file;
    const char* joint;
    bool parallel, in_plane, distance_xy;
  };
  for (const Case& c : {Case{"RevRevJt.asmt", "part32#RevRevJoint", true, true, true},
                        Case{"RevCylJt.asmt", "part32#RevCylJoint", true, false, true},
                        Case{"CylSphJt.asmt", "part32#CylSphJoint", false, false, true},
                        Case{"SphSphJt.asmt", "part32#SphSphJoint", false, false, false}}) {
    SCOPED_TRACE(c.file);
    const AsmtFile f = Load(c.file);
    ASSERT_EQ(f.assembly.bodies().size(), 4u);  // the assembly, two parts, the link
    EXPECT_EQ(f.assembly.bodies()[3].name, std::string(c.joint) + "/link");
    const std::optional<int> ji = f.assembly.FindJoint(std::string(c.joint) + "/I");
    const std::optional<int> jj = f.assembly.FindJoint(std::string(c.joint) + "/J");
    ASSERT_TRUE(ji && jj);
    const Joint& first = f.assembly.joints()[static_cast<size_t>(*ji)];
    const Joint& second = f.assembly.joints()[static_cast<size_t>(*jj)];
    EXPECT_EQ(first.body_b, second.body_a);
    auto values = [&](const Joint& j) {
      std::vector<double> v;
      for (size_t i = 0; i < JointVariables(j.type).size(); ++i) v.push_back(angle(rng));
      return v;
    };
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Matrix4d rel = JointMotionMatrix(first.type, values(first)) *
                                  Inverse(first.frame_b.Transform()) * second.frame_a.Transform() *
                                  JointMotionMatrix(second.type, values(second));
      const Eigen::Vector3d p = rel.block<3, 1>(0, 3);
      EXPECT_NEAR(c.distance_xy ? std::hypot(p.x(), p.y()) : p.norm(), 2.0, 1e-9);
      if (c.parallel) {
        EXPECT_NEAR(rel(2, 2), 1.0, 1e-9);
      }
      if (c.in_plane) {
        EXPECT_NEAR(p.z(), 0.0, 1e-9);
      }
    }
  }
}

AsmtFile ParseMinimal(const std::string& text) {
  StatusOr<AsmtFile> f = ParseAsmt(text, "m.asmt");
  EXPECT_TRUE(f.ok()) << f.status().message();
  return f.ok() ? f.value() : AsmtFile{};
}

TEST(AsmtTest, UniversalJointCrossesTheTwoMarkersZAxes) {
  // The part's z along the world x (OndselSolver's universal: z_I ⊥ z_J), turned about it.
  const AsmtFile f = ParseMinimal(
      MinimalFile("UniversalJoint", "0\t0\t0",
                  Turn(kPi / 2, Eigen::Vector3d::UnitY()) * Turn(0.7, Eigen::Vector3d::UnitZ())));
  ASSERT_EQ(f.assembly.joints().size(), 1u);
  const Joint& joint = f.assembly.joints()[0];
  EXPECT_EQ(joint.type, JointType::kUniversal);
  // The placement satisfies OndselSolver's universal, so ours reproduces it.
  const std::vector<double> q = JointValuesFromPlacements(f.assembly, f.placements);
  const double gap =
      (JointMotionMatrix(JointType::kUniversal, q) - Relative(f, 0)).cwiseAbs().maxCoeff();
  EXPECT_LT(gap, 1e-9);
  // Every configuration of ours keeps z_J ⊥ z_I (the part is marker J; ground at identity).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix4d xb = JointTransform(joint, std::vector<double>{u(rng), u(rng)});
    EXPECT_NEAR((xb.block<3, 1>(0, 2).dot(Eigen::Vector3d::UnitZ())), 0.0, 1e-12);
  }
}

TEST(AsmtTest, AxisJointsFollowThePlacementsBranch) {
  // OndselSolver's revolute allows z_J = −z_I: the part upside down still closes it.
  AsmtFile f =
      ParseMinimal(MinimalFile("RevoluteJoint", "0\t0\t0", Turn(kPi, Eigen::Vector3d(1, 1, 0))));
  Eigen::Matrix4d m = Relative(f, 0);
  EXPECT_NEAR(m(2, 2), 1.0, 1e-12);
  EXPECT_LT((m.block<3, 1>(0, 3).norm()), 1e-12);
  // A translational joint with the part turned half about z: four orientations allowed.
  f = ParseMinimal(
      MinimalFile("TranslationalJoint", "0\t0\t2.5", Turn(kPi, Eigen::Vector3d::UnitZ())));
  EXPECT_EQ(f.assembly.joints()[0].type, JointType::kPrismatic);
  m = Relative(f, 0);
  EXPECT_TRUE((m.block<3, 3>(0, 0).isIdentity(1e-12)));
  EXPECT_NEAR(m(2, 3), 2.5, 1e-12);
  // A planar joint holds J at +offset along z_I.
  f = ParseMinimal(MinimalFile("PlanarJoint", "0.3\t0.4\t0.5", Turn(0.2, Eigen::Vector3d::UnitZ()),
                               "\t\t\t\toffset\n\t\t\t\t\t0.5\n"));
  EXPECT_EQ(f.assembly.joints()[0].type, JointType::kPlanar);
  m = Relative(f, 0);
  EXPECT_NEAR(m(2, 3), 0.0, 1e-12);
  EXPECT_NEAR(m(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(m(0, 3), 0.3, 1e-12);
}

TEST(AsmtTest, MotionsDriveTheirJointAtTheStartTime) {
  const std::string rotation =
      "\t\t\tRotationalMotion\n\t\t\t\tName\n\t\t\t\t\tM1\n\t\t\t\tMotionJoint\n"
      "\t\t\t\t\t/A/J\n\t\t\t\tRotationZ\n\t\t\t\t\t30.0d*pi/180.0 + 2.0d*time^2\n";
  AsmtFile f = ParseMinimal(
      MinimalFile("CylindricalJoint", "0\t0\t0", Eigen::Matrix3d::Identity(), "", rotation));
  const Joint& c = f.assembly.joints()[0];
  ASSERT_TRUE(c.setting(0).value.has_value());
  EXPECT_NEAR(*c.setting(0).value, kPi / 6 + 0.5, 1e-15);  // tstart = 0.5
  EXPECT_FALSE(c.setting(1).value.has_value());
  // A translation along a cylindrical joint drives its d; beyond the default bound the
  // range widens to hold it.
  const std::string slide =
      "\t\t\tTranslationalMotion\n\t\t\t\tName\n\t\t\t\t\tM2\n\t\t\t\tMotionJoint\n"
      "\t\t\t\t\t/A/J\n\t\t\t\tTranslationZ\n\t\t\t\t\t-1.0e3*(1+time)\n";
  f = ParseMinimal(
      MinimalFile("CylindricalJoint", "0\t0\t0", Eigen::Matrix3d::Identity(), "", slide));
  ASSERT_TRUE(f.assembly.joints()[0].setting(1).value.has_value());
  EXPECT_DOUBLE_EQ(*f.assembly.joints()[0].setting(1).value, -1500.0);
  EXPECT_LE(f.assembly.joints()[0].setting(1).range->lo, -1500.0);
  // An expression it cannot evaluate leaves the joint free, with a warning.
  const std::string unknown =
      "\t\t\tRotationalMotion\n\t\t\t\tName\n\t\t\t\t\tM3\n\t\t\t\tMotionJoint\n"
      "\t\t\t\t\t/A/J\n\t\t\t\tRotationZ\n\t\t\t\t\tspline(time)\n";
  f = ParseMinimal(
      MinimalFile("RevoluteJoint", "0\t0\t0", Eigen::Matrix3d::Identity(), "", unknown));
  EXPECT_FALSE(f.assembly.joints()[0].setting(0).value.has_value());
  ASSERT_EQ(f.warnings.size(), 1u);
  EXPECT_NE(f.warnings[0].find("motion 'M3': RotationZ: cannot evaluate 'spline(time)'"),
            std::string::npos)
      << f.warnings[0];
}

// A GeneralMotion fixes marker J at Trans(rIJI)·R(angIJJ) from marker I. Here marker I is
// the ground's, marker J the part's (both at their body's origin), so the solved part's
// pose must be that product, written here from plain rotation matrices.
TEST(AsmtTest, AGeneralMotionHoldsMarkerJAtItsPoseFromMarkerI) {
  auto general = [](const std::string& r, const std::string& angles, const std::string& order) {
    std::istringstream a(angles), x(r);
    std::string text = "\t\t\tGeneralMotion\n\t\t\t\tName\n\t\t\t\t\tG\n\t\t\t\tMarkerI\n"
                       "\t\t\t\t\t/A/M\n\t\t\t\tMarkerJ\n\t\t\t\t\t/A/P/M\n";
    std::string e;
    for (int k = 1; k <= 3 && (x >> e); ++k) text += fmt::format("\t\t\t\trIJI{}\n\t\t\t\t\t{}\n", k, e);
    for (int k = 1; k <= 3 && (a >> e); ++k) text += fmt::format("\t\t\t\tangIJJ{}\n\t\t\t\t\t{}\n", k, e);
    return text + "\t\t\t\tRotationOrder\n\t\t\t\t\t" + order + "\n";
  };
  auto turn = [](int axis, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // the plane the turn acts in
    m(i, i) = c, m(i, j) = -s, m(j, i) = s, m(j, j) = c;
    return m;
  };
  struct Case {
    std::string joint, r, angles, order;
    Eigen::Vector3d position;
    Eigen::Matrix3d rotation;
  };
  const std::vector<Case> cases = {
      // A spherical joint leaves the orientation to the motion: x, then y, then z turns.
      {"SphericalJoint", "0 0 0", "0.3 -0.2+0.1*time 0.5", "1 2 3", Eigen::Vector3d::Zero(),
       turn(0, 0.3) * turn(1, -0.15) * turn(2, 0.5)},
      // z-x-z Euler angles.
      {"SphericalJoint", "0 0 0", "1.2 0.7 -2.0", "3 1 3", Eigen::Vector3d::Zero(),
       turn(2, 1.2) * turn(0, 0.7) * turn(2, -2.0)},
      // A translational joint along z leaves the slide to it.
      {"TranslationalJoint", "0 0 1.5e3*(1+time)", "0 0 0", "1 2 3", Eigen::Vector3d(0, 0, 2250),
       Eigen::Matrix3d::Identity()}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.joint + " " + c.angles + " " + c.order);
    // The file places the part somewhere else: the solve moves it.
    const AsmtFile f = ParseMinimal(MinimalFile(c.joint, "0.1\t0.2\t0.3",
                                                Turn(0.4, Eigen::Vector3d::UnitZ()), "",
                                                general(c.r, c.angles, c.order)));
    ASSERT_EQ(f.assembly.joints().size(), 2u);
    EXPECT_EQ(f.assembly.joints()[1].type, JointType::kFixed);
    const Problem p = ToProblem(f);
    const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
    ASSERT_TRUE(report.ok()) << report.status().message();
    ASSERT_TRUE(report->assembly.has_value());
    ASSERT_FALSE(report->assembly->configurations.empty());
    const Eigen::Matrix4d& part = report->assembly->configurations.front().poses[1];
    EXPECT_LT((part.block<3, 3>(0, 0) - c.rotation).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((part.block<3, 1>(0, 3) - c.position).cwiseAbs().maxCoeff(), 1e-9 * 2250);
  }
  // A bad rotation order is named.
  StatusOr<AsmtFile> bad = ParseAsmt(MinimalFile("SphericalJoint", "0\t0\t0", Eigen::Matrix3d::Identity(),
                                                  "", general("0 0 0", "0 0 0", "1 4 3")),
                                      "bad.asmt");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("motion 'G': RotationOrder"), std::string::npos)
      << bad.status().message();
}

// The .asmt Reader, found by the extension: ReadOptions act as the AsmtReadOptions of
// the same names.
TEST(AsmtTest, TheReaderTakesTheReadOptions) {
  ReaderRegistry readers;
  RegisterAsmtReader(&readers);
  testing::ScratchDir dir;
  const std::string unsupported = WithUnsupportedJoint(dir);
  StatusOr<Problem> refused = readers.Read(unsupported, {});
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("'rackPinion#RackPinion' (CurveCurveContactJoint, a cam"),
            std::string::npos)
      << refused.status().message();
  ReadOptions skip;
  skip.skip_unsupported_joints = true;
  StatusOr<Problem> skipped = readers.Read(unsupported, skip);
  ASSERT_TRUE(skipped.ok()) << skipped.status().message();
  ASSERT_TRUE(skipped->is_assembly());
  EXPECT_EQ(skipped->assembly->joints().size(), 5u);  // the grounding, three revolutes, the slider
  EXPECT_FALSE(skipped->warnings.empty());

  // fourbar.asmt's Motion1 drives Joint1 (at 0, its time-0 value) unless motions are off.
  StatusOr<Problem> driven = readers.Read(Sample("fourbar.asmt"), {});
  ASSERT_TRUE(driven.ok()) << driven.status().message();
  EXPECT_EQ(driven->name, "Assembly1");
  EXPECT_EQ(driven->path, Sample("fourbar.asmt"));
  EXPECT_EQ(driven->placement.size(), driven->assembly->bodies().size());
  ASSERT_TRUE(driven->assembly->joints()[0].setting(0).value.has_value());
  EXPECT_NEAR(*driven->assembly->joints()[0].setting(0).value, 0.0, 1e-15);
  ReadOptions free;
  free.apply_motions = false;
  StatusOr<Problem> moving = readers.Read(Sample("fourbar.asmt"), free);
  ASSERT_TRUE(moving.ok()) << moving.status().message();
  EXPECT_FALSE(moving->assembly->joints()[0].setting(0).value.has_value());
}

TEST(AsmtTest, BadInputIsOneLineNamingFileItemAndField) {
  auto refused = [](const std::string& text, const std::string& expected) {
    StatusOr<AsmtFile> f = ParseAsmt(text, "bad.asmt");
    ASSERT_FALSE(f.ok()) << expected;
    EXPECT_EQ(f.status().message().rfind("bad.asmt: ", 0), 0u) << f.status().message();
    EXPECT_NE(f.status().message().find(expected), std::string::npos) << f.status().message();
    EXPECT_EQ(f.status().message().find('\n'), std::string::npos);
  };
  const std::string four = ReadText(Sample("fourbar.asmt"));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = four;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  refused(replaced("/Assembly1/Part2/Marker1", "/Assembly1/Part9/Marker1"),
          "joint 'Joint2': MarkerJ: no marker '/Assembly1/Part9/Marker1'");
  refused(replaced("0.69212962962963 \t-0.72177321631434", "0.79212962962963 \t-0.72177321631434"),
          "part 'Part2': RotationMatrix: not a rotation");
  refused(replaced("\t\t\t\t0.80296435866847 \t-0.1413902845944 \t-4.8572257327351e-17",
                   "\t\t\t\t0.80296435866847 \t-0.1413902845944"),
          "part 'Part2': Position3D: expected 3 numbers, got 2");
  refused(replaced("0.80296435866847", "0.8029x"), "part 'Part2': Position3D: expected a number");
  refused(four.substr(0, four.find("\tConstraintSets")), "missing ConstraintSets");
  refused("", "empty");
  refused("hello\nworld\n", "not an .asmt file");
  StatusOr<AsmtFile> missing = ReadAsmtFile("/nonexistent/x.asmt");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message().rfind("/nonexistent/x.asmt: cannot open", 0), 0u);
}

// Every prefix of a sample is refused with a message naming the file, or loads; so is
// the file with bytes overwritten at random.
TEST(AsmtTest, TruncatedAndCorruptFilesNeverCrash) {
  const std::string small = ReadText(Sample("RevRevJt.asmt"));
  ASSERT_GT(small.size(), 1000u);
  int loaded = 0;
  for (size_t n = 0; n <= small.size(); ++n) {
    StatusOr<AsmtFile> f = ParseAsmt(small.substr(0, n), "p.asmt");
    if (f.ok()) {
      ++loaded;
    } else {
      EXPECT_EQ(f.status().message().rfind("p.asmt: ", 0), 0u) << n;
    }
  }
  EXPECT_GT(loaded, 0);  // the whole file and prefixes cut in its last section
  // The four-bar up to its time series, at every line and every 7th byte.
  const std::string four = ReadText(Sample("fourbar.asmt"));
  const std::string head = four.substr(0, four.find("TimeSeries"));
  for (size_t n = 0; n <= head.size(); n += (head[n < head.size() ? n : 0] == '\n' ? 1 : 7)) {
    StatusOr<AsmtFile> f = ParseAsmt(head.substr(0, n), "p.asmt");
    if (!f.ok()) {
      EXPECT_EQ(f.status().message().rfind("p.asmt: ", 0), 0u) << n;
    }
  }
  std::mt19937 rng(11);
  std::uniform_int_distribution<size_t> at(0, head.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 300; ++trial) {
    std::string t = head;
    for (int k = 0; k < 3; ++k) t[at(rng)] = static_cast<char>(byte(rng));
    StatusOr<AsmtFile> f = ParseAsmt(t, "c.asmt");
    if (!f.ok()) {
      EXPECT_EQ(f.status().message().rfind("c.asmt: ", 0), 0u);
    }
  }
}

}  // namespace
}  // namespace constraint

namespace constraint {
namespace {

// fourbar.asmt with `replace` replaced by `with` (once; the text must hold it).
std::string EditedFourBar(const std::string& replace, const std::string& with) {
  std::string text = ReadText(Sample("fourbar.asmt"));
  const size_t at = text.find(replace);
  EXPECT_NE(at, std::string::npos) << replace;
  if (at != std::string::npos) text.replace(at, replace.size(), with);
  return text;
}

TEST(AsmtTest, AJointWithAnEmptyNameGetsOneFromItsLine) {
  // FreeCAD writes joints whose Name has no value line.
  const std::string text = EditedFourBar("\t\t\t\tName\n\t\t\t\t\tJoint2\n", "\t\t\t\tName\n\t\t\t\t\t\n");
  StatusOr<AsmtFile> file = ParseAsmt(text, "noname.asmt");
  ASSERT_TRUE(file.ok()) << file.status().message();
  bool named = false;
  for (const Joint& j : file->assembly.joints()) named = named || j.name.rfind("RevoluteJoint@line", 0) == 0;
  EXPECT_TRUE(named);
  bool warned = false;
  for (const std::string& w : file->warnings) warned = warned || w.find("no name") != std::string::npos;
  EXPECT_TRUE(warned);
  // It still assembles as the four-bar does: two certified modes.
  const Problem p = ToProblem(*file);
  const StatusOr<SolveReport> report = SolveMechanism(p, p.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  ASSERT_EQ(report->parts.size(), 1u);
  EXPECT_EQ(report->parts[0].modes.size(), 2u);
}

TEST(AsmtTest, AJointBetweenTwoGroundMarkersHoldsOrIsNamedAsInconsistent) {
  // The assembly's Marker1 is at (2, 0, 0), Marker2 at the origin, both with z up.
  auto with_joint = [](const std::string& type) {
    return EditedFourBar("\t\tJoints\n", "\t\tJoints\n\t\t\t" + type +
                                             "\n\t\t\t\tName\n\t\t\t\t\tGround\n\t\t\t\tMarkerI\n"
                                             "\t\t\t\t\t/Assembly1/Marker2\n\t\t\t\tMarkerJ\n"
                                             "\t\t\t\t\t/Assembly1/Marker1\n");
  };
  // A planar joint allows the shift in its plane: it holds, and constrains nothing.
  StatusOr<AsmtFile> planar = ParseAsmt(with_joint("PlanarJoint"), "ground-planar.asmt");
  ASSERT_TRUE(planar.ok()) << planar.status().message();
  EXPECT_EQ(planar->assembly.joints().size(), 4u);
  bool noted = false;
  for (const std::string& w : planar->warnings) noted = noted || w.find("joint 'Ground'") != std::string::npos;
  EXPECT_TRUE(noted);
  // A revolute joint needs the two origins on one axis: 2 apart, inconsistent.
  StatusOr<AsmtFile> revolute = ParseAsmt(with_joint("RevoluteJoint"), "ground-revolute.asmt");
  ASSERT_FALSE(revolute.ok());
  const std::string& message = revolute.status().message();
  EXPECT_NE(message.find("ground-revolute.asmt"), std::string::npos) << message;
  EXPECT_NE(message.find("joint 'Ground'"), std::string::npos) << message;
  EXPECT_NE(message.find("inconsistent"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace constraint
