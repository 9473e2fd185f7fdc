// The host's view: modes nearest the placement first, dragging along one branch,
// proofs of infeasibility, and the diagnostics a CAD user reads.
#include "constraint/host/assembly_session.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "../model/motion_matrices.h"
#include "constraint/analyze/placement.h"
#include "constraint/io/mechanism_file.h"
#include "test_support.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::At;

// A planar four-bar: ground pivots (0,0) and (g,0), crank c, coupler l, rocker r.
Assembly FourBar(double crank, double coupler, double rocker, double ground,
                 std::vector<JointVariableSetting> crank_setting = {},
                 std::vector<JointVariableSetting> c_setting = {}) {
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"coupler"}).AddBody({"rocker"});
  b.AddJoint({"A", JointType::kRevolute, "ground", At(0), "crank", At(0), crank_setting});
  b.AddJoint({"B", JointType::kRevolute, "crank", At(crank), "coupler", At(0), {}});
  b.AddJoint({"C", JointType::kRevolute, "coupler", At(coupler), "rocker", At(rocker), c_setting});
  b.AddJoint({"D", JointType::kRevolute, "ground", At(ground), "rocker", At(0), {}});
  StatusOr<Assembly> a = b.Build();
  EXPECT_TRUE(a.ok()) << a.status().message();
  return a.value();
}

Assembly SliderCrank(double slider_lo, double slider_hi) {
  Frame along_x;
  along_x.z = {1, 0, 0};
  along_x.x = {0, 1, 0};
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"rod"}).AddBody({"slider"});
  b.AddJoint({"A", JointType::kRevolute, "ground", At(0), "crank", At(0), {{.value = 0.4}}});
  b.AddJoint({"B", JointType::kRevolute, "crank", At(1), "rod", At(0), {}});
  b.AddJoint({"C", JointType::kRevolute, "rod", At(3), "slider", At(0), {}});
  b.AddJoint({"S", JointType::kPrismatic, "ground", along_x, "slider", along_x,
              {{.range = Range{slider_lo, slider_hi}}}});
  StatusOr<Assembly> a = b.Build();
  EXPECT_TRUE(a.ok()) << a.status().message();
  return a.value();
}

SessionOptions Options() {
  SessionOptions o;
  o.solver.sigma = 1e-2;  // the modes come from Newton refinement either way
  return o;
}

double Wrapped(double a) { return std::remainder(a, 2 * kPi); }

// The rocker pivot angle of a four-bar at crank angle a, on the branch `sign`, from the
// intersection of the circles about the crank pin (radius l) and the rocker pivot (r).
double RockerAngle(double a, double c, double l, double r, double g, double sign) {
  const double px = c * std::cos(a), py = c * std::sin(a);
  const double dx = px - g, dy = py;  // from the rocker pivot to the crank pin
  const double d = std::hypot(dx, dy);
  const double along = (r * r - l * l + d * d) / (2 * d);
  const double across = std::sqrt(std::max(0.0, r * r - along * along));
  const double base = std::atan2(dy, dx);
  return base + sign * std::atan2(across, along);
}

