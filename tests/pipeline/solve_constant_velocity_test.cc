// The constant-velocity joint through the whole CAD path (README, "Assembly form",
// compound joints; "The CAD path"). Expected values are computed here on plain 4×4
// matrices: the joint's definition (J's origin = I's origin, x_I·y_J + y_I·x_J = 0), the
// circle a hinged leg keeps a point on, and the homokinetic property a kinematician
// expects (the output shaft turns as the input does, at any bend).
#include <cmath>
#include <map>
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
constexpr double kPi = std::numbers::pi;
const testing::CompoundCase kCv{CompoundJointType::kConstantVelocity};

Frame FrameOf(const Mat4& m) {
  Frame f;
  f.origin = m.block<3, 1>(0, 3);
  f.x = m.block<3, 1>(0, 0);
  f.z = m.block<3, 1>(0, 2);
  return f;
}

Mat4 Scaled(Mat4 m, double size) {
  m.block<3, 1>(0, 3) *= size;
  return m;
}

CompoundJoint ConstantVelocity(const std::string& body_a, const Mat4& frame_a, const std::string& body_b,
                               const Mat4& frame_b) {
  CompoundJoint cv;
  cv.name = "cv";
  cv.type = CompoundJointType::kConstantVelocity;
  cv.body_a = body_a, cv.frame_a = FrameOf(frame_a);
  cv.body_b = body_b, cv.frame_b = FrameOf(frame_b);
  return cv;
}

// An assembly with the constant-velocity joint `cv` expanded into it: `bodies` (ground
// first) with their poses, then the chain's virtual bodies; the joints and couplings.
struct Built {
  Assembly assembly;
  std::vector<Mat4> placement;
};
std::optional<Built> Build(const std::vector<std::pair<Body, Mat4>>& bodies, const CompoundJoint& cv,
                           const std::vector<Joint>& joints) {
  std::map<std::string, Mat4> pose;
  for (const auto& [b, p] : bodies) pose[b.name] = p;
  const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(cv, pose.at(cv.body_a), pose.at(cv.body_b));
  EXPECT_TRUE(e.ok()) << e.status().message();
  if (!e.ok()) return std::nullopt;
  AssemblyBuilder builder;
  Built out;
  for (const auto& [b, p] : bodies) builder.AddBody(b), out.placement.push_back(p);
  for (size_t v = 0; v < e->bodies.size(); ++v) builder.AddBody(e->bodies[v]), out.placement.push_back(e->poses[v]);
  for (const Joint& j : e->joints) builder.AddJoint(j);
  for (const Coupling& k : e->couplings) builder.AddCoupling(k);
  for (const Joint& j : joints) builder.AddJoint(j);
  StatusOr<Assembly> a = builder.Build();
  EXPECT_TRUE(a.ok()) << a.status().message();
  if (!a.ok()) return std::nullopt;
  out.assembly = std::move(a).value();
  return out;
}

StatusOr<SolveReport> SolveAt(const Built& b) {
  Problem p;
  p.name = "cv";
  p.assembly = b.assembly;
  p.placement = b.placement;
  return SolveMechanism(p, p.solver);
}

// Body `to`'s pose from body `from`'s through the named revolutes (hand-written motions).
Mat4 ThroughRevolutes(const Assembly& a, Mat4 pose, const std::vector<std::string>& names,
                      const std::map<std::string, double>& value) {
  for (const std::string& n : names) {
    const Joint& j = a.joints()[static_cast<size_t>(*a.FindJoint(n))];
    pose = pose * j.frame_a.Transform() * testing::RotZ(value.at(n + ".theta")) *
           testing::RigidInverse(j.frame_b.Transform());
  }
  return pose;
}

