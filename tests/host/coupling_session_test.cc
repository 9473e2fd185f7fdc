// Couplings in a host session (README, "Couplings"): dragging a gear turns the gear it
// meshes with, on no loop and into a four-bar's crank, and dragging the driven side turns
// the driving one. Expected angles are closed forms written in the test (θ_b = ratio·θ_a
// + offset, the four-bar's rocker from two circles), read back from the session's 4×4
// poses.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "../model/motion_matrices.h"
#include "constraint/host/assembly_session.h"

namespace constraint {
namespace {

using testing::Mat4;
using testing::RotZ;
using testing::Trans;

constexpr double kPi = std::numbers::pi;

using testing::At;

double Wrapped(double a) { return std::remainder(a, 2 * kPi); }
double AngleOf(const Mat4& m) { return std::atan2(m(1, 0), m(0, 0)); }

SessionOptions Options(MotionModes motion = MotionModes::kModesAtPlacement) {
  SessionOptions o;
  o.solver.sigma = 1e-2;  // the modes come from Newton refinement either way
  o.motion_modes = motion;
  return o;
}

// Pinion on hinge P at the origin, wheel on hinge W at (3, 0): W = −2·P + offset, the
// offset taken from the placement.
constexpr double kRatio = -2.0;
Assembly GearPair() {
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"pinion"}).AddBody({"wheel"});
  b.AddJoint({"P", JointType::kRevolute, "ground", At(0), "pinion", At(0), {}});
  b.AddJoint({"W", JointType::kRevolute, "ground", At(3), "wheel", At(0), {}});
  b.AddCoupling({"mesh", CouplingKind::kGear, "P", 0, "W", 0, kRatio});
  StatusOr<Assembly> a = b.Build();
  EXPECT_TRUE(a.ok()) << a.status().message();
  return a.value();
}

TEST(CouplingSessionTest, DraggingThePinionTurnsTheWheelByTheRatio) {
  const double p0 = 0.3, w0 = 0.5;
  const double offset = w0 - kRatio * p0;  // what the placement shows
  for (const MotionModes motion : {MotionModes::kModesAtPlacement, MotionModes::kProjection}) {
    StatusOr<AssemblySession> session = AssemblySession::Create(GearPair(), Options(motion));
    ASSERT_TRUE(session.ok()) << session.status().message();
    ASSERT_TRUE(session->SetPlacement({Mat4::Identity(), RotZ(p0), Trans(3, 0, 0) * RotZ(w0)}).ok());
    ASSERT_TRUE(session->Solve().ok());
    ASSERT_TRUE(session->current().has_value());
    const std::vector<Mat4>& poses = session->current()->poses;
    EXPECT_NEAR(Wrapped(AngleOf(poses[1]) - p0), 0.0, 1e-9);
    EXPECT_NEAR(Wrapped(AngleOf(poses[2]) - (kRatio * p0 + offset)), 0.0, 1e-9);
    // Two free hinges, one freedom taken by the mesh.
    StatusOr<AssemblyDiagnostics> diagnosed = session->Diagnose();
    ASSERT_TRUE(diagnosed.ok()) << diagnosed.status().message();
    EXPECT_EQ(diagnosed->degrees_of_freedom, 1) << diagnosed->summary;
    // Through θ = π, where the pinion's angle wraps into its turn.
    for (int k = 1; k <= 14; ++k) {
      const double p = p0 + 0.25 * k;
      StatusOr<DragResult> drag = session->Drag("P.theta", p);
      ASSERT_TRUE(drag.ok()) << drag.status().message();
      ASSERT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
      const std::vector<Mat4>& q = session->current()->poses;
      EXPECT_NEAR(Wrapped(AngleOf(q[1]) - p), 0.0, 1e-9) << "step " << k;
      EXPECT_NEAR(Wrapped(AngleOf(q[2]) - (kRatio * p + offset)), 0.0, 1e-9) << "step " << k;
      // The wheel sits on its pivot.
      EXPECT_NEAR(q[2](0, 3), 3.0, 1e-12);
      EXPECT_NEAR(q[2](1, 3), 0.0, 1e-12);
    }
  }
}

