// The compiled IK solver: planned once, every solution of each target, checked against
// Gauss–Newton on plain 4×4 forward kinematics (tests/pipeline/ik_newton.h).
#include "constraint/pipeline/ik_solver.h"

#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/io/mechanism_file.h"
#include "pipeline/ik_newton.h"
#include "test_support.h"

namespace constraint {
namespace {

DhChain Arm(const std::string& name) {
  StatusOr<Problem> p = ReadMechanismFile(testing::DataPath("mechanisms/" + name + ".json"));
  EXPECT_TRUE(p.ok()) << p.status().message();
  return p.ok() ? p->chain : DhChain{};
}

std::vector<double> RandomAngles(size_t n, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-3.1, 3.1);
  std::vector<double> q(n);
  for (double& v : q) v = u(*rng);
  return q;
}

// Every solution: the planted one among them, each certified one the root an independent
// Newton polishes it to (within 1e-9), and no root Newton finds from random starts missing.
void ExpectComplete(const DhChain& arm, const IkSolver& solver, int targets, int starts,
                    std::mt19937* rng) {
  for (int t = 0; t < targets; ++t) {
    const std::vector<double> planted = RandomAngles(6, rng);
    const Eigen::Matrix4d target = ForwardKinematics(arm, planted);
    StatusOr<IkResult> r = solver.Solve(target);
    ASSERT_TRUE(r.ok()) << r.status().message();
    ASSERT_TRUE(r->complete);
    EXPECT_FALSE(r->unreachable);
    auto found = [&](const std::vector<double>& q, double tol) {
      for (const IkSolution& s : r->solutions) {
        if (testing::IkDistance(arm, s.joints, q) < tol) return true;
      }
      return false;
    };
    EXPECT_TRUE(found(planted, 1e-7)) << "target " << t;
    for (const IkSolution& s : r->solutions) {
      EXPECT_LT(s.residual, 1e-9);
      if (!s.certified) continue;
      const std::optional<std::vector<double>> polished = testing::NewtonIk(arm, target, s.joints);
      ASSERT_TRUE(polished.has_value()) << "target " << t;
      EXPECT_LT(testing::IkDistance(arm, s.joints, *polished), 1e-9) << "target " << t;
    }
    for (int s = 0; s < starts; ++s) {
      const std::optional<std::vector<double>> root = testing::NewtonIk(arm, target, RandomAngles(6, rng));
      if (root) {
        EXPECT_TRUE(found(*root, 1e-6)) << "target " << t << ": a root Newton found is missing";
      }
    }
  }
}

TEST(IkSolverTest, RobotsAndRandomArmsLoseNoSolution) {
  std::mt19937 rng(17);
  for (const std::string name : {"puma560-ik", "ur5-ik", "stanford-arm-ik"}) {
    SCOPED_TRACE(name);
    const DhChain arm = Arm(name);
    if (arm.links.size() != 6 || arm.links[2].joint != DhJoint::kRevolute) continue;  // 6R only
    StatusOr<IkSolver> solver = IkSolver::Create(arm);
    ASSERT_TRUE(solver.ok()) << solver.status().message();
    EXPECT_TRUE(solver->refills_target()) << solver->plan();  // the path a batch takes
    ExpectComplete(arm, *solver, 2, 40, &rng);
  }
  for (int a = 0; a < 2; ++a) {
    const DhChain arm = testing::RandomArm(&rng);
    StatusOr<IkSolver> solver = IkSolver::Create(arm);
    ASSERT_TRUE(solver.ok()) << solver.status().message();
    ExpectComplete(arm, *solver, 2, 40, &rng);
  }
}

// The Stanford arm with its prismatic joint 2.3 mm from the singular d3 = 0: the eight
// roots are regular but ill-conditioned, so Newton's steps stop shrinking above its step
// tolerance. Each must still be refined and certified, not left as an unresolved cluster.
TEST(IkSolverTest, ANearSingularPoseLosesNoCertificate) {
  const DhChain arm = Arm("stanford-arm-ik");
  StatusOr<IkSolver> solver = IkSolver::Create(arm);
  ASSERT_TRUE(solver.ok()) << solver.status().message();
  const std::vector<double> planted{-0.737908305928916, -0.20765950550464618, -0.0023118189460673566,
                                    0.054963041730006434, -2.2080459162913773, -0.9353697043402658};
  const Eigen::Matrix4d target = ForwardKinematics(arm, planted);
  StatusOr<IkResult> r = solver->Solve(target);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->unresolved_clusters, 0);
  ASSERT_EQ(r->solutions.size(), 8u);
  bool planted_found = false;
  for (const IkSolution& s : r->solutions) {
    EXPECT_TRUE(s.certified);
    EXPECT_LT(s.residual, 1e-9);
    planted_found |= testing::IkDistance(arm, s.joints, planted) < 1e-7;
    const std::optional<std::vector<double>> polished = testing::NewtonIk(arm, target, s.joints);
    ASSERT_TRUE(polished.has_value());
    EXPECT_LT(testing::IkDistance(arm, s.joints, *polished), 1e-9);
  }
  EXPECT_TRUE(planted_found);
}