// ground —cv— body, and ground —hinge (revolute)— leg —ball— body: the leg keeps a point
// of the body on a circle about the hinge's axis, which with the joint's two freedoms
// leaves finitely many configurations, a square system (7 unknowns: 6 closure
// conditions and the coupling).
// `bends`: the bends between the shafts (0: straight, z_J = −z_I), a negative one for a
// random bend; each at sizes 1e-3, 1 and 1e3, for two seeds.
void SolveLoops(const std::vector<double>& bends) {
  std::uniform_real_distribution<double> u(-1, 1), turn(-kPi, kPi), bend(0.2, 1.3);
  for (const unsigned seed : {1u, 3u}) {
    std::mt19937 rng(seed);
    for (const double size : {1e-3, 1.0, 1e3}) {
      for (double b : bends) {
        if (b < 0) b = bend(rng);
        const bool other_sheet = u(rng) < 0;
        SCOPED_TRACE(::testing::Message() << "seed " << seed << " size=" << size << " bend=" << b
                                          << (other_sheet ? " other sheet" : ""));
        const Mat4 fi = Scaled(testing::RandomRigid(rng), size), fj = Scaled(testing::RandomRigid(rng), size);
        const Mat4 rel = testing::ConstantVelocityRelative(turn(rng), kPi - b, other_sheet);
        const Mat4 pose_body = fi * rel * testing::RigidInverse(fj);
        // The hinge: an axis through c along z_r; the leg at a turn of it; the ball at
        // a point p_b of the body.
        const Mat4 hinge = Scaled(testing::RandomRigid(rng), size);
        const Mat4 pose_leg = hinge * testing::RotZ(turn(rng));
        const Eigen::Vector3d p_b(size * u(rng), size * u(rng), size * u(rng));
        const Eigen::Vector3d p = (pose_body * p_b.homogeneous()).head<3>();
        const Eigen::Vector3d c = hinge.block<3, 1>(0, 3), z_r = hinge.block<3, 1>(0, 2);
        const double radius = testing::LineDistance(p, c, z_r), height = (p - c).dot(z_r);
        Frame on_leg, on_body;
        on_leg.origin = (testing::RigidInverse(pose_leg) * p.homogeneous()).head<3>();
        on_body.origin = p_b;
        const CompoundJoint cv = ConstantVelocity("ground", fi, "body", fj);
        const std::optional<Built> built =
            Build({{{"ground", true}, Mat4::Identity()}, {{"body"}, pose_body}, {{"leg"}, pose_leg}}, cv,
                  {{"hinge", JointType::kRevolute, "ground", FrameOf(hinge), "leg", Frame{}, {}},
                   {"ball", JointType::kSpherical, "leg", on_leg, "body", on_body, {}}});
        ASSERT_TRUE(built.has_value());
        const StatusOr<SolveReport> report = SolveAt(*built);
        ASSERT_TRUE(report.ok()) << report.status().message();
        ASSERT_EQ(report->parts.size(), 1u);
        const PartReport& part = report->parts[0];
        EXPECT_TRUE(part.complete());
        EXPECT_EQ(part.dimension, 0);
        ASSERT_FALSE(part.modes.empty());
        for (const PartReport::Mode& mode : part.modes) {
          std::map<std::string, double> value;
          for (size_t v = 0; v < part.variables.size(); ++v) value[part.variables[v]] = mode.values[v];
          const Mat4 body = ThroughRevolutes(built->assembly, Mat4::Identity(), {"cv/I", "cv/y", "cv/J"}, value);
          const Mat4 wi = fi, wj = body * fj;
          EXPECT_LT(testing::ConstraintResidual(kCv, wi, wj, size), 1e-9);
          EXPECT_NEAR(std::remainder(value.at("cv/J.theta") - value.at("cv/I.theta"), 2 * kPi), 0.0, 1e-9);
          const Eigen::Vector3d at = (body * p_b.homogeneous()).head<3>();
          EXPECT_NEAR(testing::LineDistance(at, c, z_r) / size, radius / size, 1e-9);
          EXPECT_NEAR((at - c).dot(z_r) / size, height / size, 1e-9);
          EXPECT_TRUE(mode.certified);
        }
        // The placement is a configuration: the nearest mode is it.
        EXPECT_LT(part.modes[0].distance / size, 1e-6);
        ASSERT_TRUE(report->assembly.has_value());
        const Mat4& solved = report->assembly->configurations[0].poses[1];
        EXPECT_LT(testing::ConstraintResidual(kCv, fi, solved * fj, size), 1e-9);
      }
    }
  }
}

