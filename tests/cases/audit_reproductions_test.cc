// The reproductions of an adversarial audit of pruning and certification, one test per
// defect: each failed before its fix. Expected roots are planted and closed here with
// plain 4×4 DH products, independently of the library.
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
using Mat4 = std::array<std::array<double, 4>, 4>;

Mat4 Mul(const Mat4& x, const Mat4& y) {
  Mat4 m{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) m[i][j] += x[i][k] * y[k][j];
  return m;
}

// Standard DH: Rz(θ) Tz(d) Tx(a) Rx(α).
Mat4 Dh(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  return {{{ct, -st * ca, st * sa, a * ct},
           {st, ct * ca, -ct * sa, a * st},
           {0, sa, ca, d},
           {0, 0, 0, 1}}};
}

std::string MatrixJson(const Mat4& m) {
  std::string s = "[";
  for (int i = 0; i < 4; ++i) {
    s += i ? ",[" : "[";
    for (int j = 0; j < 4; ++j) {
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%s%.17g", j ? "," : "", m[i][j]);
      s += buffer;
    }
    s += "]";
  }
  return s + "]";
}

SolveReport SolveText(const std::string& links, const std::string& target,
                      const std::string& options = "{}") {
  const std::string text = R"({"format":"constraint-mechanism/1","name":"audit","dh_chain":{"links":)" +
                           links + R"(,"target":)" + target + R"(},"options":)" + options + "}";
  StatusOr<Problem> file = ParseMechanism(text, "audit.json");
  EXPECT_TRUE(file.ok()) << file.status().message();
  if (!file.ok()) return {};
  SolverOptions solver;
  solver.max_boxes = 2'000'000;
  StatusOr<SolveReport> report = SolveMechanism(*file, solver);
  EXPECT_TRUE(report.ok()) << report.status().message();
  return report.ok() ? *report : SolveReport{};
}

// True if a listed solution (a certified one, if `certified`) lies within `tolerance`
// of `expected` (angles modulo 2π).
bool HasSolution(const SolveReport& report, const std::vector<double>& expected,
                 bool certified, double tolerance = 1e-7) {
  for (const Solution& s : report.solutions.solutions) {
    if ((certified && !s.certified) || s.values.size() != expected.size()) continue;
    bool near = true;
    for (size_t i = 0; i < expected.size(); ++i) {
      double d = s.values[i] - expected[i];
      if (report.variable_kinds[i] == VariableKind::kAngle) d = std::remainder(d, 2 * kPi);
      near = near && std::abs(d) <= tolerance * (1 + std::abs(expected[i]));
    }
    if (near) return true;
  }
  return false;
}

bool HasCertified(const SolveReport& report, const std::vector<double>& expected) {
  return HasSolution(report, expected, true);
}

// Defect 1: a root at θ = π where an equation does not contain t (its far-chart form is
// −t'·f₀, zero at θ = π) was pruned by keeping f₀.
TEST(AuditReproductions, RootAtPiOfAnAngleAnEquationDoesNotContain) {
  const std::string links =
      R"([{"joint":"R","d":0,"alpha":-1.5707963267948966,"a":0},)"
      R"({"joint":"R","d":0.5,"alpha":-1.5707963267948966,"a":0},)"
      R"({"joint":"R","d":0,"alpha":-1.5707963267948966,"a":0}])";
  const Mat4 target = Mul(Mul(Dh(kPi / 2, 0, 0, -kPi / 2), Dh(kPi, 0.5, 0, -kPi / 2)),
                          Dh(kPi / 2, 0, 0, -kPi / 2));
  for (const char* strategy : {"auto", "plain"}) {
    SCOPED_TRACE(strategy);
    const SolveReport report = SolveText(
        links, MatrixJson(target), std::string(R"({"strategy":")") + strategy + "\"}");
    // Three joints against a six-dimensional target: the six closure equations are
    // consistent only because the target was made reachable, so no interval test can
    // prove the root (nothing is certified); it must be listed.
    EXPECT_TRUE(HasSolution(report, {kPi / 2, kPi, kPi / 2}, false));
  }
}

