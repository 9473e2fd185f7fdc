// Inverse kinematics of real robots (PUMA 560, UR5, Stanford arm) from the DH tables of
// data/robots/robots_dh.json (Corke's Robotics Toolbox). The targets, the closure check
// and the joint-limit filter are computed here with plain 4×4 products of the table's
// standard DH matrices Rz(θ+offset) Tz(d) Tx(a) Rx(α), independently of the library.
#include <array>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "constraint/pipeline/solve_mechanism.h"
#include "test_support.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
using Mat4 = std::array<std::array<double, 4>, 4>;

Mat4 Identity() {
  Mat4 m{};
  for (int i = 0; i < 4; ++i) m[i][i] = 1;
  return m;
}

Mat4 Mul(const Mat4& x, const Mat4& y) {
  Mat4 m{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) m[i][j] += x[i][k] * y[k][j];
  return m;
}

// Standard DH: Rz(θ) Tz(d) Tx(a) Rx(α), as the product of the four elementary matrices.
Mat4 StandardDh(double theta, double d, double a, double alpha) {
  Mat4 rz = Identity(), tz = Identity(), tx = Identity(), rx = Identity();
  rz[0][0] = std::cos(theta), rz[0][1] = -std::sin(theta);
  rz[1][0] = std::sin(theta), rz[1][1] = std::cos(theta);
  tz[2][3] = d;
  tx[0][3] = a;
  rx[1][1] = std::cos(alpha), rx[1][2] = -std::sin(alpha);
  rx[2][1] = std::sin(alpha), rx[2][2] = std::cos(alpha);
  return Mul(Mul(Mul(rz, tz), tx), rx);
}

double MaxDifference(const Mat4& x, const Mat4& y) {
  double d = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) d = std::max(d, std::abs(x[i][j] - y[i][j]));
  return d;
}

double Wrap(double x) { return std::remainder(x, 2 * kPi); }  // into [-π, π]

struct RobotLink {
  bool revolute = true;
  double theta = 0, d = 0, a = 0, alpha = 0, offset = 0;
  std::optional<Range> qlim;
};

struct Robot {
  std::string key;
  std::vector<RobotLink> links;
  std::vector<std::vector<double>> seeds;  // q_seed of each ik_queries entry

  Mat4 Fk(const std::vector<double>& q) const {
    Mat4 t = Identity();
    for (size_t i = 0; i < links.size(); ++i) {
      const RobotLink& l = links[i];
      t = Mul(t, l.revolute ? StandardDh(q[i] + l.offset, l.d, l.a, l.alpha)
                            : StandardDh(l.theta, q[i] + l.offset, l.a, l.alpha));
    }
    return t;
  }
  // Largest difference between two joint vectors, angles modulo 2π.
  double Distance(const std::vector<double>& p, const std::vector<double>& q) const {
    double d = 0;
    for (size_t i = 0; i < links.size(); ++i) {
      d = std::max(d, std::abs(links[i].revolute ? Wrap(p[i] - q[i]) : p[i] - q[i]));
    }
    return d;
  }
  // Joint i's limits, a revolute one clamped to [-π, π] (which is the whole circle).
  std::optional<Range> Limit(size_t i) const {
    std::optional<Range> r = links[i].qlim;
    if (r && links[i].revolute) r = Range{std::max(r->lo, -kPi), std::min(r->hi, kPi)};
    return r;
  }
  bool WithinLimits(const std::vector<double>& q) const {
    for (size_t i = 0; i < links.size(); ++i) {
      const std::optional<Range> r = Limit(i);
      if (!r) continue;
      if (!links[i].revolute) {
        if (!r->Contains(q[i])) return false;
      } else if (r->width() < 2 * kPi) {
        double x = std::fmod(q[i] - r->lo, 2 * kPi);  // q[i] moved into [lo, lo + 2π)
        if (x < 0) x += 2 * kPi;
        if (x > r->width()) return false;
      }
    }
    return true;
  }
  // Distance of q from the nearest finite limit (to make sure a filter is well posed).
  double LimitMargin(const std::vector<double>& q) const {
    double m = 1e9;
    for (size_t i = 0; i < links.size(); ++i) {
      const std::optional<Range> r = Limit(i);
      if (!r || (links[i].revolute && r->width() >= 2 * kPi)) continue;
      for (double b : {r->lo, r->hi}) {
        m = std::min(m, std::abs(links[i].revolute ? Wrap(q[i] - b) : q[i] - b));
      }
    }
    return m;
  }
};