TEST(SolveConstantVelocityTest, ALoopHoldsTheJointStraightEveryModeCertified) { SolveLoops({0.0}); }

TEST(SolveConstantVelocityTest, ALoopHoldsTheJointAtARightAngleEveryModeCertified) { SolveLoops({kPi / 2}); }

TEST(SolveConstantVelocityTest, ALoopHoldsTheJointAtRandomBendsEveryModeCertified) { SolveLoops({-1.0}); }

// Two shafts on revolutes to the ground whose axes meet at the joint's centre at a bend:
// driving the input by φ turns the output by φ about its own direction (−z_J, since
// OndselSolver's J points back into the joint), whatever the bend.
TEST(SolveConstantVelocityTest, TheOutputShaftTurnsAsTheInputDoesAtAnyBend) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> bend(0.2, 1.3);
  for (const double size : {1e-3, 1.0, 1e3}) {
    for (const double b : {0.0, kPi / 2, bend(rng)}) {
      // The input axis and I: g1; the output axis and J: g2, the output's direction
      // (−z_J) the input's turned by the bend about x of g1.
      const Mat4 g1 = Scaled(testing::RandomRigid(rng), size);
      const Mat4 g2 = g1 * testing::RotX(b) * testing::RotX(kPi);
      for (const double phi : {0.3, 1.2, 2.6, -2.0}) {
        SCOPED_TRACE(::testing::Message() << "size=" << size << " bend=" << b << " phi=" << phi);
        Joint input{"input", JointType::kRevolute, "ground", FrameOf(g1), "shaft1", FrameOf(g1), {}};
        input.variables.resize(1);
        input.variables[0].value = phi;
        const CompoundJoint cv = ConstantVelocity("shaft1", g1, "shaft2", g2);
        // Both shafts shown where they are at φ = 0 (which also gives the joint its
        // sheet): the solver finds where the drive takes them.
        const std::optional<Built> built = Build(
            {{{"ground", true}, Mat4::Identity()}, {{"shaft1"}, Mat4::Identity()}, {{"shaft2"}, Mat4::Identity()}}, cv,
            {input, {"output", JointType::kRevolute, "ground", FrameOf(g2), "shaft2", FrameOf(g2), {}}});
        ASSERT_TRUE(built.has_value());
        const StatusOr<SolveReport> report = SolveAt(*built);
        ASSERT_TRUE(report.ok()) << report.status().message();
        ASSERT_EQ(report->parts.size(), 1u);
        const PartReport& part = report->parts[0];
        EXPECT_TRUE(part.complete());
        ASSERT_EQ(part.modes.size(), 1u);  // one output angle per input angle
        std::map<std::string, double> value;
        for (size_t v = 0; v < part.variables.size(); ++v) value[part.variables[v]] = part.modes[0].values[v];
        // About z_J the output turns by −φ: by φ about the shaft's direction −z_J.
        EXPECT_NEAR(std::remainder(value.at("output.theta") + phi, 2 * kPi), 0.0, 1e-9);
        const Mat4& shaft2 = report->assembly->configurations[0].poses[2];
        EXPECT_LT(testing::MaxAbsDifference(shaft2, g2 * testing::RotZ(-phi) * testing::RigidInverse(g2)) /
                      std::max(1.0, size),
                  1e-9);
        const Mat4& shaft1 = report->assembly->configurations[0].poses[1];
        EXPECT_LT(testing::MaxAbsDifference(shaft1, g1 * testing::RotZ(phi) * testing::RigidInverse(g1)) /
                      std::max(1.0, size),
                  1e-9);
        EXPECT_LT(testing::ConstraintResidual(kCv, shaft1 * g1, shaft2 * g2, size), 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace constraint