TEST(AuditReproductions, PlanarTwoLinkChainFoldedBack) {
  const std::string links =
      R"([{"joint":"R","d":0,"alpha":0,"a":1},{"joint":"R","d":0,"alpha":0,"a":1}])";
  const SolveReport report = SolveText(links, "[[-1,0,0,0],[0,-1,0,0],[0,0,1,0],[0,0,0,1]]");
  // The closure in the test's own matrices: θ = (0, π) folds the second link back.
  const Mat4 folded = Mul(Dh(0, 0, 1, 0), Dh(kPi, 0, 1, 0));
  ASSERT_NEAR(folded[0][0], -1, 1e-15);
  ASSERT_NEAR(folded[0][3], 0, 1e-15);
  EXPECT_TRUE(HasSolution(report, {0, kPi}, false));  // 3 equations, 2 unknowns
}

// Defect 2: ranges far from 0 gave no search boxes.
TEST(AuditReproductions, RangesFarFromZeroAreTakenModuloOneTurn) {
  const std::string links =
      R"([{"joint":"R","d":0,"alpha":-1.5707963267948966,"a":0,"range":[RANGE]},)"
      R"({"joint":"R","d":0,"alpha":1.5707963267948966,"a":0},)"
      R"({"joint":"R","d":0,"alpha":0,"a":0}])";
  const std::vector<double> root{0.7, -1.1, 2.3};
  const Mat4 target = Mul(Mul(Dh(root[0], 0, 0, -kPi / 2), Dh(root[1], 0, 0, kPi / 2)),
                          Dh(root[2], 0, 0, 0));
  for (int k : {-10, -7, -4, 4, 7, 10}) {
    SCOPED_TRACE(k);
    const double lo = 0.6 + 2 * kPi * k, hi = 0.9 + 2 * kPi * k;
    std::string l = links;
    l.replace(l.find("RANGE"), 5, std::to_string(lo) + "," + std::to_string(hi));
    const SolveReport report = SolveText(l, MatrixJson(target));
    EXPECT_TRUE(HasCertified(report, root)) << l;
  }
}

// Defect 4: a variable whose coefficients cancel exactly in one polynomial but not in
// its error bound was an internal error (exit 4).
TEST(AuditReproductions, PrismaticJointWhoseCoefficientsCancel) {
  const std::string links =
      R"([{"joint":"P","theta":0,"alpha":3.141592653589793,"a":0,"range":[-2,2]},)"
      R"({"joint":"R","d":0,"alpha":3.141592653589793,"a":-0.615}])";
  const SolveReport report = SolveText(links, R"("identity")");
  // Closing the loop by hand: Tz(d) Rx(π) · Rz(θ) Tx(−0.615) Rx(π) = I needs the
  // x translation −0.615·cos θ to vanish and the rotation to be the identity, which
  // Rx(π) Rz(θ) Rx(π) = Rz(−θ) is only at θ = 0: then the x offset is −0.615 ≠ 0, so
  // no configuration closes.
  EXPECT_TRUE(report.summary.complete());
  EXPECT_EQ(report.solutions.certified(), 0);
}

// Defect 5: a component dropped as rounding noise against another component's scale
// certified a root of a system without it.
TEST(AuditReproductions, TinyTranslationOfAFixedWristCentreIsNotSolved) {
  const std::string links =
      R"([{"joint":"R","d":0,"alpha":-1.5707963267948966,"a":0},)"
      R"({"joint":"R","d":0,"alpha":1.5707963267948966,"a":0},)"
      R"({"joint":"R","d":0,"alpha":0,"a":0}])";
  const std::vector<double> root{0.7, -1.1, 2.3};
  Mat4 target = Mul(Mul(Dh(root[0], 0, 0, -kPi / 2), Dh(root[1], 0, 0, kPi / 2)),
                    Dh(root[2], 0, 0, 0));
  target[0][3] = 1e-14;  // the wrist centre never moves: unreachable
  const SolveReport report = SolveText(links, MatrixJson(target));
  EXPECT_EQ(report.solutions.certified(), 0);
}