Robot LoadRobot(const std::string& key) {
  std::ifstream in(testing::DataPath("robots/robots_dh.json"));
  EXPECT_TRUE(in) << "cannot read data/robots/robots_dh.json";
  const nlohmann::json robots = nlohmann::json::parse(in)["robots"];
  const nlohmann::json& r = robots.at(key);
  Robot robot;
  robot.key = key;
  for (const auto& j : r["links"]) {
    RobotLink l;
    l.revolute = j["type"] == "R";
    l.a = j["a"].get<double>();
    l.alpha = j["alpha"].get<double>();
    l.offset = j.value("offset", 0.0);
    (l.revolute ? l.d : l.theta) = j[l.revolute ? "d" : "theta"].get<double>();
    if (j.contains("qlim")) l.qlim = Range{j["qlim"][0].get<double>(), j["qlim"][1].get<double>()};
    robot.links.push_back(l);
  }
  for (const auto& query : r["ik_queries"]) robot.seeds.push_back(query["q_seed"].get<std::vector<double>>());
  return robot;
}

// The library's chain. Standard DH equals the library's Rz Tz Rx Tx because Rx and Tx
// commute; θ = q + offset (revolute), d = q + offset (prismatic). Without limits a revolute
// joint turns fully and a prismatic one gets its stroke mirrored, [-max|qlim|, max|qlim|],
// so that both signs of d are searched.
DhChain ToChain(const Robot& robot, const Mat4& target, bool limits) {
  DhChain chain;
  for (size_t i = 0; i < robot.links.size(); ++i) {
    const RobotLink& l = robot.links[i];
    if (l.revolute) {
      DhLink link = DhLink::Revolute(l.d, l.alpha, l.a);
      if (limits) {
        const Range r = robot.Limit(i).value_or(Range{-kPi, kPi});  // explicit full circle
        link.theta_range = Range{r.lo + l.offset, r.hi + l.offset};
      }
      chain.links.push_back(link);
    } else {
      const Range q = l.qlim.value();
      const double h = std::max(std::abs(q.lo), std::abs(q.hi));
      const Range r = limits ? q : Range{-h, h};
      chain.links.push_back(
          DhLink::Prismatic(l.theta, l.alpha, l.a, Range{r.lo + l.offset, r.hi + l.offset}));
    }
  }
  Eigen::Matrix4d t;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) t(i, j) = target[i][j];
  chain.target = t;
  return chain;
}

struct IkResult {
  std::vector<std::vector<double>> q;  // joint values of the robot's table (value − offset)
  bool ok = false;
};

// Solves with the library and checks what holds for every solve: a complete search, isolated
// solutions, all certified, each closing the loop by the test's own 4×4 product to 1e-8.
IkResult SolveIk(const Robot& robot, const Mat4& target, bool limits, const std::string& what) {
  SCOPED_TRACE(what);
  Problem m;
  m.path = robot.key + (limits ? "-limits" : "");
  m.name = m.path;
  m.chain = ToChain(robot, target, limits);
  StatusOr<SolveReport> report = SolveMechanism(m, m.solver);
  IkResult result;
  EXPECT_TRUE(report.ok()) << report.status().message();
  if (!report.ok()) return result;
  ::testing::Test::RecordProperty(what + " solve_ms", std::to_string(1e3 * report->total_time_s));
  const SolutionSet& set = report->solutions;
  EXPECT_TRUE(report->summary.complete());
  EXPECT_LE(set.dimension, 0);  // isolated solutions, or (-1) no solution box at all
  EXPECT_TRUE(set.dimension == 0 || set.solutions.empty());
  for (const Solution& s : set.solutions) {
    EXPECT_TRUE(s.certified);
    std::vector<double> q(robot.links.size());
    for (size_t i = 0; i < q.size(); ++i) q[i] = s.values[i] - robot.links[i].offset;
    EXPECT_LT(MaxDifference(robot.Fk(q), target), 1e-8);
    result.q.push_back(q);
  }
  result.ok = true;
  return result;
}

bool Contains(const Robot& robot, const std::vector<std::vector<double>>& set,
              const std::vector<double>& q) {
  for (const auto& s : set) {
    if (robot.Distance(s, q) < 1e-8) return true;
  }
  return false;
}

// Full range: `count` certified solutions, the seed among them. With the table's limits:
// exactly the full-range solutions within the limits. Returns that number.
size_t CheckPose(const Robot& robot, const std::vector<double>& seed, size_t count,
                 const std::string& what) {
  const Mat4 target = robot.Fk(seed);
  const IkResult all = SolveIk(robot, target, false, what);
  EXPECT_EQ(all.q.size(), count) << what;
  EXPECT_TRUE(Contains(robot, all.q, seed)) << what << ": the seed is not among the solutions";
  for (size_t i = 0; i < all.q.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      EXPECT_GT(robot.Distance(all.q[i], all.q[j]), 1e-6) << what << ": a solution reported twice";
    }
  }

  std::vector<std::vector<double>> expected;
  for (const auto& q : all.q) {
    EXPECT_GT(robot.LimitMargin(q), 1e-6) << what << ": a solution on a joint limit";
    if (robot.WithinLimits(q)) expected.push_back(q);
  }
  const IkResult limited = SolveIk(robot, target, true, what + " with limits");
  EXPECT_EQ(limited.q.size(), expected.size()) << what;
  for (const auto& q : expected) EXPECT_TRUE(Contains(robot, limited.q, q)) << what;
  for (const auto& q : limited.q) EXPECT_TRUE(robot.WithinLimits(q)) << what;
  EXPECT_EQ(Contains(robot, limited.q, seed), robot.WithinLimits(seed)) << what;
  return expected.size();
}