TEST(CouplingSessionTest, DraggingTheWheelTurnsThePinionBackAlongItsTurn) {
  // The driven side dragged: the pinion follows, P = (W − offset)/ratio, the solution of
  // its turn nearest where it was (the wheel turns once per half turn of the pinion).
  const double p0 = -0.2, w0 = 1.0;
  const double offset = w0 - kRatio * p0;
  StatusOr<AssemblySession> session = AssemblySession::Create(GearPair(), Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->SetPlacement({Mat4::Identity(), RotZ(p0), Trans(3, 0, 0) * RotZ(w0)}).ok());
  ASSERT_TRUE(session->Solve().ok());
  for (int k = 1; k <= 8; ++k) {
    const double w = w0 - 0.4 * k;
    StatusOr<DragResult> drag = session->Drag("W.theta", w);
    ASSERT_TRUE(drag.ok()) << drag.status().message();
    ASSERT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
    const std::vector<Mat4>& q = session->current()->poses;
    const double p = p0 + (w - w0) / kRatio;  // continuous from where it started
    EXPECT_NEAR(Wrapped(AngleOf(q[2]) - w), 0.0, 1e-9) << "step " << k;
    EXPECT_NEAR(Wrapped(AngleOf(q[1]) - p), 0.0, 1e-9) << "step " << k;
    EXPECT_NEAR(Wrapped(AngleOf(q[2]) - (kRatio * AngleOf(q[1]) + offset)), 0.0, 1e-9) << "step " << k;
  }
}

// The rocker pivot angle of a four-bar at crank angle a, on the branch `sign`, from the
// intersection of the circles about the crank pin (radius l) and the rocker pivot (r).
double RockerAngle(double a, double c, double l, double r, double g, double sign) {
  const double px = c * std::cos(a), py = c * std::sin(a);
  const double dx = px - g, dy = py;
  const double d = std::hypot(dx, dy);
  const double along = (r * r - l * l + d * d) / (2 * d);
  const double across = std::sqrt(std::max(0.0, r * r - along * along));
  return std::atan2(dy, dx) + sign * std::atan2(across, along);
}

TEST(CouplingSessionTest, AGearOnTheCrankOfAFourBarDrivesTheLinkage) {
  // Grashof crank-rocker (the crank turns fully); a gear G on the ground meshes with the
  // crank: A = −2·G + offset. G is on no loop; dragging it drives the crank, and the
  // four-bar follows on its branch.
  const double c = 1, l = 3, r = 2.5, g = 3.5;
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"coupler"}).AddBody({"rocker"}).AddBody({"gear"});
  b.AddJoint({"A", JointType::kRevolute, "ground", At(0), "crank", At(0), {}});
  b.AddJoint({"B", JointType::kRevolute, "crank", At(c), "coupler", At(0), {}});
  b.AddJoint({"C", JointType::kRevolute, "coupler", At(l), "rocker", At(r), {}});
  b.AddJoint({"D", JointType::kRevolute, "ground", At(g), "rocker", At(0), {}});
  b.AddJoint({"G", JointType::kRevolute, "ground", At(0, -3), "gear", At(0), {}});
  b.AddCoupling({"mesh", CouplingKind::kGear, "G", 0, "A", 0, kRatio});
  StatusOr<Assembly> assembly = b.Build();
  ASSERT_TRUE(assembly.ok()) << assembly.status().message();

  // An assembled placement on the branch sign = +1.
  const double sign = 1.0, a0 = 0.7, g0 = 0.4;
  const double offset = a0 - kRatio * g0;
  auto placement = [&](double a, double gear) {
    const double phi = RockerAngle(a, c, l, r, g, sign);
    const Eigen::Vector2d pin(c * std::cos(a), c * std::sin(a));
    const Eigen::Vector2d tip(g + r * std::cos(phi), r * std::sin(phi));
    const double psi = std::atan2(tip.y() - pin.y(), tip.x() - pin.x());
    return std::vector<Mat4>{Mat4::Identity(), RotZ(a), Trans(pin.x(), pin.y(), 0) * RotZ(psi),
                             Trans(g, 0, 0) * RotZ(phi), Trans(0, -3, 0) * RotZ(gear)};
  };
  StatusOr<AssemblySession> session = AssemblySession::Create(*assembly, Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->SetPlacement(placement(a0, g0)).ok());
  ASSERT_TRUE(session->Solve().ok());
  ASSERT_TRUE(session->current().has_value());
  EXPECT_EQ(session->dimension(), 1);
  // The four-bar's one freedom, and the gear's taken by the mesh.
  StatusOr<AssemblyDiagnostics> diagnosed = session->Diagnose();
  ASSERT_TRUE(diagnosed.ok()) << diagnosed.status().message();
  EXPECT_EQ(diagnosed->degrees_of_freedom, 1) << diagnosed->summary;
  for (int k = 1; k <= 6; ++k) {
    const double gear = g0 + 0.15 * k;
    StatusOr<DragResult> drag = session->Drag("G.theta", gear);
    ASSERT_TRUE(drag.ok()) << drag.status().message();
    ASSERT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
    const std::vector<Mat4>& q = session->current()->poses;
    const double a = kRatio * gear + offset;
    EXPECT_NEAR(Wrapped(AngleOf(q[4]) - gear), 0.0, 1e-9) << "step " << k;
    EXPECT_NEAR(Wrapped(AngleOf(q[1]) - AngleOf(q[4]) * kRatio - offset), 0.0, 1e-9) << "step " << k;
    const std::vector<Mat4> expected = placement(a, gear);
    for (size_t body = 1; body < expected.size(); ++body) {
      EXPECT_LT((q[body] - expected[body]).cwiseAbs().maxCoeff(), 1e-8) << "step " << k << ", body " << body;
    }
  }
  // The gear is driven now, and through the mesh the crank: nothing moves.
  diagnosed = session->Diagnose();
  ASSERT_TRUE(diagnosed.ok()) << diagnosed.status().message();
  EXPECT_EQ(diagnosed->degrees_of_freedom, 0) << diagnosed->summary;
}