// Defect 3: with lengths ×1e6 or ×1e-6, Newton's rank decisions saw an unscaled
// Jacobian and the isolated roots became "dimension 1". Lengths are now in units of
// the mechanism's own length, so the same arm in any unit has the same solutions.
TEST(AuditReproductions, TheSameArmInAnyUnitHasTheSameSolutions) {
  // A general 6R arm and a planted root, closed with the test's own 4×4 products.
  const std::array<double, 6> d{0.31, -0.72, 0.45, 0.18, -0.66, 0.27};
  const std::array<double, 6> a{-0.52, 0.83, 0.14, -0.39, 0.61, 0.22};
  const std::array<double, 6> alpha{1.1, -0.7, 2.3, -1.9, 0.4, 2.8};
  const std::vector<double> root{0.4, -1.2, 2.1, -2.9, 0.8, 1.7};
  int certified_at_one = -1;
  for (double unit : {1.0, 1e6, 1e-6, 1e3, 1e-3}) {
    SCOPED_TRACE(unit);
    Mat4 target{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
    std::string links = "[";
    for (int i = 0; i < 6; ++i) {
      target = Mul(target, Dh(root[i], unit * d[i], unit * a[i], alpha[i]));
      char buffer[160];
      std::snprintf(buffer, sizeof buffer, R"(%s{"joint":"R","d":%.17g,"alpha":%.17g,"a":%.17g})",
                    i ? "," : "", unit * d[i], alpha[i], unit * a[i]);
      links += buffer;
    }
    links += "]";
    const SolveReport report = SolveText(links, MatrixJson(target));
    EXPECT_EQ(report.solutions.dimension, 0);
    EXPECT_TRUE(HasCertified(report, root));
    if (certified_at_one < 0) {
      certified_at_one = report.solutions.certified();
      EXPECT_GE(certified_at_one, 2);
    } else {
      EXPECT_EQ(report.solutions.certified(), certified_at_one);
    }
  }
}

// Defect 3b: the same kind of arm in millimetres exhausted memory (the planner's
// elimination of θ3, θ4 needed more than 200,000 phase-1 boxes).
TEST(AuditReproductions, ArmInMillimetresSolvesLikeInMetres) {
  const std::string links =
      R"([{"joint":"R","d":-9343.058222091218,"alpha":-2.541504701960469,"a":227.17299067003484},)"
      R"({"joint":"R","d":7108.573703190952,"alpha":-2.455490432847532,"a":-1943.7678711574536},)"
      R"({"joint":"R","d":-8123.745293857365,"alpha":-0.9709425959225229,"a":572.1726955334083},)"
      R"({"joint":"R","d":-8782.475671763721,"alpha":-2.0957236756832867,"a":-9162.805822508946},)"
      R"({"joint":"R","d":-5734.570541427246,"alpha":1.6454166035881004,"a":-1908.0713397507366},)"
      R"({"joint":"R","d":1599.4969595377095,"alpha":-1.0405551289202157,"a":2028.276607589914}])";
  const std::string target =
      "[[-0.12745960497851433,0.7973346228718677,0.5899250361431505,-9271.950277469465],"
      "[-0.1444126939025906,-0.6033566779655273,0.7842867415647162,4393.042086193722],"
      "[0.9812741833649338,0.014772214599709385,0.1920488446653674,-27232.016846932846],"
      "[0.0,0.0,0.0,1.0]]";
  const SolveReport report = SolveText(links, target);
  EXPECT_TRUE(report.summary.complete());
  // `--strategy plain` found 8 certified solutions; the default must find them too.
  EXPECT_EQ(report.solutions.certified(), 8);
  for (const Solution& s : report.solutions.solutions) EXPECT_LT(s.residual, 1e-6);
}

// Defect 4, assembly form: two prismatic joints on perpendicular axes between the ground
// and one body. The body can only sit where both slides are at 0.
TEST(AuditReproductions, TwoPerpendicularSlidesBetweenTheSameBodies) {
  const std::string text = R"({"format":"constraint-mechanism/1","name":"slides",
    "bodies":[{"name":"ground","fixed":true},{"name":"block"}],
    "joints":[
      {"name":"p1","type":"prismatic","body_a":"ground","frame_a":{"origin":[0,0,0]},
       "body_b":"block","frame_b":{"origin":[0,0,0]},"range":[-2,2]},
      {"name":"p2","type":"prismatic","body_a":"ground","frame_a":{"origin":[0,0,0],"z":[1,0,0]},
       "body_b":"block","frame_b":{"origin":[0,0,0],"z":[1,0,0]},"range":[-2,2]}]})";
  StatusOr<Problem> file = ParseMechanism(text, "slides.json");
  ASSERT_TRUE(file.ok()) << file.status().message();
  StatusOr<SolveReport> report = SolveMechanism(*file, SolverOptions{});
  ASSERT_TRUE(report.ok()) << report.status().message();
  ASSERT_EQ(report->solutions.solutions.size(), 1u);
  EXPECT_TRUE(report->solutions.solutions[0].certified);
  for (double v : report->solutions.solutions[0].values) EXPECT_NEAR(v, 0.0, 1e-9);
}

}  // namespace
}  // namespace constraint
