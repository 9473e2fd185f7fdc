// Every DH case of data/mechanisms, re-expressed as bodies and frames, gives the same
// solutions as its DH form: the assembly path (graph, loops, frames, conjugated joint
// axes) against the DH path calibrated on the thesis.
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "constraint/system/angle_chart.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "cases/dh_assembly.h"
#include "cases/motion_points.h"
#include "test_support.h"

namespace constraint {
namespace {

double AngleDistance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(WrapAngle(a[i] - b[i])));
  return d;
}

struct Pair {
  SolveReport dh, assembly;
};

Pair SolveBothForms(const std::string& name, double sigma) {
  Problem dh = testing::LoadMechanism(name);
  Problem as = dh;
  as.assembly = testing::DhAsAssembly(dh.chain);
  as.chain = {};
  SolverOptions options = dh.solver;
  options.sigma = sigma;
  StatusOr<SolveReport> a = SolveMechanism(dh, options);
  StatusOr<SolveReport> b = SolveMechanism(as, options);
  EXPECT_TRUE(a.ok() && b.ok());
  if (!a.ok() || !b.ok()) return {};
  return {a.value(), b.value()};
}

class IsolatedCaseTest : public ::testing::TestWithParam<const char*> {};

TEST_P(IsolatedCaseTest, AssemblyFormGivesTheSameCertifiedSolutions) {
  const Pair r = SolveBothForms(GetParam(), 1e-4);
  ASSERT_EQ(r.dh.solutions.dimension, 0);
  EXPECT_EQ(r.assembly.solutions.dimension, 0);
  ASSERT_TRUE(r.assembly.assembly.has_value());
  EXPECT_EQ(r.assembly.variables.size(), r.dh.variables.size());
  ASSERT_EQ(r.assembly.solutions.solutions.size(), r.dh.solutions.solutions.size());
  for (const Solution& s : r.dh.solutions.solutions) {
    double best = 1e9;
    const Solution* match = nullptr;
    for (const Solution& t : r.assembly.solutions.solutions) {
      const double d = AngleDistance(s.values, t.values);
      if (d < best) best = d, match = &t;
    }
    ASSERT_NE(match, nullptr);
    EXPECT_LT(best, 1e-7);
    EXPECT_EQ(match->certified, s.certified);
    EXPECT_LT(match->residual, 1e-9);
  }
  // The body poses close the chain: the last link sits at the target.
  const Problem m = testing::LoadMechanism(GetParam());
  for (size_t s = 0; s < r.assembly.assembly->configurations.size(); ++s) {
    const AssemblyConfiguration& c = r.assembly.assembly->configurations[s];
    const Eigen::Matrix4d last = c.poses.back();  // "link<n>", the last body added
    EXPECT_LT((last - m.chain.TargetOrIdentity()).cwiseAbs().maxCoeff(), 1e-9);
  }
  std::printf("  %s: DH %lld boxes, assembly %lld boxes, %zu solutions\n", GetParam(),
              static_cast<long long>(r.dh.summary.processed_boxes),
              static_cast<long long>(r.assembly.summary.processed_boxes),
              r.assembly.solutions.solutions.size());
}

INSTANTIATE_TEST_SUITE_P(DhCases, IsolatedCaseTest,
                         ::testing::Values("6r-16-solutions", "6r-bad-eg0", "spherical-wrist",
                                           "puma560-ik", "ur5-ik", "stanford-arm-ik"));

// The mobile cases whose tables close exactly (the printed double-Hooke, Schatz and
// Dietmaier tables are rounded and leave no motion to compare; C5R is tested in DH form).
struct MotionCase {
  const char* name;
  double sigma;
};

class MotionCaseTest : public ::testing::TestWithParam<MotionCase> {};

TEST_P(MotionCaseTest, AssemblyFormGivesTheSameMotionSet) {
  const Pair r = SolveBothForms(GetParam().name, GetParam().sigma);
  EXPECT_EQ(r.assembly.solutions.dimension, r.dh.solutions.dimension);
  EXPECT_GE(r.assembly.solutions.dimension, 1);
  // Completeness: points on the motion found without the library lie in returned boxes.
  const Problem m = testing::LoadMechanism(GetParam().name);
  const std::vector<std::vector<double>> points = testing::MotionPoints(m.chain);
  ASSERT_FALSE(points.empty());
  for (const auto& p : points) {
    EXPECT_TRUE(testing::InSomeBox(r.assembly.solutions.boxes, p, 1e-9)) << fmt::format("{}", fmt::join(p, ", "));
  }
  std::printf("  %s: DH %lld boxes / %zu components, assembly %lld boxes / %zu components\n",
              GetParam().name, static_cast<long long>(r.dh.summary.processed_boxes),
              r.dh.solutions.components.size(),
              static_cast<long long>(r.assembly.summary.processed_boxes),
              r.assembly.solutions.components.size());
}

INSTANTIATE_TEST_SUITE_P(
    DhCases, MotionCaseTest,
    ::testing::Values(MotionCase{"bennett-4r-exact", 1e-2}, MotionCase{"goldberg-5r-exact", 1e-2},
                      MotionCase{"bricard-trihedral-6r", 3e-2}, MotionCase{"sarrus-6r", 3e-2}),
    [](const auto& info) {
      std::string s = info.param.name;
      for (char& c : s) if (c == '-') c = '_';
      return s;
    });

}  // namespace
}  // namespace constraint

namespace constraint {
namespace {

// Mobility: the exact Bennett linkage moves although Grübler–Kutzbach counts −2 (three of
// its six closure conditions are dependent); a generic 6R loop is rigid, as counted.
TEST(MobilityTest, BennettIsOverconstrainedAndGeneric6rIsRigid) {
  const Pair bennett = SolveBothForms("bennett-4r-exact", 1e-2);
  ASSERT_TRUE(bennett.assembly.assembly.has_value());
  const MobilityReport& b = bennett.assembly.assembly->mobility;
  EXPECT_EQ(b.grubler, -2);
  EXPECT_EQ(b.dimension, 1);
  EXPECT_EQ(b.found, 1);
  EXPECT_EQ(b.dependent_conditions, 3);
  EXPECT_NE(b.verdict.find("overconstrained"), std::string::npos) << b.verdict;

  const Pair generic = SolveBothForms("6r-16-solutions", 1e-4);
  ASSERT_TRUE(generic.assembly.assembly.has_value());
  const MobilityReport& g = generic.assembly.assembly->mobility;
  EXPECT_EQ(g.grubler, 0);
  EXPECT_EQ(g.found, 0);
  EXPECT_EQ(g.dependent_conditions, 0);
  EXPECT_EQ(g.verdict.rfind("rigid", 0), 0u) << g.verdict;
}

}  // namespace
}  // namespace constraint