TEST(CouplingSessionTest, TwoFourBarsWhoseCranksMeshMoveTogether) {
  // Two crank-rockers side by side; their cranks mesh (B.A = −2·L.A + offset). Dragging
  // the left crank drives the right one through the coupling: both linkages follow.
  const double c = 1, l = 3, r = 2.5, g = 3.5, shift = 10;
  AssemblyBuilder b;
  b.AddBody({"ground", true});
  for (const std::string side : {"L", "R"}) {
    const double x = side == "L" ? 0 : shift;
    b.AddBody({side + "crank"}).AddBody({side + "coupler"}).AddBody({side + "rocker"});
    b.AddJoint({side + "A", JointType::kRevolute, "ground", At(x), side + "crank", At(0), {}});
    b.AddJoint({side + "B", JointType::kRevolute, side + "crank", At(c), side + "coupler", At(0), {}});
    b.AddJoint({side + "C", JointType::kRevolute, side + "coupler", At(l), side + "rocker", At(r), {}});
    b.AddJoint({side + "D", JointType::kRevolute, "ground", At(x + g), side + "rocker", At(0), {}});
  }
  b.AddCoupling({"mesh", CouplingKind::kGear, "LA", 0, "RA", 0, kRatio});
  StatusOr<Assembly> assembly = b.Build();
  ASSERT_TRUE(assembly.ok()) << assembly.status().message();
  const double sign = 1.0, left0 = 0.5, right0 = -0.4;
  const double offset = right0 - kRatio * left0;
  auto linkage = [&](double x, double a) {
    const double phi = RockerAngle(a, c, l, r, g, sign);
    const Eigen::Vector2d pin(c * std::cos(a), c * std::sin(a));
    const Eigen::Vector2d tip(g + r * std::cos(phi), r * std::sin(phi));
    const double psi = std::atan2(tip.y() - pin.y(), tip.x() - pin.x());
    return std::vector<Mat4>{Trans(x, 0, 0) * RotZ(a), Trans(x + pin.x(), pin.y(), 0) * RotZ(psi),
                             Trans(x + g, 0, 0) * RotZ(phi)};
  };
  auto placement = [&](double left) {
    std::vector<Mat4> poses = {Mat4::Identity()};
    for (const Mat4& m : linkage(0, left)) poses.push_back(m);
    for (const Mat4& m : linkage(shift, kRatio * left + offset)) poses.push_back(m);
    return poses;
  };
  StatusOr<AssemblySession> session = AssemblySession::Create(*assembly, Options());
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->SetPlacement(placement(left0)).ok());
  ASSERT_TRUE(session->Solve().ok());
  EXPECT_EQ(session->dimension(), 1);  // two freedoms, one taken by the mesh
  for (int k = 1; k <= 4; ++k) {
    const double left = left0 - 0.1 * k;
    StatusOr<DragResult> drag = session->Drag("LA.theta", left);
    ASSERT_TRUE(drag.ok()) << drag.status().message();
    ASSERT_EQ(drag->outcome, DragOutcome::kReached) << drag->message;
    const std::vector<Mat4>& q = session->current()->poses;
    EXPECT_NEAR(Wrapped(AngleOf(q[4]) - (kRatio * AngleOf(q[1]) + offset)), 0.0, 1e-9) << "step " << k;
    const std::vector<Mat4> expected = placement(left);
    for (size_t body = 1; body < expected.size(); ++body) {
      EXPECT_LT((q[body] - expected[body]).cwiseAbs().maxCoeff(), 1e-8) << "step " << k << ", body " << body;
    }
  }
}

