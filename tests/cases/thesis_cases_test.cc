// The thesis's benchmark mechanisms, solved end to end from data/mechanisms.
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "constraint/system/angle_chart.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "cases/motion_points.h"
#include "test_support.h"

namespace constraint {
namespace {

SolveReport SolveCase(const std::string& name, bool redundant = true) {
  Problem m = testing::LoadMechanism(name);
  m.formulation.redundant_equation = redundant;
  StatusOr<SolveReport> report = SolveMechanism(m, m.solver);
  EXPECT_TRUE(report.ok()) << report.status().message();
  return report.ok() ? report.value() : SolveReport{};
}

double AngleDistance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(WrapAngle(a[i] - b[i])));
  return d;
}

void ExpectAllCertifiedAndClosing(const SolveReport& r, size_t count) {
  EXPECT_TRUE(r.summary.complete());
  EXPECT_EQ(r.solutions.dimension, 0);
  ASSERT_EQ(r.solutions.solutions.size(), count);
  for (const Solution& s : r.solutions.solutions) {
    EXPECT_TRUE(s.certified);
    EXPECT_LT(s.residual, 1e-9);
  }
}

class SixteenSolutionsTest : public ::testing::TestWithParam<bool> {};

TEST_P(SixteenSolutionsTest, FindsTheSixteenReferenceSolutionsCertified) {
  const SolveReport r = SolveCase("6r-16-solutions", GetParam());
  ExpectAllCertifiedAndClosing(r, 16);
  // Thesis Fig. 4.2 (solved for the unrounded target; the file's target is printed to
  // four digits, which moves the solutions by about 1e-3).
  std::ifstream in(testing::DataPath("../../shared/reference/thesis-cases.json"));
  std::vector<std::vector<double>> reference;
  if (in) {
    const nlohmann::json cases = nlohmann::json::parse(in);
    for (const auto& c : cases["cases"]) {
      if (c["name"] == "6r-16-solutions") reference = c["reference_solutions"].get<decltype(reference)>();
    }
  }
  if (reference.empty()) {  // the reference file lives beside the checkout; copy of Fig. 4.2
    reference = {{0.043934, 1.88628, 1.955521, -0.183661, 8.9e-05, -0.001911},
                 {0.043934, 1.88628, -1.186071, -2.957932, 3.141504, 3.139684},
                 {1.547731, -3.084428, 0.057089, -2.037814, 0.398002, -0.69052},
                 {1.547731, -3.084428, -3.084504, -1.103779, 2.743591, 2.451086},
                 {2.937771, -1.81326, 2.558719, -0.300911, -2.999858, 1.713237},
                 {2.937771, -1.81326, -0.582874, -2.840682, -0.141734, -1.428522},
                 {1.986946, 0.092614, 0.03937, -2.165532, -2.042299, 2.384515},
                 {1.986946, 0.092614, -3.102223, -0.976061, -1.099293, -0.757069},
                 {-0.225897, -1.834277, 1.134894, 3.088823, 3.012142, 1.755402},
                 {-0.225897, -1.834277, -2.006699, 0.052769, 0.129451, -1.388927},
                 {-1.680482, -0.109494, 3.141049, 0.671707, 0.917184, -0.687745},
                 {-1.680482, -0.109494, 0.000544, 2.469886, 2.224409, 2.453854},
                 {-2.108155, 3.007802, 0.016182, 2.594746, -0.58093, -0.648888},
                 {-2.108155, 3.007802, -3.125411, 0.546846, -2.560663, 2.492696},
                 {-3.108889, 1.8883, 0.563151, -3.042226, -0.267479, -0.007681},
                 {-3.108889, 1.8883, -2.578442, -0.099366, -2.874113, 3.134286}};
  }
  ASSERT_EQ(reference.size(), 16u);
  std::vector<int> matched(16, 0);
  for (const auto& ref : reference) {
    int best = -1;
    double best_d = 1e9;
    for (size_t s = 0; s < 16; ++s) {
      const double d = AngleDistance(ref, r.solutions.solutions[s].values);
      if (d < best_d) best_d = d, best = static_cast<int>(s);
    }
    EXPECT_LT(best_d, 5e-3);
    ++matched[best];
  }
  for (int m : matched) EXPECT_EQ(m, 1);  // a one-to-one correspondence
}

