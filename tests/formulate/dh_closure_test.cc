#include "constraint/formulate/dh_closure.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "constraint/algebra/interval.h"
#include "constraint/system/angle_chart.h"

namespace constraint {
namespace {

DhChain RandomChain(std::mt19937& rng, const std::string& joints) {
  std::uniform_real_distribution<double> u(-1, 1);
  DhChain chain;
  for (char j : joints) {
    DhLink link;
    link.joint = j == 'R' ? DhJoint::kRevolute : j == 'P' ? DhJoint::kPrismatic : DhJoint::kCylindrical;
    link.theta = 3 * u(rng);
    link.d = u(rng);
    link.alpha = 3 * u(rng);
    link.a = u(rng);
    if (link.d_varies()) link.d_range = Range{-2, 2};
    chain.links.push_back(link);
  }
  return chain;
}

std::vector<double> RandomValues(std::mt19937& rng, const DhChain& chain) {
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<double> q;
  for (const DhLink& l : chain.links) {
    if (l.theta_varies()) q.push_back(u(rng));
    if (l.d_varies()) q.push_back(u(rng) / 2);
  }
  return q;
}

// Search coordinates of joint values, all angles in the chart `far` says and lengths
// in units of `length` (the system's Variable::scale).
std::vector<double> ChartPoint(const DhChain& chain, const std::vector<double>& q, Monomial far,
                               double length = 1.0) {
  std::vector<double> x = q;
  const std::vector<Variable> vars = DhVariables(chain);
  for (size_t i = 0; i < q.size(); ++i) {
    if (vars[i].kind != VariableKind::kAngle) {
      x[i] = q[i] / length;
      continue;
    }
    const double shift = (far >> i & 1) ? std::numbers::pi : 0.0;
    x[i] = std::tan(WrapAngle(q[i] - shift) / 2);
  }
  return x;
}

TEST(DhClosureTest, LoopProductMatchesMatrixProduct) {
  std::mt19937 rng(11);
  for (const std::string joints : {"RRRRRR", "RPCR", "CCRP"}) {
    for (int trial = 0; trial < 10; ++trial) {
      const DhChain chain = RandomChain(rng, joints);  // no target: the plain product
      const std::vector<double> q = RandomValues(rng, chain);
      const LoopClosure loop = DhLoopClosure(chain);
      for (Monomial far : {Monomial{0}, Monomial{0b101}}) {
        const std::vector<double> x = ChartPoint(chain, q, far);
        const DualQuaternion<double> g = loop.Evaluate<double>(x, far);
        EXPECT_LT((TransformFromDualQuaternion(g) - ForwardKinematics(chain, q)).cwiseAbs().maxCoeff(),
                  1e-10)
            << joints << " trial " << trial;
      }
    }
  }
}

TEST(DhClosureTest, EquationsVanishExactlyWhenTheChainReachesItsTarget) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    DhChain chain = RandomChain(rng, "RRCRRR");
    const std::vector<double> q = RandomValues(rng, chain);
    chain.target = ForwardKinematics(chain, q);
    const EquationSystem system = BuildDhSystem(chain, {.redundant_equation = true});
    EXPECT_EQ(system.num_equations(), 7);
    EXPECT_EQ(system.primary_equations().size(), 6u);
    ASSERT_EQ(system.variables()[3].kind, VariableKind::kLength);  // d3
    for (Monomial far : {Monomial{0}, Monomial{0b110011}}) {
      const std::vector<double> x = ChartPoint(chain, q, far, system.variables()[3].scale);
      std::vector<double> off = x;
      off[0] += 0.05;
      std::vector<double> abs_x(x.size()), abs_off(x.size());
      for (size_t i = 0; i < x.size(); ++i) abs_x[i] = std::abs(x[i]), abs_off[i] = std::abs(off[i]);
      // Errors scale with the magnitudes summed (t grows without bound near θ = ±π).
      double at_root = 0, away = 0;
      for (int j = 0; j < system.num_equations(); ++j) {
        const MultiAffinePolynomial p = system.ChartPolynomial(j, far);
        const MultiAffinePolynomial scale = system.ChartMagnitudes(j, far);
        at_root = std::max(at_root, std::abs(p.Evaluate(x)) / scale.Evaluate(abs_x));
        away = std::max(away, std::abs(p.Evaluate(off)) / scale.Evaluate(abs_off));
        // The expansion and the factor product agree.
        const double direct = system.loops()[0].Evaluate<double>(off, far).component(
            system.equations()[j].component);
        EXPECT_NEAR(p.Evaluate(off), direct, 1e-13 * scale.Evaluate(abs_off));
      }
      EXPECT_LT(at_root, 1e-13);
      EXPECT_GT(away, 1e-4);
    }
  }
}

TEST(DhClosureTest, IntervalEvaluationEnclosesDoubleEvaluation) {
  std::mt19937 rng(13);
  const DhChain chain = RandomChain(rng, "RRRRRR");
  const LoopClosure loop = DhLoopClosure(chain);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> x(6);
    std::vector<Interval> xi(6);
    for (int i = 0; i < 6; ++i) xi[i] = Interval(x[i] = u(rng));
    const DualQuaternion<double> g = loop.Evaluate<double>(x, 0b11);
    const DualQuaternion<Interval> gi = loop.Evaluate<Interval>(xi, 0b11);
    for (int c = 0; c < 8; ++c) {
      EXPECT_TRUE(gi.component(c).Contains(g.component(c)));
      EXPECT_LT(gi.component(c).radius(), 1e-12);
    }
  }
}

