// The compound joints' chains (compound_joint.h; README, "Assembly form", compound
// joints): every chain, composed from the hand-written motions of motion_matrices.h at
// random values, satisfies the joint's definition (compound_constraints.h), and its
// variables are independent (the Jacobian has full rank), so the chain leaves exactly the
// joint's degrees of freedom.
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "compound_constraints.h"
#include "constraint/model/compound_joint.h"
#include "motion_matrices.h"

namespace constraint {
namespace {

using testing::Mat4;

Frame RandomFrame(std::mt19937& rng, double size) {
  const Mat4 m = testing::RandomRigid(rng);
  Frame f;
  f.origin = size * m.block<3, 1>(0, 3);
  f.x = m.block<3, 1>(0, 0);
  f.z = m.block<3, 1>(0, 2);
  return f;
}

Mat4 Scaled(Mat4 m, double size) {
  m.block<3, 1>(0, 3) *= size;
  return m;
}

// body_b's pose through the chain at values q (in the order of the chain's variables).
Mat4 ChainPose(const CompoundExpansion& e, const std::string& body_a, const Mat4& pose_a,
               const std::vector<double>& q) {
  std::map<std::string, Mat4> pose = {{body_a, pose_a}};
  size_t at = 0;
  Mat4 last = pose_a;
  for (const Joint& j : e.joints) {
    const int n = testing::VariableCount(j.type);
    const std::vector<double> v(q.begin() + static_cast<long>(at), q.begin() + static_cast<long>(at) + n);
    at += static_cast<size_t>(n);
    last = pose.at(j.body_a) * j.frame_a.Transform() * testing::Motion(j.type, v) *
           testing::RigidInverse(j.frame_b.Transform());
    pose[j.body_b] = last;
  }
  return last;
}

TEST(CompoundJointTest, NamesRoundTrip) {
  for (std::string_view name : CompoundJointTypeNames()) {
    const std::optional<CompoundJointType> t = ParseCompoundJointType(name);
    ASSERT_TRUE(t.has_value()) << name;
    EXPECT_EQ(CompoundJointTypeName(*t), name);
  }
  EXPECT_FALSE(ParseCompoundJointType("gear").has_value());
}

TEST(CompoundJointTest, EveryChainSatisfiesItsDefinitionWithIndependentVariables) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), length(-2.0, 2.0);
  for (const double size : {1e-3, 1.0, 1e3}) {
    for (const testing::CompoundCase& c : testing::AllCases(size, rng)) {
      for (int trial = 0; trial < 4; ++trial) {
        SCOPED_TRACE(::testing::Message() << CompoundJointTypeName(c.type) << " d=" << c.distance
                                          << " offset=" << c.offset << " angle=" << c.angle
                                          << " size=" << size << " trial " << trial);
        CompoundJoint joint;
        joint.name = "j";
        joint.type = c.type;
        joint.body_a = "a", joint.body_b = "b";
        joint.frame_a = RandomFrame(rng, size);
        joint.frame_b = RandomFrame(rng, size);
        joint.distance = c.distance, joint.offset = c.offset, joint.angle = c.angle;
        const Mat4 pose_a = Scaled(testing::RandomRigid(rng), 10 * size);
        const Mat4 rel = testing::SatisfyingRelative(c, rng, size);
        const Mat4 wi = pose_a * joint.frame_a.Transform();
        const Mat4 pose_b = wi * rel * testing::RigidInverse(joint.frame_b.Transform());
        ASSERT_LT(testing::ConstraintResidual(c, wi, pose_b * joint.frame_b.Transform(), size), 1e-9);

        const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(joint, pose_a, pose_b);
        ASSERT_TRUE(e.ok()) << e.status().message();
        EXPECT_EQ(e->freedoms, testing::ExpectedFreedoms(c));
        EXPECT_EQ(e->bodies.size(), e->poses.size());
        int variables = 0;
        for (const Joint& j : e->joints) variables += testing::VariableCount(j.type);
        EXPECT_EQ(variables, e->freedoms);

        std::vector<double> q;
        for (const Joint& j : e->joints) {
          for (int i = 0; i < testing::VariableCount(j.type); ++i) {
            q.push_back(testing::IsLength(j.type, i) ? size * length(rng) : angle(rng));
          }
        }
        const Mat4 got_b = ChainPose(*e, "a", pose_a, q);
        EXPECT_LT(testing::ConstraintResidual(c, wi, got_b * joint.frame_b.Transform(), size), 1e-9);

        // Independent variables: the 12 entries of frame J in frame I, lengths over
        // size, have a Jacobian of full column rank (central differences).
        Eigen::MatrixXd jac(12, static_cast<Eigen::Index>(q.size()));
        auto entries = [&](const std::vector<double>& v) {
          const Mat4 r = testing::RigidInverse(wi) * ChainPose(*e, "a", pose_a, v) * joint.frame_b.Transform();
          Eigen::VectorXd out(12);
          for (int k = 0; k < 12; ++k) out(k) = r(k % 3, k / 3) / (k >= 9 ? size : 1.0);
          return out;
        };
        size_t at = 0;
        for (const Joint& j : e->joints) {
          for (int i = 0; i < testing::VariableCount(j.type); ++i, ++at) {
            const double h = testing::IsLength(j.type, i) ? 1e-6 * size : 1e-6;
            std::vector<double> plus = q, minus = q;
            plus[at] += h, minus[at] -= h;
            jac.col(static_cast<Eigen::Index>(at)) =
                (entries(plus) - entries(minus)) / (2 * h / (testing::IsLength(j.type, i) ? size : 1.0));
          }
        }
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jac);
        EXPECT_GT(svd.singularValues().minCoeff(), 1e-4) << svd.singularValues().transpose();
      }
    }
  }
}

