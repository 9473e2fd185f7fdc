// Positive-dimensional solution sets of the thesis (§4.3–4.4): components, dimension,
// singular points.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "constraint/system/angle_chart.h"
#include "constraint/formulate/dh_closure.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "cases/motion_points.h"
#include "test_support.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;

SolveReport SolveCase(const std::string& name) {
  const Problem m = testing::LoadMechanism(name);
  StatusOr<SolveReport> report = SolveMechanism(m, m.solver);
  EXPECT_TRUE(report.ok()) << report.status().message();
  return report.ok() ? report.value() : SolveReport{};
}

TEST(MotionSetsTest, ExactBennettIsOneCurve) {
  const SolveReport r = SolveCase("bennett-4r-exact");
  ASSERT_EQ(r.solutions.dimension, 1);
  // The curve crosses chart edges and ±π; it must still be one component that holds
  // almost every box (the rest are isolated boxes Newton finds no root in).
  int largest = 0;
  for (const Component& c : r.solutions.components) largest = std::max(largest, c.boxes);
  EXPECT_GE(largest, 0.95 * r.solutions.boxes.size());
  for (const Component& c : r.solutions.components) {
    if (c.boxes == largest) {
      EXPECT_EQ(c.dimension, 1);
      EXPECT_GT(c.verified, c.boxes / 10);
    }
  }
}

// By default (the planner takes the loop's pairs eliminated from its cyclic
// permutations, then the full system), the exact Bennett linkage is one component of
// dimension 1 with most boxes verified: Newton from the centre converges inside (thesis
// §3.3.2). ThesisCasesTest.ExactBennettBoxesCoverItsMotion checks the same solve covers
// every independently computed point of the motion.
TEST(MotionSetsTest, ExactBennettByDefaultIsOneMostlyVerifiedComponent) {
  const SolveReport r = SolveCase("bennett-4r-exact");
  EXPECT_TRUE(r.summary.complete());
  ASSERT_EQ(r.solutions.dimension, 1);
  ASSERT_EQ(r.solutions.components.size(), 1u) << r.strategy_reason;
  EXPECT_EQ(r.solutions.components[0].dimension, 1);
  EXPECT_GT(r.solutions.components[0].verified, r.solutions.components[0].boxes / 2);
}

TEST(MotionSetsTest, VerifyingAlongTheSetVerifiesMoreBoxesOfACurve) {
  const Problem m = testing::LoadMechanism("bennett-4r-exact");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  const SearchResult plain = Solve(system, options);
  options.verify_along_solution_set = true;
  const SearchResult along = Solve(system, options);
  EXPECT_EQ(plain.summary.processed_boxes, along.summary.processed_boxes);  // same search
  EXPECT_GT(along.summary.verified_boxes, 3 * plain.summary.verified_boxes / 2);
  // Each box verified the second way holds a converged Newton point inside it.
  for (const SolutionBox& b : along.solution_boxes) {
    if (b.verified && !b.miranda) {
      ASSERT_TRUE(b.refined);
      EXPECT_TRUE(b.box.Contains(b.refined_point));
    }
  }
}

// The Goldberg 5R built from its defining conditions (the printed Table 4.12 is not
// mobile): a curve, one main component, and every independently computed point of the
// motion inside a returned box.
TEST(MotionSetsTest, ExactGoldbergIsACurveCoveringItsMotion) {
  const Problem m = testing::LoadMechanism("goldberg-5r-exact");
  const SolveReport r = SolveCase("goldberg-5r-exact");
  ASSERT_EQ(r.solutions.dimension, 1);
  int largest = 0;
  for (const Component& c : r.solutions.components) largest = std::max(largest, c.boxes);
  EXPECT_GE(largest, 0.9 * r.solutions.boxes.size());
  const std::vector<std::vector<double>> points = testing::MotionPoints(m.chain);
  ASSERT_GE(points.size(), 6u);
  for (const auto& q : points) {
    EXPECT_TRUE(testing::InSomeBox(r.solutions.boxes, q, 1e-9)) << q[0] << " " << q[1] << " " << q[2] << " " << q[3] << " " << q[4];
  }
}

// Points of the motion with each joint driven in turn: MotionPoints on every cyclic shift
// of the loop (T_k … T_n T_1 … T_{k-1} = I closes iff T_1 … T_n = I), mapped back to
// the file's variable order. The double-Hooke linkage's θ1 reaches only two arcs of
// half-width atan(1/2), which hold two of MotionPoints' six θ1 inputs.
std::vector<std::vector<double>> MotionPointsDrivingEachJoint(const DhChain& chain) {
  const size_t n = chain.links.size();
  for (const DhLink& l : chain.links) EXPECT_EQ(l.joint, DhJoint::kRevolute);
  std::vector<std::vector<double>> points;
  for (size_t k = 0; k < n; ++k) {
    DhChain shifted = chain;
    std::rotate(shifted.links.begin(), shifted.links.begin() + k, shifted.links.end());
    for (const std::vector<double>& q : testing::MotionPoints(shifted)) {
      std::vector<double> p(n);
      for (size_t i = 0; i < n; ++i) p[(i + k) % n] = q[i];
      EXPECT_LT(ClosureResidual(chain, p), 1e-9);
      points.push_back(p);
    }
  }
  return points;
}