TEST(CouplingSessionTest, GearsThatBothDriveDisagreeAndNothingAssembles) {
  // The wheel driven at 0.5 with the offset 0 given: the pinion follows it, −2·P ≡ 0.5
  // (mod 2π), nearest the placement (0): P = −0.25. Dragging the pinion then drives both
  // sides at angles the mesh does not allow: infeasible, and the assembly does not move.
  AssemblyBuilder b;
  b.AddBody({"ground", true}).AddBody({"pinion"}).AddBody({"wheel"});
  b.AddJoint({"P", JointType::kRevolute, "ground", At(0), "pinion", At(0), {}});
  b.AddJoint({"W", JointType::kRevolute, "ground", At(3), "wheel", At(0), {{.value = 0.5}}});
  b.AddCoupling({"mesh", CouplingKind::kGear, "P", 0, "W", 0, kRatio, 0.0});
  StatusOr<Assembly> assembly = b.Build();
  ASSERT_TRUE(assembly.ok()) << assembly.status().message();
  for (const MotionModes motion : {MotionModes::kModesAtPlacement, MotionModes::kProjection}) {
    StatusOr<AssemblySession> session = AssemblySession::Create(*assembly, Options(motion));
    ASSERT_TRUE(session.ok()) << session.status().message();
    ASSERT_TRUE(session->Solve().ok());
    ASSERT_TRUE(session->current().has_value());
    const double before = session->current()->joint_values[0];
    EXPECT_NEAR(before, -0.25, 1e-12);
    EXPECT_NEAR(Wrapped(AngleOf(session->current()->poses[1]) + 0.25), 0.0, 1e-12);
    StatusOr<DragResult> drag = session->Drag("P.theta", before + 0.3);
    ASSERT_TRUE(drag.ok()) << drag.status().message();
    EXPECT_EQ(drag->outcome, DragOutcome::kInfeasible) << drag->message;
    EXPECT_EQ(session->current()->joint_values[0], before);
  }
}

TEST(CouplingSessionTest, DrivenSidesThatBreakTheMeshAssembleNothing) {
  // P driven at 0.2 and W at w with the offset 0: the mesh needs w ≡ −0.4 (mod 2π).
  for (const double w : {0.5, -0.4 + 2 * kPi}) {
    const bool holds = w != 0.5;
    AssemblyBuilder b;
    b.AddBody({"ground", true}).AddBody({"pinion"}).AddBody({"wheel"});
    b.AddJoint({"P", JointType::kRevolute, "ground", At(0), "pinion", At(0), {{.value = 0.2}}});
    b.AddJoint({"W", JointType::kRevolute, "ground", At(3), "wheel", At(0), {{.value = w}}});
    b.AddCoupling({"mesh", CouplingKind::kGear, "P", 0, "W", 0, kRatio, 0.0});
    StatusOr<Assembly> assembly = b.Build();
    ASSERT_TRUE(assembly.ok()) << assembly.status().message();
    for (const MotionModes motion : {MotionModes::kModesAtPlacement, MotionModes::kProjection}) {
      StatusOr<AssemblySession> session = AssemblySession::Create(*assembly, Options(motion));
      ASSERT_TRUE(session.ok()) << session.status().message();
      ASSERT_TRUE(session->Solve().ok());
      EXPECT_EQ(session->dimension(), holds ? 0 : -1) << w;
      EXPECT_EQ(session->modes().size(), holds ? 1u : 0u) << w;
      if (motion == MotionModes::kModesAtPlacement && !holds) {
        ASSERT_FALSE(session->parts().empty());
        EXPECT_EQ(session->parts().back().message.rfind(
                      "inconsistent: the coupling 'mesh' does not hold at the driven values", 0),
                  0u)
            << session->parts().back().message;
      }
    }
  }
}

}  // namespace
}  // namespace constraint