TEST(CompoundJointTest, BadNumbersNameTheJointAndTheField) {
  CompoundJoint joint;
  joint.name = "tilt";
  joint.body_a = "a", joint.body_b = "b";
  const Mat4 id = Mat4::Identity();
  joint.type = CompoundJointType::kAngle;
  for (const double bad : {-0.1, 3.2, std::nan("")}) {
    joint.angle = bad;
    const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(joint, id, id);
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.status().message().find("joint 'tilt': angle: must be in [0, π]"), std::string::npos)
        << e.status().message();
  }
  joint.type = CompoundJointType::kSphSph;
  joint.distance = -1.0;
  StatusOr<CompoundExpansion> e = ExpandCompoundJoint(joint, id, id);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("joint 'tilt': distance: must be a finite length ≥ 0"),
            std::string::npos)
      << e.status().message();
  joint.type = CompoundJointType::kPointInPlane;
  joint.offset = std::numeric_limits<double>::infinity();
  e = ExpandCompoundJoint(joint, id, id);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("joint 'tilt': offset: must be finite"), std::string::npos);
  joint.offset = 0;
  joint.frame_a.z = Eigen::Vector3d::Zero();
  e = ExpandCompoundJoint(joint, id, id);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("joint 'tilt': frame_a."), std::string::npos) << e.status().message();
}

TEST(CompoundJointTest, TheAxisBranchIsThePlacements) {
  // Parallel axes with z_J = −z_I in the placement: every configuration of the chain
  // keeps z_J = −z_I (the chain cannot pass between the branches).
  CompoundJoint joint;
  joint.name = "p";
  joint.type = CompoundJointType::kParallelAxes;
  joint.body_a = "a", joint.body_b = "b";
  const Mat4 id = Mat4::Identity();
  const Mat4 pose_b = testing::Trans(1, 2, 3) * testing::RotX(std::numbers::pi) * testing::RotZ(0.4);
  const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(joint, id, pose_b);
  ASSERT_TRUE(e.ok());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<double> q;
    for (int k = 0; k < e->freedoms; ++k) q.push_back(u(rng));
    EXPECT_NEAR(ChainPose(*e, "a", id, q)(2, 2), -1.0, 1e-12);
  }
  // A fixed angle of π is the same branch whatever the placement.
  joint.type = CompoundJointType::kAngle;
  joint.angle = std::numbers::pi;
  const StatusOr<CompoundExpansion> pi = ExpandCompoundJoint(joint, id, id);
  ASSERT_TRUE(pi.ok());
  EXPECT_NEAR(ChainPose(*pi, "a", id, {0.3, 0.1, 0.2, 0.5})(2, 2), -1.0, 1e-12);
}