// An overconstrained 6R of §4.3 built from its defining conditions (the printed tables
// round them, and the rounded loops do not move): a complete search, a curve whose
// `curves` closed branches (traced by pseudo-arclength continuation on the 4×4 closure,
// outside the library) are the largest components, a share of verified boxes, and
// every independently computed point of the motion inside a returned box.
void ExpectMotionCurvesCovered(const std::string& name, int curves, double verified_share) {
  const Problem m = testing::LoadMechanism(name);
  const SolveReport r = SolveCase(name);
  EXPECT_TRUE(r.summary.complete());
  ASSERT_EQ(r.solutions.dimension, 1);
  std::vector<Component> components = r.solutions.components;
  std::sort(components.begin(), components.end(),
            [](const Component& a, const Component& b) { return a.boxes > b.boxes; });
  ASSERT_GE(components.size(), static_cast<size_t>(curves));
  const double total = r.solutions.boxes.size();
  int main_boxes = 0, main_verified = 0;
  for (int c = 0; c < curves; ++c) {
    EXPECT_EQ(components[c].dimension, 1) << "component " << c;
    EXPECT_GT(components[c].boxes, 0.3 * total / curves) << "component " << c;
    main_boxes += components[c].boxes;
    main_verified += components[c].verified;
  }
  EXPECT_GE(main_boxes, 0.9 * total);
  if (components.size() > static_cast<size_t>(curves)) {
    EXPECT_LT(components[curves].boxes, 0.01 * total);  // the rest is clustering debris
  }
  EXPECT_GT(r.summary.verified_boxes, verified_share * r.summary.solution_boxes);
  EXPECT_GT(main_verified, verified_share * main_boxes);

  const std::vector<std::vector<double>> points = MotionPointsDrivingEachJoint(m.chain);
  ASSERT_GE(points.size(), 100u);
  for (const auto& q : points) {
    EXPECT_TRUE(testing::InSomeBox(r.solutions.boxes, q, 1e-9)) << fmt::format("{}", fmt::join(q, ", "));
  }
}

// Table 4.19 with a6 = √3 a2 (Eq. 4.61; printed 5.1962): two closed branches, θ1 through
// the full turn on each.
TEST(MotionSetsTest, ExactSchatzIsACurveCoveringItsMotion) {
  ExpectMotionCurvesCovered("schatz-6r-exact", 2, 0.1);  // measured: 22% verified
}

// Table 4.15 with a1 = |PR| = √5 (printed 2.2361): links 1 and 4 joined by two spherical
// joints, at P (axes 2, 3, 4) and R (axes 5, 6, 1), turn about PR; each spherical joint's
// two Euler decompositions give 2 × 2 closed branches.
TEST(MotionSetsTest, ExactDoubleHookeIsACurveCoveringItsMotion) {
  ExpectMotionCurvesCovered("double-hooke-6r-exact", 4, 0.4);  // measured: 66% verified
}

// Table 4.23 with the angles 40°, 50°, 70°, 40°, 110°, 80° and a3, a5, a6 from Eq. 4.80
// exactly: two closed branches, θ1 through the full turn on each.
TEST(MotionSetsTest, ExactDietmaierIsACurveCoveringItsMotion) {
  ExpectMotionCurvesCovered("dietmaier-6r-exact", 2, 0.02);  // measured: 4% verified
}

// Table 4.26 lists ten nodes. Two of them, as printed (d = ±2, θ1 = θ2 = π, θ3 = 0), do
// not close the loop (4×4 residual 2), so they are checked to be off the loop; the
// other eight must be found. Every singular point found must close the loop.
TEST(MotionSetsTest, C5rHasTheNodesOfTheThesis) {
  const Problem m = testing::LoadMechanism("c5r-bricard-cylindrical");
  const SolveReport r = SolveCase("c5r-bricard-cylindrical");
  ASSERT_EQ(r.solutions.dimension, 1);
  const double h = kPi / 2, t = 2 * kPi / 3;
  // Rows of Table 4.26: d, θ1 … θ6.
  const std::vector<std::vector<double>> table = {
      {2, kPi, kPi, 0, h, 0, h},     {-2, kPi, kPi, 0, -h, 0, -h}, {-2, kPi, h, 0, h, kPi, kPi},
      {2, kPi, -h, 0, -h, kPi, kPi}, {-2, 0, kPi, 0, -h, 0, -h},   {-2, 0, h, 0, h, 0, kPi},
      {0, 0, t, 0, t, 0, t},         {2, 0, kPi, 0, h, 0, h},      {2, 0, -h, 0, -h, 0, kPi},
      {0, 0, -t, 0, -t, 0, -t}};
  int closing = 0;
  for (size_t k = 0; k < table.size(); ++k) {
    const auto& row = table[k];
    // The file's variable order: theta1, d1, theta2, ..., theta6.
    const std::vector<double> node = {row[1], row[0], row[2], row[3], row[4], row[5], row[6]};
    if (ClosureResidual(m.chain, node) > 1e-9) {
      EXPECT_LT(k, 2u) << "node " << k + 1 << " of Table 4.26 does not close the loop";
      continue;
    }
    ++closing;
    bool found = false;
    for (const SingularPoint& p : r.singular_points) {
      double d = std::abs(p.values[1] - node[1]);
      for (int i : {0, 2, 3, 4, 5, 6}) d = std::max(d, std::abs(WrapAngle(p.values[i] - node[i])));
      found = found || d < 1e-6;
    }
    EXPECT_TRUE(found) << "node " << k + 1 << " of Table 4.26";
  }
  EXPECT_EQ(closing, 8);
  for (const SingularPoint& p : r.singular_points) {
    EXPECT_LT(ClosureResidual(m.chain, p.values), 1e-9);
    EXPECT_LT(p.rank, 6);  // a curve in 7 variables (θ1, d1, θ2…θ6) has generic rank 6
  }
}

}  // namespace
}  // namespace constraint
