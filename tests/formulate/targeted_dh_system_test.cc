// A target refilled into an arm's expansion (ConstantSlotExpansion, TargetedDhSystem,
// SlottedLoopReduction) against the loop expanded afresh with the target in place, and
// against a pose planted by forward kinematics on plain 4×4 matrices.
#include "constraint/formulate/targeted_dh_system.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "constraint/formulate/elimination.h"
#include "pipeline/ik_newton.h"

namespace constraint {
namespace {

DualQuaternion<double> RandomDualQuaternion(std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  DualQuaternion<double> g;
  for (int c = 0; c < 8; ++c) g.component(c) = u(*rng);
  return g;
}

// A loop of random constants (with radii) and joints, a random constant as the slot.
std::vector<LoopFactor> RandomLoop(std::mt19937* rng, int joints, int* slot) {
  std::vector<LoopFactor> factors;
  std::uniform_int_distribution<int> pick(0, joints);
  const int slot_after = pick(*rng);  // the slot after this many joints
  for (int j = 0; j <= joints; ++j) {
    if (j == slot_after) {
      *slot = static_cast<int>(factors.size());
      factors.push_back({LoopFactor::Kind::kConstant, {}, -1});
    }
    DualQuaternion<double> radius;
    for (int c = 0; c < 8; ++c) radius.component(c) = 1e-16;
    factors.push_back({LoopFactor::Kind::kConstant, RandomDualQuaternion(rng, 1.0), -1, radius});
    if (j < joints) {
      factors.push_back({j % 3 == 2 ? LoopFactor::Kind::kTranslationZ : LoopFactor::Kind::kRotationZ, {}, j});
    }
  }
  return factors;
}

// Expanded afresh or refilled, each coefficient lies within γ·magnitude of the exact one,
// so the two differ by at most 2γ·magnitude; the magnitudes agree to rounding; and the
// polynomials take the value of the loop product, evaluated factor by factor.
TEST(ConstantSlotExpansionTest, ARefillIsTheLoopExpandedWithTheValueInPlace) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 40; ++trial) {
    int slot = -1;
    const int joints = 1 + trial % 6;
    const std::vector<LoopFactor> factors = RandomLoop(&rng, joints, &slot);
    const ConstantSlotExpansion expansion(factors, slot);
    const DualQuaternion<double> value = RandomDualQuaternion(&rng, trial % 2 ? 1e3 : 1e-3);
    DualQuaternion<double> radius;
    for (int c = 0; c < 8; ++c) radius.component(c) = std::abs(value.component(c)) * 1e-15;
    const LoopClosure loop = expansion.Loop(value, radius);
    const DualQuaternion<MultiAffinePolynomial> fresh = loop.Expand(), refilled = expansion.Expand(value);
    const DualQuaternion<MultiAffinePolynomial> fresh_mag = loop.ExpandMagnitudes(),
                                                refilled_mag = expansion.ExpandMagnitudes(value, radius);
    const double gamma = loop.ExpansionRounding();
    ASSERT_EQ(expansion.ExpansionRounding(), gamma);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> x(static_cast<size_t>(joints));
    for (double& v : x) v = u(rng);
    const DualQuaternion<double> at_x = loop.Evaluate<double>(x, 0);
    for (int c = 0; c < 8; ++c) {
      for (const auto& t : fresh_mag.component(c).terms()) {
        const double m = t.coefficient;
        EXPECT_NEAR(refilled_mag.component(c).Coefficient(t.monomial), m, 1e-12 * m);
        EXPECT_LE(std::abs(refilled.component(c).Coefficient(t.monomial) - fresh.component(c).Coefficient(t.monomial)),
                  2 * gamma * m)
            << "trial " << trial << " component " << c;
      }
      EXPECT_EQ(refilled_mag.component(c).terms().size(), fresh_mag.component(c).terms().size());
      double scale = 0;
      for (const auto& t : fresh_mag.component(c).terms()) scale += t.coefficient;
      EXPECT_NEAR(refilled.component(c).Evaluate(x), at_x.component(c), 1e-12 * (1 + scale));
    }
  }
}