// The coupled chain's variables: each coupling's q_b set from its q_a (ratio, offset).
std::vector<double> Coupled(const CompoundExpansion& e, std::vector<double> q) {
  auto index = [&](const std::string& name) {
    size_t at = 0;
    for (const Joint& j : e.joints) {
      if (j.name == name) return at;
      at += static_cast<size_t>(testing::VariableCount(j.type));
    }
    ADD_FAILURE() << "no chain joint " << name;
    return size_t{0};
  };
  for (const Coupling& c : e.couplings) {
    q[index(c.joint_b) + static_cast<size_t>(c.variable_b)] =
        c.ratio * q[index(c.joint_a) + static_cast<size_t>(c.variable_a)] + c.offset.value_or(0.0);
  }
  return q;
}

// cos(α − γ)·sin²β of A = Rz(α)·Rx(β)·Rz(γ), from its entries: which sheet of the
// constant-velocity set A is on (+ for γ = α, − for γ = α + π).
double SheetSign(const Mat4& a) { return a(0, 2) * a(2, 0) - a(1, 2) * a(2, 1); }

TEST(CompoundJointTest, ConstantVelocityChainStaysOnThePlacementsSheetWithTwoFreedoms) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> turn(-3.0, 3.0), bend(0.2, 2.9);
  const testing::CompoundCase cv{CompoundJointType::kConstantVelocity};
  for (const double size : {1e-3, 1.0, 1e3}) {
    // β = π is straight (z_J = −z_I), π/2 a right-angle bend, and a random β.
    for (const double beta : {std::numbers::pi, std::numbers::pi / 2, bend(rng)}) {
      for (const bool other_sheet : {false, true}) {
        SCOPED_TRACE(::testing::Message() << "size=" << size << " beta=" << beta << " sheet " << other_sheet);
        CompoundJoint joint;
        joint.name = "cv";
        joint.type = CompoundJointType::kConstantVelocity;
        joint.body_a = "a", joint.body_b = "b";
        joint.frame_a = RandomFrame(rng, size);
        joint.frame_b = RandomFrame(rng, size);
        const Mat4 pose_a = Scaled(testing::RandomRigid(rng), 10 * size);
        const Mat4 rel = testing::ConstantVelocityRelative(turn(rng), beta, other_sheet);
        const Mat4 wi = pose_a * joint.frame_a.Transform();
        const Mat4 pose_b = wi * rel * testing::RigidInverse(joint.frame_b.Transform());
        ASSERT_LT(testing::ConstraintResidual(cv, wi, pose_b * joint.frame_b.Transform(), size), 1e-12);

        const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(joint, pose_a, pose_b);
        ASSERT_TRUE(e.ok()) << e.status().message();
        EXPECT_EQ(e->freedoms, 2);
        ASSERT_EQ(e->couplings.size(), 1u);
        EXPECT_EQ(e->couplings[0].ratio, 1.0);
        int variables = 0;
        for (const Joint& j : e->joints) variables += testing::VariableCount(j.type);
        EXPECT_EQ(variables - static_cast<int>(e->couplings.size()), e->freedoms);

        // The virtual bodies are where the chain meets the placement: each revolute of
        // the chain holds between the poses, and the coupled turns agree.
        std::map<std::string, Mat4> pose = {{"a", pose_a}, {"b", pose_b}};
        for (size_t v = 0; v < e->bodies.size(); ++v) pose[e->bodies[v].name] = e->poses[v];
        std::map<std::string, double> turn_of;
        for (const Joint& j : e->joints) {
          ASSERT_EQ(j.type, JointType::kRevolute);
          const Mat4 m = testing::RigidInverse(pose.at(j.body_a) * j.frame_a.Transform()) * pose.at(j.body_b) *
                         j.frame_b.Transform();
          EXPECT_LT(testing::MaxAbsDifference(m, testing::RotZ(std::atan2(m(1, 0), m(0, 0)))), 1e-9 * std::max(1.0, size))
              << j.name;
          turn_of[j.name] = std::atan2(m(1, 0), m(0, 0));
        }
        const Coupling& k = e->couplings[0];
        EXPECT_NEAR(std::remainder(turn_of.at(k.joint_b) - k.ratio * turn_of.at(k.joint_a) - k.offset.value_or(0), 2 * std::numbers::pi), 0.0, 1e-9);

        const double sheet = SheetSign(rel);
        for (int trial = 0; trial < 6; ++trial) {
          const std::vector<double> q = Coupled(*e, {turn(rng) / 2, turn(rng), 0.0});
          const Mat4 wj = ChainPose(*e, "a", pose_a, q) * joint.frame_b.Transform();
          EXPECT_LT(testing::ConstraintResidual(cv, wi, wj, size), 1e-9);
          // The chain keeps to the placement's sheet (where the bend is not zero).
          const double s = SheetSign(testing::RigidInverse(wi) * wj);
          if (std::abs(sheet) > 1e-6 && std::abs(s) > 1e-6) {
            EXPECT_GT(s * sheet, 0) << s << " " << sheet;
          }
          // Two independent freedoms: the 12 entries of J in I have a Jacobian of rank
          // 2 in the two free turns (the third follows by the coupling).
          Eigen::MatrixXd jac(12, 2);
          auto entries = [&](const std::vector<double>& v) {
            const Mat4 r = testing::RigidInverse(wi) * ChainPose(*e, "a", pose_a, Coupled(*e, v)) *
                           joint.frame_b.Transform();
            Eigen::VectorXd out(12);
            for (int i = 0; i < 12; ++i) out(i) = r(i % 3, i / 3) / (i >= 9 ? size : 1.0);
            return out;
          };
          for (int c = 0; c < 2; ++c) {
            std::vector<double> plus = q, minus = q;
            plus[static_cast<size_t>(c)] += 1e-6, minus[static_cast<size_t>(c)] -= 1e-6;
            jac.col(c) = (entries(plus) - entries(minus)) / 2e-6;
          }
          const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jac);
          EXPECT_GT(svd.singularValues().minCoeff(), 1e-4) << svd.singularValues().transpose();
        }
      }
    }
  }
}