TEST(AssemblySessionTest, ModesAreOrderedByDistanceToThePlacement) {
  StatusOr<AssemblySession> session = AssemblySession::Create(SliderCrank(-5, 5), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_EQ(session->modes().size(), 2u);
  EXPECT_EQ(session->dimension(), 0);
  for (const AssemblyMode& m : session->modes()) EXPECT_TRUE(m.certified);
  // Show the second mode in the host, solve again: it comes first now.
  const AssemblyMode other = session->modes()[1];
  ASSERT_TRUE(session->SetPlacement(other.poses).ok());
  ASSERT_TRUE(session->Solve().ok());
  EXPECT_NEAR(session->current()->distance, 0.0, 1e-9);
  EXPECT_NEAR(session->current()->poses[3](0, 3), other.poses[3](0, 3), 1e-9);
  EXPECT_GT(session->modes()[1].distance, 1.0);
  EXPECT_FALSE(session->SetPlacement({}).ok());
}

TEST(AssemblySessionTest, DraggingACrankThroughAFullTurnStaysOnOneBranch) {
  const double c = 1, l = 3, r = 2.5, g = 3.5;  // Grashof crank-rocker: the crank turns fully
  StatusOr<AssemblySession> session = AssemblySession::Create(FourBar(c, l, r, g), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_GE(session->dimension(), 1);
  ASSERT_TRUE(session->current().has_value());
  const std::vector<double> start = session->current()->joint_values;
  // Which branch: the rocker's absolute angle D.theta against both closed forms.
  const double a0 = start[0];
  const double sign = std::abs(Wrapped(start[3] - RockerAngle(a0, c, l, r, g, 1))) <
                              std::abs(Wrapped(start[3] - RockerAngle(a0, c, l, r, g, -1)))
                          ? 1.0
                          : -1.0;
  ASSERT_LT(std::abs(Wrapped(start[3] - RockerAngle(a0, c, l, r, g, sign))), 1e-8);
  std::vector<double> previous = start;
  const int steps = 72;
  for (int k = 1; k <= steps; ++k) {
    const double a = a0 + 2 * kPi * k / steps;
    StatusOr<DragResult> drag = session->Drag("A.theta", a);
    ASSERT_TRUE(drag.ok()) << drag.status().message();
    ASSERT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
    const std::vector<double>& q = session->current()->joint_values;
    EXPECT_NEAR(Wrapped(q[0] - a), 0.0, 1e-12);
    // On the same branch as the closed form, with no jump from the previous step.
    EXPECT_LT(std::abs(Wrapped(q[3] - RockerAngle(a, c, l, r, g, sign))), 1e-8) << "step " << k;
    for (size_t i = 0; i < q.size(); ++i) EXPECT_LT(std::abs(Wrapped(q[i] - previous[i])), 0.3);
    previous = q;
  }
  // A full turn of the crank brings the linkage back to where it started.
  for (size_t i = 0; i < start.size(); ++i) EXPECT_NEAR(Wrapped(previous[i] - start[i]), 0.0, 1e-8);
  // The crank is now driven: no freedom is left.
  StatusOr<AssemblyDiagnostics> d = session->Diagnose();
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->degrees_of_freedom, 0) << d->summary;
}

TEST(AssemblySessionTest, DraggingPastTheLimitOfANonGrashofLinkageIsInfeasible) {
  // Crank 2, coupler 2, rocker 2, ground 3.5: s + l = 5.5 > p + q = 4, so no link turns
  // fully. The crank's limit: the pin is 4 = l + r from the rocker pivot:
  // cos a = (c² + g² − 16) / (2 c g).
  const double c = 2, l = 2, r = 2, g = 3.5;
  StatusOr<AssemblySession> session = AssemblySession::Create(FourBar(c, l, r, g), Options());
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_TRUE(session->current().has_value());
  const double limit = std::acos((c * c + g * g - 16) / (2 * c * g));
  // Start inside the range, then drag beyond the limit.
  StatusOr<DragResult> start = session->Drag("A.theta", 0.5 * limit);
  ASSERT_TRUE(start.ok());
  ASSERT_EQ(start->outcome, DragOutcome::kReached) << start->message;
  StatusOr<DragResult> drag = session->Drag("A.theta", limit + 0.3);
  ASSERT_TRUE(drag.ok());
  EXPECT_EQ(drag->outcome, DragOutcome::kInfeasible) << drag->message;  // nothing at all there
  StatusOr<DragResult> back = session->Drag("A.theta", limit - 1e-3);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->outcome, DragOutcome::kReached) << back->message;
}