TEST(ConstantSlotExpansionTest, TheSlotMustBeAConstant) {
  std::vector<LoopFactor> factors{{LoopFactor::Kind::kRotationZ, {}, 0}, {LoopFactor::Kind::kConstant, {}, -1}};
  EXPECT_THROW(ConstantSlotExpansion(factors, 0), std::invalid_argument);
  EXPECT_THROW(ConstantSlotExpansion(factors, 2), std::invalid_argument);
  EXPECT_NO_THROW(ConstantSlotExpansion(factors, 1));
}

// Each equation's value at t_i = tan(q_i/2) of a planted pose, within its rounding bound
// (γ times its magnitudes at |t|), on random arms in small and large units.
void ExpectVanishesAt(const EquationSystem& system, const std::vector<double>& t, double gamma) {
  std::vector<double> abs_t;
  for (double v : t) abs_t.push_back(std::abs(v));
  for (const Equation& e : system.equations()) {
    const double bound = gamma * e.magnitudes.Evaluate(abs_t);
    EXPECT_LE(std::abs(e.polynomial.Evaluate(t)), 4 * bound + 1e-13 * e.magnitudes.Evaluate(abs_t));
  }
}

DhChain ScaledRandomArm(std::mt19937* rng, double unit) {
  DhChain arm = testing::RandomArm(rng);
  for (DhLink& l : arm.links) {
    l.a *= unit;
    l.d *= unit;
  }
  return arm;
}

std::vector<double> NearChartAngles(std::mt19937* rng) {
  // The near chart's polynomials hold at t = tan(θ/2) for every |θ| < π, not only |t| ≤ 1.
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  std::vector<double> q(6);
  for (double& v : q) v = u(*rng);
  return q;
}

TEST(TargetedDhSystemTest, APlantedPoseSolvesTheRefilledEquations) {
  std::mt19937 rng(43);
  for (double unit : {1e-3, 1.0, 1e3}) {
    for (int trial = 0; trial < 5; ++trial) {
      const DhChain arm = ScaledRandomArm(&rng, unit);
      StatusOr<TargetedDhSystem> targeted = TargetedDhSystem::Create(arm);
      ASSERT_TRUE(targeted.ok()) << targeted.status().message();
      const std::vector<double> q = NearChartAngles(&rng);
      const Eigen::Matrix4d target = ForwardKinematics(arm, q);
      const EquationSystem system = targeted->At(targeted->SlotOf(target));
      EXPECT_EQ(system.num_variables(), 6);
      EXPECT_EQ(system.primary_equations().size(), 6u);
      std::vector<double> t;
      for (double v : q) t.push_back(std::tan(v / 2));
      ExpectVanishesAt(system, t, system.loops()[0].ExpansionRounding());
      // A pose moved off the target does not solve them.
      std::vector<double> off = t;
      off[2] += 0.1;
      double worst = 0;
      for (const Equation& e : system.equations()) worst = std::max(worst, std::abs(e.polynomial.Evaluate(off)));
      EXPECT_GT(worst, 1e-4) << "unit " << unit;
      // The unit is the arm's own, not the target's: every target shares it.
      Eigen::Matrix4d far = target;
      far(0, 3) += 100 * unit;
      EXPECT_EQ(targeted->At(targeted->SlotOf(far)).length_unit(), system.length_unit());
    }
  }
}

TEST(TargetedDhSystemTest, CyclicPermutationsAreNotRefilled) {
  std::mt19937 rng(44);
  DhFormulationOptions options;
  options.cyclic_permutations = CyclicPermutations::kVariables;
  EXPECT_FALSE(TargetedDhSystem::Create(testing::RandomArm(&rng), options).ok());
  EXPECT_FALSE(TargetedDhSystem::Create(DhChain{}).ok());
}