TEST(IkSolverTest, AFarTargetIsProvenOutOfReach) {
  const DhChain arm = Arm("ur5-ik");
  StatusOr<IkSolver> solver = IkSolver::Create(arm);
  ASSERT_TRUE(solver.ok()) << solver.status().message();
  Eigen::Matrix4d far = Eigen::Matrix4d::Identity();
  far(0, 3) = 5.0;  // the UR5 reaches about 0.95 m
  StatusOr<IkResult> r = solver->Solve(far);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->solutions.empty());
  EXPECT_TRUE(r->complete);
  EXPECT_TRUE(r->unreachable);
}

// Two coaxial joints (a link with d = α = a = 0 between them) turn against each other
// without moving the end effector: every target the arm reaches is reached along a
// continuum. The result must say so, not report no solution.
TEST(IkSolverTest, ASelfMotionIsReportedNotLost) {
  DhChain arm;
  arm.links = {DhLink::Revolute(0.3, std::numbers::pi / 2, 0.2), DhLink::Revolute(0, 0, 0),
               DhLink::Revolute(0.1, -std::numbers::pi / 2, 0.4)};
  IkOptions options;
  options.plan_samples = 0;  // the plain system: three unknowns
  StatusOr<IkSolver> solver = IkSolver::Create(arm, options);
  ASSERT_TRUE(solver.ok()) << solver.status().message();
  const std::vector<double> q = {0.4, -0.9, 0.6};
  StatusOr<IkResult> r = solver->Solve(ForwardKinematics(arm, q));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->complete) << r->boxes << " boxes";  // about 150,000: within the coaxial joints' limit
  EXPECT_FALSE(r->unreachable);
  EXPECT_GE(r->self_motion_components, 1);
  EXPECT_TRUE(r->reachable());
}

// A 6R arm whose first two joints are coaxial: every sample target of the plan is reached
// along a continuum. Building its solver once ran the first candidate's search to the end
// on each (minutes, gigabytes); it now stops at a box limit and says so.
TEST(IkSolverTest, ASelfMotionArmIsPlannedWithinTheProbeLimit) {
  std::mt19937 rng(23);
  DhChain arm = testing::RandomArm(&rng);
  arm.links[0] = DhLink::Revolute(0.0, 0.0, 0.0);
  StatusOr<IkSolver> solver = IkSolver::Create(arm);
  ASSERT_TRUE(solver.ok()) << solver.status().message();
  EXPECT_NE(solver->plan_reason().find("stopped at 20000 boxes"), std::string::npos) << solver->plan_reason();
  EXPECT_NE(solver->plan_reason().find("theta1 and theta2 are coaxial"), std::string::npos) << solver->plan_reason();
  EXPECT_NE(solver->plan_reason().find("each target stops at 400000 boxes"), std::string::npos);
  // A target then stops at the box limit (it took minutes), incomplete and not claimed out
  // of reach; a lower limit of the caller's own is kept.
  IkOptions options;
  options.solver.max_boxes = 20000;
  StatusOr<IkSolver> limited = IkSolver::Create(arm, options);
  ASSERT_TRUE(limited.ok());
  EXPECT_NE(limited->plan_reason().find("each target stops at 20000 boxes"), std::string::npos);
  StatusOr<IkResult> r = limited->Solve(ForwardKinematics(arm, RandomAngles(6, &rng)));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->complete);
  EXPECT_FALSE(r->unreachable);
  EXPECT_LE(r->boxes, 2 * 20000 + 100);
}