TEST(RobotInverseKinematicsTest, Puma560HasEightSolutionsAndTheLimitsKeepTheirSubset) {
  const Robot puma = LoadRobot("puma560");
  ASSERT_EQ(puma.seeds.size(), 2u);
  // qn = (0, π/4, π, 0, π/4, 0) has q3 = π, outside joint 3's ±135°: it is filtered out.
  EXPECT_FALSE(puma.WithinLimits(puma.seeds[0]));
  EXPECT_EQ(CheckPose(puma, puma.seeds[0], 8, "puma560 qn"), 2u);
  EXPECT_EQ(CheckPose(puma, puma.seeds[1], 8, "puma560 query 2"), 2u);
}

TEST(RobotInverseKinematicsTest, Ur5HasEightSolutions) {
  const Robot ur5 = LoadRobot("ur5");
  ASSERT_EQ(ur5.seeds.size(), 1u);
  // The table gives no UR5 limits (the real arm's ±2π would clamp to the whole circle):
  // the solve "with limits" gives each joint the explicit range [-π, π] and keeps all 8.
  EXPECT_EQ(CheckPose(ur5, ur5.seeds[0], 8, "ur5 seed"), 8u);
  std::vector<double> perturbed = ur5.seeds[0];
  const std::vector<double> delta = {0.45, -0.3, 0.25, 0.6, -0.35, 0.5};
  for (size_t i = 0; i < perturbed.size(); ++i) perturbed[i] += delta[i];
  const Mat4 target = ur5.Fk(perturbed);
  const IkResult r = SolveIk(ur5, target, false, "ur5 perturbed");
  EXPECT_EQ(r.q.size(), 8u);
  EXPECT_TRUE(Contains(ur5, r.q, perturbed));
}

// The Stanford arm (RRP + spherical wrist): every solution of a pose has the same |d3|
// (the wrist centre's distance from the shoulder fixes it), and half have d3 < 0. The
// table's seed, RTB-MATLAB's test pose with d3 = 0.3 m, lies just below qlim's 0.3048 m, so
// with the limits no solution remains; a pose with d3 inside the stroke keeps four.
TEST(RobotInverseKinematicsTest, StanfordArmHasEightSolutionsHalfWithNegativeStroke) {
  const Robot stanford = LoadRobot("stanford_arm");
  ASSERT_EQ(stanford.seeds.size(), 1u);
  EXPECT_EQ(CheckPose(stanford, stanford.seeds[0], 8, "stanford seed"), 0u);
  std::vector<double> inside = stanford.seeds[0];
  inside[2] = 0.6;
  inside[3] += 0.4, inside[4] += 0.3, inside[5] -= 0.2;
  EXPECT_EQ(CheckPose(stanford, inside, 8, "stanford d3 = 0.6"), 4u);
}

// data/mechanisms/<robot>-ik.json is the table's chain with the FK of the first seed.
TEST(RobotInverseKinematicsTest, MechanismFilesMatchTheTable) {
  for (const auto& [key, file] : {std::pair<std::string, std::string>{"puma560", "puma560-ik"},
                                  {"ur5", "ur5-ik"},
                                  {"stanford_arm", "stanford-arm-ik"}}) {
    SCOPED_TRACE(file);
    const Robot robot = LoadRobot(key);
    const Problem m = testing::LoadMechanism(file);
    EXPECT_EQ(m.name, file);
    EXPECT_TRUE(m.warnings.empty());
    const DhChain expected = ToChain(robot, robot.Fk(robot.seeds[0]), false);
    ASSERT_EQ(m.chain.links.size(), expected.links.size());
    for (size_t i = 0; i < expected.links.size(); ++i) {
      const DhLink &got = m.chain.links[i], &want = expected.links[i];
      EXPECT_EQ(got.joint, want.joint);
      EXPECT_EQ(got.alpha, want.alpha);
      EXPECT_EQ(got.a, want.a);
      if (want.d_varies()) {
        ASSERT_TRUE(got.d_range.has_value());
        EXPECT_EQ(got.d_range->lo, want.d_range->lo);
        EXPECT_EQ(got.d_range->hi, want.d_range->hi);
        EXPECT_EQ(got.theta, want.theta);
      } else {
        EXPECT_EQ(got.d, want.d);
        EXPECT_FALSE(got.theta_range.has_value());  // a full turn
      }
    }
    ASSERT_TRUE(m.chain.target.has_value());
    EXPECT_LT((*m.chain.target - *expected.target).cwiseAbs().maxCoeff(), 1e-14);
  }
}

}  // namespace
}  // namespace constraint