INSTANTIATE_TEST_SUITE_P(BasicAndRedundant, SixteenSolutionsTest, ::testing::Bool());

TEST(ThesisCasesTest, BadEg0HasEightCertifiedSolutions) {
  ExpectAllCertifiedAndClosing(SolveCase("6r-bad-eg0"), 8);
}

TEST(ThesisCasesTest, SphericalWristHasTwoSolutions) {
  const SolveReport r = SolveCase("spherical-wrist");
  ExpectAllCertifiedAndClosing(r, 2);
  // The file's target was made from (0.7, -1.1, 2.3); the other solution is
  // (0.7 + π, 1.1, 2.3 + π).
  const std::vector<double> q = {0.7, -1.1, 2.3};
  const std::vector<double> flip = {0.7 + std::numbers::pi, 1.1, 2.3 + std::numbers::pi};
  const auto& s = r.solutions.solutions;
  EXPECT_LT(std::min(AngleDistance(s[0].values, q), AngleDistance(s[1].values, q)), 1e-9);
  EXPECT_LT(std::min(AngleDistance(s[0].values, flip), AngleDistance(s[1].values, flip)), 1e-9);
}

TEST(ThesisCasesTest, ExactBennettBoxesCoverItsMotion) {
  const Problem m = testing::LoadMechanism("bennett-4r-exact");
  const SolveReport r = SolveCase("bennett-4r-exact");
  EXPECT_TRUE(r.summary.complete());
  EXPECT_EQ(r.solutions.dimension, 1);
  const std::vector<std::vector<double>> points = testing::MotionPoints(m.chain);
  ASSERT_GE(points.size(), 6u);
  for (const auto& q : points) {
    EXPECT_TRUE(testing::InSomeBox(r.solutions.boxes, q, 1e-9)) << q[0] << " " << q[1] << " " << q[2] << " " << q[3];
  }
  int verified = 0;
  for (const JointBox& b : r.solutions.boxes) verified += b.verified;
  EXPECT_GT(verified, static_cast<int>(r.solutions.boxes.size()) / 10);
}

// Inverse kinematics of random 6R chains: the angles the target was made from are
// among the certified solutions, and every solution closes.
TEST(ThesisCasesTest, RandomInverseKinematicsRecoversTheGeneratingAngles) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 4; ++trial) {
    Problem m;
    m.path = "random";
    for (int i = 0; i < 6; ++i) {
      const double d = 0.5 * u(rng), alpha = 1.5 * u(rng), a = 0.2 + 0.8 * std::abs(u(rng));
      m.chain.links.push_back(DhLink::Revolute(d, alpha, a));
    }
    std::vector<double> q(6);
    for (double& x : q) x = 3.1 * u(rng);
    m.chain.target = ForwardKinematics(m.chain, q);
    StatusOr<SolveReport> report = SolveMechanism(m, m.solver);
    ASSERT_TRUE(report.ok());
    const SolutionSet& set = report->solutions;
    ASSERT_EQ(set.dimension, 0);
    double best = 1e9;
    for (const Solution& s : set.solutions) {
      EXPECT_LT(s.residual, 1e-9);
      best = std::min(best, AngleDistance(s.values, q));
      if (AngleDistance(s.values, q) < 1e-6) {
        EXPECT_TRUE(s.certified);
      }
    }
    EXPECT_LT(best, 1e-8) << "trial " << trial;
    EXPECT_EQ(set.solutions.size() % 2, 0u);  // real solutions of a 6R come in pairs (Primrose)
  }
}

}  // namespace
}  // namespace constraint