// The reduction refilled equals the reduction of the refilled system: the same rows,
// coefficients within both rounding bounds; and the planted kept angles solve it.
TEST(SlottedLoopReductionTest, AFillIsTheReductionOfTheFilledLoop) {
  std::mt19937 rng(45);
  const Monomial wrist = 0b111000, elbow = 0b011100, pair = 0b000110;
  for (int trial = 0; trial < 6; ++trial) {
    const DhChain arm = ScaledRandomArm(&rng, trial % 2 ? 1e3 : 1.0);
    StatusOr<TargetedDhSystem> targeted = TargetedDhSystem::Create(arm);
    ASSERT_TRUE(targeted.ok());
    const std::vector<double> q = NearChartAngles(&rng);
    const TargetSlot slot = targeted->SlotOf(ForwardKinematics(arm, q));
    const EquationSystem full = targeted->At(slot);
    for (Monomial eliminate : {wrist, elbow, pair}) {
      for (EliminationSplit split : {EliminationSplit::kWithTrailingConstant, EliminationSplit::kEliminatedOnly}) {
        const LoopElimination e{0, eliminate, split};
        StatusOr<SlottedLoopReduction> slotted = SlottedLoopReduction::Create(
            targeted->At(targeted->SlotOf(Eigen::Matrix4d::Identity())), e, targeted->slot_index());
        StatusOr<LoopReduction> fresh = ReduceLoop(full, e);
        ASSERT_EQ(slotted.ok(), fresh.ok()) << (slotted.ok() ? fresh.status().message() : slotted.status().message());
        if (!fresh.ok()) continue;  // three axes that do not meet: refused by both
        StatusOr<LoopReduction> filled = slotted->Fill(slot.value, slot.radius);
        ASSERT_TRUE(filled.ok()) << filled.status().message();
        ASSERT_EQ(filled->equations.size(), fresh->equations.size());
        const double gamma = fresh->left.ExpansionRounding();
        for (size_t r = 0; r < fresh->equations.size(); ++r) {
          const Equation& a = filled->equations[r];
          const Equation& b = fresh->equations[r];
          for (const auto& term : b.magnitudes.terms()) {
            EXPECT_LE(std::abs(a.polynomial.Coefficient(term.monomial) - b.polynomial.Coefficient(term.monomial)),
                      2 * gamma * term.coefficient);
            EXPECT_NEAR(a.magnitudes.Coefficient(term.monomial), term.coefficient, 1e-12 * term.coefficient);
          }
        }
        std::vector<double> t;
        for (double v : q) t.push_back(std::tan(v / 2));
        std::vector<double> abs_t;
        for (double v : t) abs_t.push_back(std::abs(v));
        for (const Equation& eq : filled->equations) {
          const double m = eq.magnitudes.Evaluate(abs_t);
          EXPECT_LE(std::abs(eq.polynomial.Evaluate(t)), 4 * gamma * m + 1e-13 * m);
        }
      }
    }
  }
}

// An elimination whose right side would take the target (the constant before θ1, the
// loop's last factor, joins it) cannot be refilled: its QR would change per target.
TEST(SlottedLoopReductionTest, TheTargetOnTheEliminatedSideIsRefused) {
  std::mt19937 rng(46);
  const DhChain arm = testing::RandomArm(&rng);
  StatusOr<TargetedDhSystem> targeted = TargetedDhSystem::Create(arm);
  ASSERT_TRUE(targeted.ok());
  const EquationSystem full = targeted->At(targeted->SlotOf(Eigen::Matrix4d::Identity()));
  const LoopElimination e{0, 0b000011, EliminationSplit::kWithLeadingConstant};
  StatusOr<SlottedLoopReduction> slotted = SlottedLoopReduction::Create(full, e, targeted->slot_index());
  ASSERT_FALSE(slotted.ok());
  EXPECT_NE(slotted.status().message().find("eliminated side"), std::string::npos);
}

}  // namespace
}  // namespace constraint