TEST(DhClosureTest, CornerProductsAreTheProductsAtTheCorners) {
  // Against the 4×4 product at each corner, so the corner numbering is checked too.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const std::string joints : {"RRRRRR", "RPCR", "CCRP"}) {
    const DhChain chain = RandomChain(rng, joints);
    const LoopClosure loop = DhLoopClosure(chain);
    const std::vector<Variable> vars = DhVariables(chain);
    const int n = static_cast<int>(vars.size());
    for (Monomial far : {Monomial{0}, Monomial{0b101}}) {
      std::vector<double> lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        lo[i] = u(rng);
        hi[i] = lo[i] + 0.5 * (1 + u(rng));
      }
      const std::vector<DualQuaternion<double>> corners = loop.EvaluateCorners<double>(lo, hi, far);
      const std::vector<Interval> lo_i(lo.begin(), lo.end()), hi_i(hi.begin(), hi.end());
      const std::vector<DualQuaternion<Interval>> enclosed =
          loop.EvaluateCorners<Interval>(lo_i, hi_i, far);
      ASSERT_EQ(corners.size(), size_t{1} << n);
      ASSERT_EQ(enclosed.size(), corners.size());
      for (int c = 0; c < (1 << n); ++c) {
        std::vector<double> x(n), q(n);
        for (int i = 0; i < n; ++i) {
          x[i] = (c >> i & 1) ? hi[i] : lo[i];
          q[i] = vars[i].kind == VariableKind::kAngle
                     ? 2 * std::atan(x[i]) + ((far >> i & 1) ? std::numbers::pi : 0.0)
                     : x[i];
        }
        EXPECT_LT((TransformFromDualQuaternion(corners[c]) - ForwardKinematics(chain, q))
                      .cwiseAbs()
                      .maxCoeff(),
                  1e-10)
            << joints << " corner " << c;
        for (int k = 0; k < 8; ++k) {
          EXPECT_TRUE(enclosed[c].component(k).Contains(corners[c].component(k)));
        }
      }
    }
  }
}

TEST(DhClosureTest, GradientIsTheDerivativeOfTheProduct) {
  // Against central differences of Evaluate: the product is affine in each variable, so
  // the difference quotient is exact up to rounding.
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const std::string joints : {"RRRRRR", "RPCR", "CCRP"}) {
    const DhChain chain = RandomChain(rng, joints);
    const LoopClosure loop = DhLoopClosure(chain);
    const int n = static_cast<int>(DhVariables(chain).size());
    for (Monomial far : {Monomial{0}, Monomial{0b110}}) {
      std::vector<double> x(n + 1);
      for (double& v : x) v = u(rng);  // one more than the loop has: its gradient is 0
      DualQuaternion<double> value;
      std::vector<DualQuaternion<double>> gradient;
      loop.EvaluateWithGradient(x, far, &value, &gradient);
      ASSERT_EQ(gradient.size(), x.size());
      const DualQuaternion<double> at_x = loop.Evaluate<double>(x, far);
      for (int k = 0; k < 8; ++k) EXPECT_NEAR(value.component(k), at_x.component(k), 1e-12);
      for (int i = 0; i <= n; ++i) {
        std::vector<double> up = x, down = x;
        up[i] += 0.5;
        down[i] -= 0.5;
        const DualQuaternion<double> a = loop.Evaluate<double>(up, far), b = loop.Evaluate<double>(down, far);
        for (int k = 0; k < 8; ++k) {
          EXPECT_NEAR(gradient[i].component(k), a.component(k) - b.component(k), 1e-10)
              << joints << " variable " << i << " component " << k;
        }
      }
    }
  }
}

TEST(DhClosureTest, LengthVariablesNeedARange) {
  DhChain chain;
  DhLink slider;
  slider.joint = DhJoint::kPrismatic;  // no range
  chain.links.push_back(slider);
  EXPECT_THROW(BuildDhSystem(chain), std::invalid_argument);
  EXPECT_THROW(BuildDhSystem(DhChain{}), std::invalid_argument);
}

TEST(DhClosureTest, SphericalChainHasOnlyRotationalEquations) {
  DhChain chain;
  for (double alpha : {-std::numbers::pi / 2, std::numbers::pi / 2, 0.0}) {
    chain.links.push_back(DhLink::Revolute(0, alpha, 0));
  }
  chain.target = ForwardKinematics(chain, std::vector<double>{0.3, 0.2, 0.1});
  const EquationSystem system = BuildDhSystem(chain);
  EXPECT_EQ(system.num_equations(), 3);  // the dual part vanishes identically
}

}  // namespace
}  // namespace constraint

namespace constraint {
namespace {

// A chain too long to expand is refused before anything of size 2^n is built.
TEST(DhClosureTest, ALoopTooLongIsRefusedBeforeItIsExpanded) {
  std::mt19937 rng(41);
  const DhChain chain = RandomChain(rng, std::string(33, 'R'));
  EXPECT_THROW(BuildDhSystem(chain), std::invalid_argument);
}

}  // namespace
}  // namespace constraint