TEST(CompoundJointTest, ConstantVelocityIsRegularWhereTheShaftsAreStraight) {
  // The straight position (z_J = −z_I) is the joint's working point: the chain passes
  // through it with both freedoms (a z-x-z chain would lose one there).
  CompoundJoint joint;
  joint.name = "cv";
  joint.type = CompoundJointType::kConstantVelocity;
  joint.body_a = "a", joint.body_b = "b";
  const Mat4 id = Mat4::Identity();
  // Straight, OndselSolver's set has no turn of J about its axis left: R_IᵀR_J = Rx(π).
  const Mat4 straight = testing::Trans(0.5, -1, 2) * testing::RotZ(0.7) * testing::RotX(std::numbers::pi) *
                        testing::RotZ(0.7);
  joint.frame_b.origin = (testing::RigidInverse(straight) * Eigen::Vector4d(0, 0, 0, 1)).head<3>();
  ASSERT_LT(testing::ConstraintResidual({CompoundJointType::kConstantVelocity}, id,
                                        straight * joint.frame_b.Transform(), 1.0), 1e-12);
  const StatusOr<CompoundExpansion> e = ExpandCompoundJoint(joint, id, straight);
  ASSERT_TRUE(e.ok()) << e.status().message();
  // Find the chain's values at the placement by Newton on the 9 rotation entries.
  std::vector<double> q = {0.1, 0.1, 0.0};
  auto residual = [&](const std::vector<double>& v) {
    const Mat4 r = ChainPose(*e, "a", id, Coupled(*e, v)) * joint.frame_b.Transform() - straight * joint.frame_b.Transform();
    Eigen::VectorXd out(12);
    for (int i = 0; i < 12; ++i) out(i) = r(i % 3, i / 3);
    return out;
  };
  Eigen::MatrixXd jac(12, 2);
  for (int it = 0; it < 30; ++it) {
    for (int c = 0; c < 2; ++c) {
      std::vector<double> plus = q, minus = q;
      plus[static_cast<size_t>(c)] += 1e-7, minus[static_cast<size_t>(c)] -= 1e-7;
      jac.col(c) = (residual(plus) - residual(minus)) / 2e-7;
    }
    const Eigen::Vector2d step = jac.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(-residual(q));
    q[0] += step(0), q[1] += step(1);
  }
  EXPECT_LT(residual(q).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jac);
  EXPECT_GT(svd.singularValues().minCoeff(), 0.5) << svd.singularValues().transpose();
}

}  // namespace
}  // namespace constraint