TEST(AssemblySessionTest, ABranchThatLeavesAJointRangeEndsWhereTheOtherContinues) {
  // Crank-rocker with the coupler–rocker angle C limited to [−1.5, 2]: the branch with
  // C < 0 (C from −0.93 at crank 0 to −1.91 at crank π) leaves the range near crank
  // 100°; the other branch (C in [0.93, 1.91]) stays inside, so crank π still assembles.
  const double c = 1, l = 3, r = 2.5, g = 3.5;
  StatusOr<AssemblySession> session = AssemblySession::Create(
      FourBar(c, l, r, g, {{.value = 0.0}}, {{.range = Range{-1.5, 2.0}}}), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_EQ(session->modes().size(), 2u);
  const size_t negative = session->modes()[0].joint_values[2] < 0 ? 0 : 1;
  ASSERT_TRUE(session->SelectMode(negative).ok());
  StatusOr<DragResult> drag = session->Drag("A.theta", kPi);
  ASSERT_TRUE(drag.ok()) << drag.status().message();
  EXPECT_EQ(drag->outcome, DragOutcome::kBranchEnds) << drag->message;
  // Where C reaches −1.5 on that branch (closed form, the test's own).
  double exit = 0;
  for (double a = 0; a < kPi; a += 1e-5) {
    const double psi = RockerAngle(a, c, l, r, g, 1);
    const double phi = std::atan2(r * std::sin(psi) - c * std::sin(a),
                                  g + r * std::cos(psi) - c * std::cos(a));
    if (Wrapped(psi - phi) < -1.5) {
      exit = a;
      break;
    }
  }
  ASSERT_GT(exit, 1.0);
  EXPECT_NEAR(drag->reached, exit, 1e-3);
  EXPECT_NEAR(session->current()->joint_values[2], -1.5, 1e-2);
  EXPECT_FALSE(session->SelectMode(7).ok());
}

TEST(AssemblySessionTest, AValueWhereNothingAssemblesIsProvenInfeasible) {
  // Slider stroke [3.5, 5]: with the crank at π the slider would be at 2 (or −4).
  StatusOr<AssemblySession> session = AssemblySession::Create(SliderCrank(3.5, 5), Options());
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_EQ(session->modes().size(), 1u);
  const double before = session->current()->joint_values[3];
  StatusOr<DragResult> drag = session->Drag("A.theta", kPi);
  ASSERT_TRUE(drag.ok());
  EXPECT_EQ(drag->outcome, DragOutcome::kInfeasible);
  EXPECT_NE(drag->message.find("proven"), std::string::npos) << drag->message;
  EXPECT_EQ(session->current()->joint_values[3], before);
  // Part of the way is possible: x = cos a + √(9 − sin² a) ≥ 3.5 while cos a ≥ ~0.6.
  StatusOr<DragResult> partial = session->Drag("A.theta", 0.2);
  ASSERT_TRUE(partial.ok());
  EXPECT_EQ(partial->outcome, DragOutcome::kReached) << partial->message;
  EXPECT_FALSE(session->Drag("Z.theta", 1.0).ok());
}

TEST(AssemblySessionTest, DiagnosticsNameTheMovingJointsAndTheRedundantOnes) {
  // The four-bar moves with one freedom carried by all four joints.
  StatusOr<AssemblySession> four = AssemblySession::Create(FourBar(1, 3, 2.5, 3.5), Options());
  ASSERT_TRUE(four.ok());
  ASSERT_TRUE(four->Solve().ok());
  StatusOr<AssemblyDiagnostics> d = four->Diagnose();
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->degrees_of_freedom, 1) << d->summary;
  EXPECT_EQ(d->moving_variables.size(), 4u) << d->summary;
  EXPECT_EQ(d->dependent_conditions, 3);  // a planar loop seen as spatial
  // A door on two hinges along the same axis: the second hinge is redundant.
  AssemblyBuilder b;
  b.AddBody({"frame", true}).AddBody({"door"});
  b.AddJoint({"upper", JointType::kRevolute, "frame", At(0, 0, 2), "door", At(0, 0, 2), {}});
  b.AddJoint({"lower", JointType::kRevolute, "frame", At(0, 0, 0), "door", At(0, 0, 0), {}});
  StatusOr<AssemblySession> door = AssemblySession::Create(b.Build().value(), Options());
  ASSERT_TRUE(door.ok());
  ASSERT_TRUE(door->Solve().ok());
  ASSERT_TRUE(door->current().has_value());
  d = door->Diagnose();
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->degrees_of_freedom, 1) << d->summary;
  EXPECT_EQ(d->dependent_conditions, 5) << d->summary;
  EXPECT_EQ(d->redundant_joints.size(), 2u) << d->summary;  // either hinge alone suffices
}