TEST(IkSolverTest, ABatchOnTwoThreadsEqualsTheTargetsOneByOne) {
  const DhChain arm = Arm("puma560-ik");
  StatusOr<IkSolver> solver = IkSolver::Create(arm);
  ASSERT_TRUE(solver.ok()) << solver.status().message();
  std::mt19937 rng(5);
  std::vector<Eigen::Matrix4d> targets;
  for (int t = 0; t < 8; ++t) targets.push_back(ForwardKinematics(arm, RandomAngles(6, &rng)));
  Eigen::Matrix4d bad = Eigen::Matrix4d::Identity();
  bad(0, 0) = 2.0;
  targets.push_back(bad);
  std::vector<double> shares;
  const std::vector<StatusOr<IkResult>> batch =
      solver->SolveBatch(targets, 2, [&](double s) { shares.push_back(s); });
  ASSERT_EQ(batch.size(), targets.size());
  for (size_t t = 0; t + 1 < targets.size(); ++t) {
    StatusOr<IkResult> one = solver->Solve(targets[t]);
    ASSERT_TRUE(one.ok() && batch[t].ok());
    ASSERT_EQ(batch[t]->solutions.size(), one->solutions.size()) << t;
    for (size_t s = 0; s < one->solutions.size(); ++s) {
      EXPECT_EQ(batch[t]->solutions[s].joints, one->solutions[s].joints);
      EXPECT_EQ(batch[t]->solutions[s].certified, one->solutions[s].certified);
    }
  }
  EXPECT_FALSE(batch.back().ok());  // not rigid: named, the others unaffected
  EXPECT_NE(batch.back().status().message().find("target: the rotation is not orthonormal"),
            std::string::npos);
  ASSERT_FALSE(shares.empty());
  EXPECT_EQ(shares.back(), 1.0);
  for (size_t i = 1; i < shares.size(); ++i) EXPECT_GE(shares[i], shares[i - 1]);
}

// A smooth joint path's targets: tracking from its start follows it exactly; a path that
// leaves the workspace ends the branch at its first target out of reach.
TEST(IkSolverTest, TrackingFollowsTheBranchAndSaysWhereItEnds) {
  const DhChain arm = Arm("ur5-ik");
  StatusOr<IkSolver> solver = IkSolver::Create(arm);
  ASSERT_TRUE(solver.ok()) << solver.status().message();
  const std::vector<double> q0 = {0.3, -1.2, 1.5, -0.8, 1.1, 0.4}, dq = {0.4, 0.3, -0.5, 0.6, 0.2, -0.7};
  std::vector<Eigen::Matrix4d> path;
  std::vector<std::vector<double>> along;
  for (int k = 0; k <= 20; ++k) {
    std::vector<double> q = q0;
    for (size_t i = 0; i < q.size(); ++i) q[i] += 0.02 * k * dq[i];
    along.push_back(q);
    path.push_back(ForwardKinematics(arm, q));
  }
  StatusOr<std::vector<IkTrackStep>> steps = solver->Track(path, q0);
  ASSERT_TRUE(steps.ok()) << steps.status().message();
  ASSERT_EQ(steps->size(), path.size());
  for (size_t k = 0; k < path.size(); ++k) {
    ASSERT_TRUE((*steps)[k].solution.has_value()) << k << ": " << (*steps)[k].why;
    EXPECT_LT(testing::IkDistance(arm, (*steps)[k].solution->joints, along[k]), 1e-7) << k;
  }
  // Out along x: the UR5 reaches about 0.95 m.
  std::vector<Eigen::Matrix4d> outward;
  for (int k = 0; k < 8; ++k) {
    Eigen::Matrix4d t = path.front();
    t(0, 3) += 0.2 * k;
    outward.push_back(t);
  }
  steps = solver->Track(outward, q0);
  ASSERT_TRUE(steps.ok()) << steps.status().message();
  size_t ends = outward.size();
  for (size_t k = 0; k < steps->size(); ++k) {
    if ((*steps)[k].branch_ends) {
      ends = k;
      break;
    }
  }
  ASSERT_LT(ends, outward.size());
  EXPECT_GT(ends, 0u);
  for (size_t k = ends; k < steps->size(); ++k) EXPECT_FALSE((*steps)[k].solution.has_value());
  EXPECT_FALSE(solver->Track(outward, {0.1}).ok());
}

TEST(IkSolverTest, BadArmsAndOptionsAreRefused) {
  EXPECT_FALSE(IkSolver::Create(DhChain{}).ok());
  DhChain prismatic;
  DhLink p;
  p.joint = DhJoint::kPrismatic;
  prismatic.links.push_back(p);  // no range for d
  EXPECT_FALSE(IkSolver::Create(prismatic).ok());
  IkOptions bad;
  bad.solver.sigma = -1;
  EXPECT_FALSE(IkSolver::Create(Arm("ur5-ik"), bad).ok());
}

}  // namespace
}  // namespace constraint