// Two four-bars on one ground, each with its crank driven: independent parts. Their
// modes multiply (2 × 2), and a drag of one crank re-solves only its own linkage.
TEST(AssemblySessionTest, IndependentPartsAreSolvedSeparately) {
  AssemblyBuilder b;
  b.AddBody({"ground", true});
  for (const std::string side : {"L", "R"}) {
    const double y = side == "L" ? 0 : 10;
    b.AddBody({side + "crank"}).AddBody({side + "coupler"}).AddBody({side + "rocker"});
    b.AddJoint({side + "A", JointType::kRevolute, "ground", At(0, y), side + "crank", At(0), {{.value = 0.3}}});
    b.AddJoint({side + "B", JointType::kRevolute, side + "crank", At(1), side + "coupler", At(0), {}});
    b.AddJoint({side + "C", JointType::kRevolute, side + "coupler", At(3), side + "rocker", At(2.5), {}});
    b.AddJoint({side + "D", JointType::kRevolute, "ground", At(3.5, y), side + "rocker", At(0), {}});
  }
  StatusOr<Assembly> assembly = b.Build();
  ASSERT_TRUE(assembly.ok()) << assembly.status().message();
  StatusOr<AssemblySession> session = AssemblySession::Create(*assembly, Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  // Two parts of two modes each: both at their nearest, then each part's other mode with
  // the other part at its nearest (no product of the parts' modes).
  ASSERT_EQ(session->parts().size(), 2u);
  for (const PartReport& p : session->parts()) EXPECT_EQ(p.modes.size(), 2u);
  ASSERT_EQ(session->modes().size(), 3u);
  for (const AssemblyMode& m : session->modes()) EXPECT_TRUE(m.certified);
  const std::vector<double> before = session->current()->joint_values;
  StatusOr<DragResult> drag = session->Drag("LA.theta", 0.6);
  ASSERT_TRUE(drag.ok()) << drag.status().message();
  ASSERT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
  const std::vector<double>& after = session->current()->joint_values;
  for (size_t i = 4; i < 8; ++i) EXPECT_EQ(after[i], before[i]) << i;  // the right linkage
  EXPECT_EQ(session->last_report().variables.size(), 3u);  // only the left one was solved
  EXPECT_LT(std::min(std::abs(Wrapped(after[3] - RockerAngle(0.6, 1, 3, 2.5, 3.5, 1))),
                     std::abs(Wrapped(after[3] - RockerAngle(0.6, 1, 3, 2.5, 3.5, -1)))),
            1e-8);  // the left rocker on one of its closed-form branches
}

// Drags that alternate between two linkages: each drag re-solves only its own linkage,
// the other keeps the value it was dragged to, and a body hanging off a coupler (on no
// loop) follows it. Checked against planar kinematics written here.
TEST(AssemblySessionTest, AlternatingDragsKeepEachLinkageWhereItWasLeft) {
  const double c = 1, l = 3, r = 2.5, g = 3.5;
  AssemblyBuilder b;
  b.AddBody({"ground", true});
  for (const std::string side : {"L", "R"}) {
    const double y = side == "L" ? 0 : 10;
    b.AddBody({side + "crank"}).AddBody({side + "coupler"}).AddBody({side + "rocker"});
    b.AddJoint({side + "A", JointType::kRevolute, "ground", At(0, y), side + "crank", At(0), {}});
    b.AddJoint({side + "B", JointType::kRevolute, side + "crank", At(c), side + "coupler", At(0), {}});
    b.AddJoint({side + "C", JointType::kRevolute, side + "coupler", At(l), side + "rocker", At(r), {}});
    b.AddJoint({side + "D", JointType::kRevolute, "ground", At(g, y), side + "rocker", At(0), {}});
  }
  b.AddBody({"flag"});
  b.AddJoint({"F", JointType::kFixed, "Lcoupler", At(l / 2, 0.5), "flag", At(0), {}});
  StatusOr<Assembly> assembly = b.Build();
  ASSERT_TRUE(assembly.ok()) << assembly.status().message();
  StatusOr<AssemblySession> session = AssemblySession::Create(*assembly, Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  auto drag = [&](const char* variable, double value) {
    StatusOr<DragResult> d = session->Drag(variable, value);
    ASSERT_TRUE(d.ok()) << d.status().message();
    ASSERT_EQ(d->outcome, DragOutcome::kReached) << d->message;
  };
  drag("LA.theta", 0.6);
  drag("RA.theta", 0.9);
  drag("LA.theta", 0.2);
  drag("RA.theta", 1.1);
  drag("LA.theta", -0.3);
  const AssemblyMode& m = *session->current();
  EXPECT_NEAR(m.joint_values[0], -0.3, 1e-12);
  EXPECT_NEAR(m.joint_values[4], 1.1, 1e-12);
  // Each crank pin and rocker tip meet (the coupler's length), on a closed-form branch.
  for (const auto& [first, y, a] : {std::tuple{0, 0.0, -0.3}, std::tuple{4, 10.0, 1.1}}) {
    const double rocker = m.joint_values[static_cast<size_t>(first) + 3];
    EXPECT_LT(std::min(std::abs(Wrapped(rocker - RockerAngle(a, c, l, r, g, 1))),
                       std::abs(Wrapped(rocker - RockerAngle(a, c, l, r, g, -1)))),
              1e-8);
    const double px = c * std::cos(a), py = y + c * std::sin(a);
    const double qx = g + r * std::cos(rocker), qy = y + r * std::sin(rocker);
    EXPECT_NEAR(std::hypot(qx - px, qy - py), l, 1e-9);
  }
  // The flag: on the left coupler, half-way along it and 0.5 to its side.
  const Eigen::Matrix4d& coupler = m.poses[2];
  const Eigen::Vector4d flag_at = coupler * Eigen::Vector4d(l / 2, 0.5, 0, 1);
  const Eigen::Matrix4d& flag = m.poses[7];
  EXPECT_NEAR((flag.col(3) - flag_at).norm(), 0.0, 1e-9);
  const double pin_x = c * std::cos(-0.3), pin_y = c * std::sin(-0.3);
  EXPECT_NEAR(coupler(0, 3), pin_x, 1e-9);
  EXPECT_NEAR(coupler(1, 3), pin_y, 1e-9);
}

// A serial arm has no closed loop: its one mode is the host's placement, and dragging
// a joint moves the bodies beyond it, with plain kinematics.
TEST(AssemblySessionTest, AnOpenChainKeepsThePlacementAndDrags) {
  AssemblyBuilder b;
  b.AddBody({"base", true}).AddBody({"upper"}).AddBody({"fore"});
  b.AddJoint({"shoulder", JointType::kRevolute, "base", At(0), "upper", At(0), {}});
  b.AddJoint({"elbow", JointType::kRevolute, "upper", At(2), "fore", At(0), {}});
  StatusOr<AssemblySession> session = AssemblySession::Create(b.Build().value(), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  // The host shows the arm with the shoulder at 0.3 and the elbow at −0.5.
  auto rz = [](double a, double x, double y) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<2, 2>() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    m(0, 3) = x;
    m(1, 3) = y;
    return m;
  };
  const Eigen::Matrix4d upper = rz(0.3, 0, 0);
  const Eigen::Matrix4d fore = rz(-0.2, 2 * std::cos(0.3), 2 * std::sin(0.3));
  ASSERT_TRUE(session->SetPlacement({Eigen::Matrix4d::Identity(), upper, fore}).ok());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_EQ(session->modes().size(), 1u);
  EXPECT_NEAR(session->current()->distance, 0.0, 1e-12);
  EXPECT_NEAR(session->current()->joint_values[1], -0.5, 1e-12);
  StatusOr<DragResult> drag = session->Drag("shoulder.theta", 1.0);
  ASSERT_TRUE(drag.ok()) << drag.status().message();
  EXPECT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
  const Eigen::Matrix4d& moved = session->current()->poses[2];
  EXPECT_NEAR(moved(0, 3), 2 * std::cos(1.0), 1e-12);
  EXPECT_NEAR(moved(1, 3), 2 * std::sin(1.0), 1e-12);
  EXPECT_NEAR(std::atan2(moved(1, 0), moved(0, 0)), 0.5, 1e-12);  // the elbow kept −0.5
}

TEST(AssemblySessionTest, PlacementRoundTripsThroughJointValues) {
  const Assembly a = SliderCrank(-5, 5);
  StatusOr<AssemblySession> session = AssemblySession::Create(a, Options());
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(session->Solve().ok());
  for (const AssemblyMode& m : session->modes()) {
    const std::vector<double> q = JointValuesFromPlacements(a, m.poses);
    ASSERT_EQ(q.size(), m.joint_values.size());
    for (size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(Wrapped(q[i] - m.joint_values[i]), 0.0, 1e-9);
  }
}

// A block on two parallel slides: P2.d follows P1.d over a vast travel.
Assembly DoubleSlide() {
  Frame along_x;
  along_x.z = {1, 0, 0};
  along_x.x = {0, 1, 0};
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"block"});
  b.AddJoint({"P1", JointType::kPrismatic, "ground", along_x, "block", along_x, {{.value = 0.0}}});
  b.AddJoint({"P2", JointType::kPrismatic, "ground", along_x, "block", along_x,
              {{.range = Range{-1e7, 1e7}}}});
  StatusOr<Assembly> a = b.Build();
  EXPECT_TRUE(a.ok()) << a.status().message();
  return a.value();
}

TEST(AssemblySessionTest, ADragTooLongForItsStepBudgetIsRefusedUpFront) {
  // 1e6 in steps of 0.05 were 2e7 solves (hours); now an error before the first one.
  StatusOr<AssemblySession> session = AssemblySession::Create(DoubleSlide(), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_TRUE(session->current().has_value());
  StatusOr<DragResult> far = session->Drag("P1.d", 1e6);
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.status().message().find("max_drag_solves"), std::string::npos) << far.status().message();
  EXPECT_EQ(session->current()->joint_values[0], 0.0);  // not moved
  // Within the budget the same drag works.
  StatusOr<DragResult> near = session->Drag("P1.d", 0.5);
  ASSERT_TRUE(near.ok()) << near.status().message();
  EXPECT_EQ(near->outcome, DragOutcome::kReached) << near->message;
  EXPECT_NEAR(session->current()->joint_values[1], 0.5, 1e-9);
  SessionOptions options = Options();
  options.max_drag_solves = 0;
  EXPECT_FALSE(AssemblySession::Create(DoubleSlide(), options).ok());
}

TEST(AssemblySessionTest, AnAngleFarAwayIsDraggedToModuloATurn) {
  // A Grashof crank turns fully; 1e300 rad (and 1e6 turns) used to be walked in steps of
  // 0.05 for ever. It is the angle fmod(1e300, 2π), less than a turn away.
  StatusOr<AssemblySession> session = AssemblySession::Create(FourBar(1, 3, 2.5, 3.5), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  const double start = session->current()->joint_values[0];
  for (const double target : {1e300, -1e300, start + 2e6 * kPi + 0.3}) {
    SCOPED_TRACE(target);
    const double before = session->current()->joint_values[0];
    StatusOr<DragResult> drag = session->Drag("A.theta", target);
    ASSERT_TRUE(drag.ok()) << drag.status().message();
    EXPECT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
    EXPECT_NEAR(Wrapped(drag->reached - std::fmod(target, 2 * kPi)), 0.0, 1e-8);
    EXPECT_LT(std::abs(drag->reached - before), 2 * kPi);
    EXPECT_EQ(target > before, drag->reached > before);  // the same way round
    EXPECT_LE(drag->steps, 1000);  // a turn is 126 steps of 0.05
  }
}

TEST(AssemblySessionTest, ALoopTooLargeIsRefusedBeforeItIsExpanded) {
  // A ring of 40 revolute joints: its loop product would have 2^40 terms.
  AssemblyBuilder b;
  const int n = 40;
  for (int i = 0; i < n; ++i) b.AddBody({"b" + std::to_string(i), i == 0});
  for (int i = 0; i < n; ++i) {
    b.AddJoint({"J" + std::to_string(i), JointType::kRevolute, "b" + std::to_string(i), At(1),
                "b" + std::to_string((i + 1) % n), At(0), {}});
  }
  StatusOr<Assembly> ring = b.Build();
  ASSERT_TRUE(ring.ok()) << ring.status().message();
  StatusOr<AssemblySession> session = AssemblySession::Create(*ring, Options());
  ASSERT_FALSE(session.ok());
  EXPECT_NE(session.status().message().find("40 unknown joint variables; at most 14"), std::string::npos)
      << session.status().message();
  EXPECT_NE(session.status().message().find("J0"), std::string::npos) << session.status().message();
}

// Each failure has the code a host acts on, whatever its wording.
TEST(AssemblySessionTest, ErrorsCarryTheirCodes) {
  StatusOr<AssemblySession> session = AssemblySession::Create(SliderCrank(-5, 5), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  EXPECT_EQ(session->Drag("A.theta", 1.0).status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(session->Diagnose().status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(session->SelectMode(0).code(), StatusCode::kNotFound);
  ASSERT_TRUE(session->Solve().ok());
  EXPECT_EQ(session->Drag("Z.theta", 1.0).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(session->Drag("B.theta", std::nan("")).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(session->SelectMode(2).code(), StatusCode::kNotFound);  // two modes
  EXPECT_EQ(session->SetPlacement({}).code(), StatusCode::kInvalidArgument);
  SessionOptions bad = Options();
  bad.strategy = "fast";
  StatusOr<AssemblySession> refused = AssemblySession::Create(SliderCrank(-5, 5), bad);
  EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("strategy"), std::string::npos) << refused.status().message();
  bad = Options();
  bad.solver.time_limit_s = -1;
  refused = AssemblySession::Create(SliderCrank(-5, 5), bad);
  EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("time_limit_s"), std::string::npos) << refused.status().message();
}

TEST(AssemblySessionTest, TheStrategyIsTheSessions) {
  for (const std::string strategy : {"auto", "plain"}) {
    SessionOptions options = Options();
    options.strategy = strategy;
    options.motion_modes = MotionModes::kProjection;  // one search, whose report names it
    StatusOr<AssemblySession> session = AssemblySession::Create(SliderCrank(-5, 5), options);
    ASSERT_TRUE(session.ok()) << session.status().message();
    ASSERT_TRUE(session->Solve().ok());
    EXPECT_EQ(session->last_report().strategy, strategy);
    EXPECT_EQ(session->modes().size(), 2u);
  }
}

// The four-bar's whole motion at σ = 1e-6 would take tens of seconds (asked as the
// projection: the modes at the placement hold its freedom and take milliseconds).
SessionOptions LongSolve() {
  SessionOptions options = Options();
  options.solver.sigma = 1e-6;
  options.motion_modes = MotionModes::kProjection;
  return options;
}

TEST(AssemblySessionTest, ATimeLimitCutsTheSolveShortAndSaysSo) {
  SessionOptions options = LongSolve();
  options.solver.time_limit_s = 0.2;
  StatusOr<AssemblySession> session = AssemblySession::Create(FourBar(1, 3, 2.5, 3.5), options);
  ASSERT_TRUE(session.ok()) << session.status().message();
  Status solved = Status::Internal("not run");
  const double seconds = testing::SecondsTaken([&] { solved = session->Solve(); });
  ASSERT_TRUE(solved.ok()) << solved.message();
  EXPECT_LT(seconds, 5.0);
  EXPECT_FALSE(session->complete());
  EXPECT_EQ(session->last_report().summary.termination, Termination::kTimeLimit);
  EXPECT_NE(session->last_report().summary.message.find("time_limit_s = 0.2"), std::string::npos)
      << session->last_report().summary.message;
}

TEST(AssemblySessionTest, ACancelFromAnotherThreadEndsALongSolvePromptly) {
  StatusOr<AssemblySession> session = AssemblySession::Create(FourBar(1, 3, 2.5, 3.5), LongSolve());
  ASSERT_TRUE(session.ok()) << session.status().message();
  Status solved = Status::Ok();
  double seconds = 0;
  {
    const testing::RunLater cancel(0.2, [&] { session->Cancel(); });
    seconds = testing::SecondsTaken([&] { solved = session->Solve(); });
  }
  EXPECT_EQ(solved.code(), StatusCode::kCancelled) << solved.message();
  EXPECT_GE(seconds, 0.2);
  EXPECT_LT(seconds, 5.0);
  EXPECT_TRUE(session->modes().empty());
  EXPECT_FALSE(session->current().has_value());
}

// A cancelled solve leaves what the last one found: the modes, the mode the host
// selected, the report. (Cancelled here from the progress callback, on the solving
// thread, so that it always lands inside the solve.)
TEST(AssemblySessionTest, ACancelledSolveLeavesTheLastSolve) {
  StatusOr<AssemblySession> session = AssemblySession::Create(SliderCrank(-5, 5), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_EQ(session->modes().size(), 2u);
  ASSERT_TRUE(session->SelectMode(1).ok());
  const std::vector<AssemblyMode> modes = session->modes();
  const std::vector<double> current = session->current()->joint_values;
  const std::int64_t boxes = session->last_report().summary.processed_boxes;
  int calls = 0;
  session->SetProgress([&](double) {
    ++calls;
    session->Cancel();
  });
  EXPECT_EQ(session->Solve().code(), StatusCode::kCancelled);
  EXPECT_GE(calls, 1);
  ASSERT_EQ(session->modes().size(), modes.size());
  for (size_t k = 0; k < modes.size(); ++k) EXPECT_EQ(session->modes()[k].joint_values, modes[k].joint_values);
  EXPECT_EQ(session->current()->joint_values, current);  // still the selected mode
  EXPECT_EQ(session->last_report().summary.processed_boxes, boxes);
  EXPECT_EQ(session->dimension(), 0);
  EXPECT_TRUE(session->complete());
}

// A cancel made before a solve or a drag starts is not lost: that one stops at once and
// changes nothing, and the cancel is used up, so the next one runs.
TEST(AssemblySessionTest, ACancelBeforeASolveOrDragStopsThatOneOnly) {
  StatusOr<AssemblySession> session = AssemblySession::Create(SliderCrank(-5, 5), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  session->Cancel();
  EXPECT_EQ(session->Solve().code(), StatusCode::kCancelled);
  EXPECT_TRUE(session->modes().empty());
  EXPECT_FALSE(session->current().has_value());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_EQ(session->modes().size(), 2u);
  const AssemblyMode before = *session->current();
  session->Cancel();
  StatusOr<DragResult> drag = session->Drag("A.theta", 1.2);
  EXPECT_EQ(drag.status().code(), StatusCode::kCancelled);
  EXPECT_EQ(session->current()->joint_values, before.joint_values);
  EXPECT_EQ(session->assembly().joints()[0].setting(0).value, 0.4);  // still driven at 0.4
  ASSERT_EQ(session->modes().size(), 2u);
  drag = session->Drag("A.theta", 1.2);
  ASSERT_TRUE(drag.ok()) << drag.status().message();
  EXPECT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
  EXPECT_EQ(session->current()->joint_values[0], 1.2);
}

// Sessions made from one SessionOptions have flags of their own; a token passed to
// Create is the session's.
TEST(AssemblySessionTest, EachSessionHasItsOwnCancelFlag) {
  const SessionOptions options = Options();
  StatusOr<AssemblySession> one = AssemblySession::Create(SliderCrank(-5, 5), options);
  StatusOr<AssemblySession> two = AssemblySession::Create(SliderCrank(-5, 5), options);
  ASSERT_TRUE(one.ok() && two.ok());
  one->Cancel();
  EXPECT_TRUE(two->Solve().ok());
  EXPECT_EQ(one->Solve().code(), StatusCode::kCancelled);
  const CancelToken mine;
  StatusOr<AssemblySession> three = AssemblySession::Create(SliderCrank(-5, 5), options, mine);
  ASSERT_TRUE(three.ok());
  mine.Cancel();
  EXPECT_EQ(three->Solve().code(), StatusCode::kCancelled);
  EXPECT_FALSE(mine.cancelled());  // used up by that solve
  EXPECT_TRUE(three->Solve().ok());
}

TEST(AssemblySessionTest, ProgressOfASolveAndADragNeverDecreasesAndReachesOne) {
  StatusOr<AssemblySession> session = AssemblySession::Create(FourBar(1, 3, 2.5, 3.5), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  testing::ProgressLog solve;
  session->SetProgress(solve.Callback());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_TRUE(session->complete());
  EXPECT_EQ(solve.Problems(), "");
  EXPECT_TRUE(solve.ReportedOnTheWay());  // the planner's race over the root boxes
  EXPECT_TRUE(solve.ReachedOne());
  testing::ProgressLog drag;
  session->SetProgress(drag.Callback());
  StatusOr<DragResult> dragged = session->Drag("A.theta", session->current()->joint_values[0] + 0.5);
  ASSERT_TRUE(dragged.ok()) << dragged.status().message();
  ASSERT_EQ(dragged->outcome, DragOutcome::kReached);
  EXPECT_EQ(drag.Problems(), "");
  EXPECT_TRUE(drag.ReportedOnTheWay());  // ten steps of 0.05
  EXPECT_TRUE(drag.ReachedOne());
  const size_t reported = drag.shares().size();
  session->SetProgress(nullptr);
  ASSERT_TRUE(session->Solve().ok());
  EXPECT_EQ(drag.shares().size(), reported);  // nothing more reported
}

// The whole motion of a Grashof crank-rocker: both assembly branches, each over the
// whole turn of the crank, every mode on the closed form of its branch.
TEST(AssemblySessionTest, TheWholeMotionSetCoversBothBranchesOverTheWholeTurn) {
  const double c = 1, l = 3, r = 2.5, g = 3.5;
  SessionOptions options = Options();
  options.motion_modes = MotionModes::kWholeSet;
  StatusOr<AssemblySession> session = AssemblySession::Create(FourBar(c, l, r, g), options);
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->Solve().ok());
  EXPECT_EQ(session->dimension(), 1);
  ASSERT_GT(session->modes().size(), 100u);
  std::vector<double> cranks[2];  // per branch
  for (const AssemblyMode& m : session->modes()) {
    const double a = m.joint_values[0];
    const double up = std::abs(Wrapped(m.joint_values[3] - RockerAngle(a, c, l, r, g, 1)));
    const double down = std::abs(Wrapped(m.joint_values[3] - RockerAngle(a, c, l, r, g, -1)));
    ASSERT_LT(std::min(up, down), 1e-8) << "crank " << a;
    EXPECT_FALSE(m.certified);
    cranks[up < down ? 0 : 1].push_back(Wrapped(a));
  }
  for (std::vector<double>& branch : cranks) {
    ASSERT_FALSE(branch.empty());
    std::sort(branch.begin(), branch.end());
    double gap = branch.front() + 2 * kPi - branch.back();  // across ±π
    for (size_t k = 1; k < branch.size(); ++k) gap = std::max(gap, branch[k] - branch[k - 1]);
    EXPECT_LT(gap, 0.2);
  }
  // The nearest mode first, as with one mode.
  for (size_t k = 1; k < session->modes().size(); ++k) {
    EXPECT_LE(session->modes()[k - 1].distance, session->modes()[k].distance);
  }
}

}  // namespace
}  // namespace constraint
