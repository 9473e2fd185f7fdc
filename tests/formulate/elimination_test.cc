// Variable elimination (thesis §6.1) and the two-phase search: the reduced system's
// solutions contain every solution of the full one, and the two phases find exactly the
// solutions the plain search finds, certified on the original equations.
#include "constraint/formulate/elimination.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "constraint/analyze/solution_set.h"
#include "constraint/system/angle_chart.h"
#include "constraint/formulate/dh_closure.h"
#include "constraint/strategy/two_phase_search.h"
#include "test_support.h"

namespace constraint {
namespace {

double AngleDistance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(WrapAngle(a[i] - b[i])));
  return d;
}

Monomial Mask(std::initializer_list<int> variables) {
  Monomial m = 0;
  for (int v : variables) m |= Monomial{1} << v;
  return m;
}

struct Compared {
  SolutionSet plain, eliminated;
  TwoPhaseResult phases;
  SearchResult plain_search;
};

Compared SolveBoth(const DhChain& chain, Monomial eliminate, const SolverOptions& options) {
  const EquationSystem full = BuildDhSystem(chain);
  Compared c;
  c.plain_search = Solve(full, options);
  AnalysisOptions analysis;
  analysis.closure_residual = [&](std::span<const double> q) { return ClosureResidual(chain, q); };
  c.plain = AnalyzeSolutions(full, c.plain_search, analysis);
  StatusOr<EliminatedSystem> e = EliminateVariables(full, 0, eliminate);
  EXPECT_TRUE(e.ok()) << e.status().message();
  if (!e.ok()) return c;
  c.phases = SolveTwoPhase(full, *e, options);
  c.eliminated = AnalyzeSolutions(full, c.phases.full, analysis);
  return c;
}

void ExpectSameSolutions(const Compared& c) {
  ASSERT_EQ(c.eliminated.solutions.size(), c.plain.solutions.size());
  for (const Solution& s : c.plain.solutions) {
    double best = 1e9;
    const Solution* match = nullptr;
    for (const Solution& t : c.eliminated.solutions) {
      if (const double d = AngleDistance(s.values, t.values); d < best) best = d, match = &t;
    }
    ASSERT_NE(match, nullptr);
    EXPECT_LT(best, 1e-8);
    EXPECT_EQ(match->certified, s.certified);
    EXPECT_LT(match->residual, 1e-9);
  }
}

// θ6 and θ1, consecutive around the loop through the target (thesis Table 6.1). (θ5 and
// θ6 would not do: their axes intersect, a₅ = d₆ = 0, and the reduced equations are
// then dependent.)
TEST(EliminationTest, SixteenSolutionsWithT1T6Eliminated) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const Compared c = SolveBoth(m.chain, Mask({0, 5}), m.solver);
  ExpectSameSolutions(c);
  EXPECT_EQ(c.eliminated.certified(), 16);
  std::printf("  6r-16: plain %lld boxes; eliminated: phase 1 %lld, phase 2 %lld\n",
              static_cast<long long>(c.plain_search.summary.processed_boxes),
              static_cast<long long>(c.phases.reduced.summary.processed_boxes),
              static_cast<long long>(c.phases.full.summary.processed_boxes));
}

// Phase 2 settles its seeds by Krawczyk's test where it can (a seed box below σ around
// one simple root): each settled box holds a point that closes the loop in 4×4
// matrices, the solutions are the plain search's (above), and the settled roots' boxes
// are their certificates.
void ExpectSettledSeedsHoldRoots(const DhChain& chain, const Compared& c) {
  const EquationSystem full = BuildDhSystem(chain);
  EXPECT_GT(c.phases.full.summary.proven_boxes, 0);
  int settled = 0;
  for (const SolutionBox& b : c.phases.full.solution_boxes) {
    if (!b.unique_root) continue;
    ++settled;
    EXPECT_TRUE(b.verified && b.refined);
    EXPECT_TRUE(b.box.Contains(b.refined_point, 1e-12));
    EXPECT_LT(ClosureResidual(chain, JointValues(full, b.box.far_charts, b.refined_point)), 1e-9);
  }
  EXPECT_GT(settled, 0);
  EXPECT_LE(settled, c.phases.full.summary.proven_boxes);
  EXPECT_EQ(c.eliminated.certified(), static_cast<int>(c.eliminated.solutions.size()));
}

TEST(EliminationTest, SettledSeedsHoldTheirRoots) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const Compared c = SolveBoth(m.chain, Mask({0, 5}), m.solver);
  ExpectSameSolutions(c);
  ExpectSettledSeedsHoldRoots(m.chain, c);
  const Problem bad = testing::LoadMechanism("6r-bad-eg0");
  const Compared wrist = SolveBoth(bad.chain, Mask({3, 4, 5}), bad.solver);
  ExpectSameSolutions(wrist);
  ExpectSettledSeedsHoldRoots(bad.chain, wrist);
}

TEST(EliminationTest, BadEg0WithTheWristEliminated) {
  const Problem m = testing::LoadMechanism("6r-bad-eg0");
  const Compared c = SolveBoth(m.chain, Mask({3, 4, 5}), m.solver);  // the wrist
  ExpectSameSolutions(c);
  EXPECT_EQ(c.eliminated.solutions.size(), 8u);
  std::printf("  bad-eg0: plain %lld boxes; eliminated: phase 1 %lld, phase 2 %lld\n",
              static_cast<long long>(c.plain_search.summary.processed_boxes),
              static_cast<long long>(c.phases.reduced.summary.processed_boxes),
              static_cast<long long>(c.phases.full.summary.processed_boxes));
}

// Random 6R inverse-kinematics problems posed by forward kinematics: the same solutions
// with and without elimination, and the posing configuration among them.
TEST(EliminationTest, RandomInverseKinematicsAgreesWithThePlainSearch) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 4; ++trial) {
    DhChain chain;
    for (int i = 0; i < 6; ++i) chain.links.push_back(DhLink::Revolute(u(rng), 3 * u(rng), u(rng)));
    std::vector<double> q;
    for (int i = 0; i < 6; ++i) q.push_back(3 * u(rng));
    chain.target = ForwardKinematics(chain, q);
    const Compared c = SolveBoth(chain, Mask({0, 5}), SolverOptions{});
    ExpectSameSolutions(c);
    bool posed = false;
    for (const Solution& s : c.eliminated.solutions) posed |= AngleDistance(s.values, q) < 1e-7;
    EXPECT_TRUE(posed) << "trial " << trial;
  }
}

// With three angles eliminated, phase 2 from their closed form (TripleRecovery) finds
// the solutions that phase 2 over every chart combination finds, among them the posing
// configuration q, and processes fewer boxes.
void ExpectClosedFormAgreesWithEveryChart(const DhChain& chain, Monomial triple, const std::vector<double>& q) {
  const EquationSystem full = BuildDhSystem(chain);
  StatusOr<EliminatedSystem> e = EliminateVariables(full, 0, triple);
  ASSERT_TRUE(e.ok());
  ASSERT_TRUE(e->triple_recoveries[0].has_value());
  AnalysisOptions analysis;
  analysis.closure_residual = [&](std::span<const double> x) { return ClosureResidual(chain, x); };
  Compared c;
  c.phases = SolveTwoPhase(full, *e, SolverOptions{});
  c.eliminated = AnalyzeSolutions(full, c.phases.full, analysis);
  e->triple_recoveries[0].reset();  // every chart combination instead
  const TwoPhaseResult combinations = SolveTwoPhase(full, *e, SolverOptions{});
  c.plain = AnalyzeSolutions(full, combinations.full, analysis);
  ExpectSameSolutions(c);
  bool posed = false;
  for (const Solution& s : c.eliminated.solutions) posed |= AngleDistance(s.values, q) < 1e-7;
  EXPECT_TRUE(posed);
  EXPECT_LT(c.phases.full.summary.processed_boxes, combinations.full.summary.processed_boxes);
}

// Arms with a spherical wrist of random twists (a₄ = a₅ = d₅ = 0), posed by forward
// kinematics, the wrist eliminated: phase 2 from the wrist's closed form finds what phase
// 2 over every chart combination finds (and, on the first arm, what the plain search
// finds), the posing configuration among them.
// A random arm with a spherical wrist (a₄ = a₅ = d₅ = 0): random twists, the middle one
// `middle_twist` where given.
DhChain RandomWrist(std::mt19937& rng, std::optional<double> middle_twist = std::nullopt) {
  std::uniform_real_distribution<double> u(-1, 1), twist(0.2, 2.9);
  DhChain chain;
  for (int i = 0; i < 3; ++i) chain.links.push_back(DhLink::Revolute(u(rng), 3 * u(rng), u(rng)));
  chain.links.push_back(DhLink::Revolute(u(rng), twist(rng), 0.0));
  chain.links.push_back(DhLink::Revolute(0.0, middle_twist ? *middle_twist : twist(rng), 0.0));
  chain.links.push_back(DhLink::Revolute(u(rng), 3 * u(rng), u(rng)));
  return chain;
}

TEST(EliminationTest, RandomWristsFromTheirClosedFormAgreeWithEveryChart) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 6; ++trial) {
    DhChain chain = RandomWrist(rng, trial == 0 ? std::optional<double>(M_PI / 2) : std::nullopt);
    std::vector<double> q;
    for (int i = 0; i < 6; ++i) q.push_back(3 * u(rng));
    chain.target = ForwardKinematics(chain, q);
    if (trial == 0) ExpectSameSolutions(SolveBoth(chain, Mask({3, 4, 5}), SolverOptions{}));

    SCOPED_TRACE(trial);
    ExpectClosedFormAgreesWithEveryChart(chain, Mask({3, 4, 5}), q);
  }
}

// Wrist angles at 0 and π, where one chart's coordinate t = s/(1 + c) or t′ = −s/(1 − c)
// is unbounded: the closed form still keeps each root to the chart that holds it (a
// piece of |t| ≤ 1 holds only one sign of cos θ), so every phase-2 box is settled by
// Krawczyk's test and none is searched over a whole chart. PUMA 560 at its "qn"
// posture and random wrists, against phase 2 over every chart combination.
TEST(EliminationTest, WristAnglesAtZeroAndPiStayInTheirCharts) {
  const Problem puma = testing::LoadMechanism("puma560-ik");
  std::vector<std::pair<DhChain, std::vector<double>>> arms = {
      {puma.chain, {0, M_PI / 4, M_PI, 0, M_PI / 4, 0}}};
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 4; ++trial) {
    DhChain chain = RandomWrist(rng);
    const double special[] = {0.0, M_PI, -M_PI / 2, M_PI / 2};
    arms.push_back({chain, {3 * u(rng), 3 * u(rng), 3 * u(rng), special[trial], 1.0 + 0.5 * u(rng), special[3 - trial]}});
  }
  for (auto& [chain, q] : arms) {
    SCOPED_TRACE(::testing::PrintToString(q));
    chain.target = ForwardKinematics(chain, q);
    ExpectClosedFormAgreesWithEveryChart(chain, Mask({3, 4, 5}), q);
    const EquationSystem full = BuildDhSystem(chain);
    StatusOr<EliminatedSystem> e = EliminateVariables(full, 0, Mask({3, 4, 5}));
    ASSERT_TRUE(e.ok());
    const TwoPhaseResult phases = SolveTwoPhase(full, *e, SolverOptions{});
    EXPECT_GT(phases.full.summary.proven_boxes, 0);
    EXPECT_EQ(phases.full.summary.processed_boxes, phases.full.summary.proven_boxes);
  }
}

// Arms with three parallel axes (θ2, θ3, θ4 with α₂ = α₃ = 0, as UR5's), likewise
// (without the plain search, which takes seconds on them).
TEST(EliminationTest, RandomParallelTriplesFromTheirClosedFormAgreeWithEveryChart) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 6; ++trial) {
    DhChain chain;
    chain.links.push_back(DhLink::Revolute(u(rng), 3 * u(rng), u(rng)));
    chain.links.push_back(DhLink::Revolute(u(rng), 0.0, 2 * u(rng)));
    chain.links.push_back(DhLink::Revolute(u(rng), 0.0, 2 * u(rng)));
    for (int i = 0; i < 3; ++i) chain.links.push_back(DhLink::Revolute(u(rng), 3 * u(rng), u(rng)));
    std::vector<double> q;
    for (int i = 0; i < 6; ++i) q.push_back(3 * u(rng));
    chain.target = ForwardKinematics(chain, q);

    SCOPED_TRACE(trial);
    ExpectClosedFormAgreesWithEveryChart(chain, Mask({1, 2, 3}), q);
  }
}

TEST(EliminationTest, RefusesWhatItCannotEliminate) {
  DhChain chain;
  chain.links = {DhLink::Revolute(0.1, 0.5, 1), DhLink::Prismatic(0.2, 0.3, 0.4, Range{-1, 1}),
                 DhLink::Revolute(0.3, 0.7, 1), DhLink::Revolute(0.2, 0.1, 1)};
  const EquationSystem s = BuildDhSystem(chain);  // variables θ1, d2, θ3, θ4
  EXPECT_FALSE(EliminateVariables(s, 0, 0).ok());
  EXPECT_FALSE(EliminateVariables(s, 1, Mask({0})).ok());
  EXPECT_FALSE(EliminateVariables(s, 0, Mask({0, 1, 2, 3})).ok());  // nothing kept
  EXPECT_FALSE(EliminateVariables(s, 0, Mask({0, 2})).ok());        // not consecutive
  EXPECT_FALSE(EliminateVariables(s, 0, Mask({1})).ok());           // a length
  EXPECT_TRUE(EliminateVariables(s, 0, Mask({3, 0})).ok());         // θ4, θ1: around the loop
}

void ExpectSameEquations(const EquationSystem& a, const EquationSystem& b) {
  ASSERT_EQ(a.num_variables(), b.num_variables());
  ASSERT_EQ(a.equations().size(), b.equations().size());
  for (size_t i = 0; i < a.equations().size(); ++i) {
    EXPECT_TRUE(a.equations()[i].polynomial == b.equations()[i].polynomial) << i;
    EXPECT_TRUE(a.equations()[i].magnitudes == b.equations()[i].magnitudes) << i;
    EXPECT_EQ(a.equations()[i].loop, b.equations()[i].loop) << i;
  }
  EXPECT_EQ(a.loops().size(), b.loops().size());
}

// A loop's reduction, made once, assembles into the systems the one-step calls build: a
// planner reuses it across the combinations it weighs.
TEST(EliminationTest, ALoopReductionAssemblesAsTheOneStepCalls) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem s = BuildDhSystem(m.chain, m.formulation);
  const LoopElimination t1t6{0, Mask({0, 5})}, t2t3{0, Mask({1, 2})};
  StatusOr<LoopReduction> a = ReduceLoop(s, t1t6), b = ReduceLoop(s, t2t3);
  ASSERT_TRUE(a.ok() && b.ok());
  StatusOr<EliminatedSystem> assembled = AssembleElimination(s, {*a});
  StatusOr<EliminatedSystem> direct = EliminateVariables(s, {t1t6});
  ASSERT_TRUE(assembled.ok() && direct.ok());
  ExpectSameEquations(assembled->reduced, direct->reduced);
  EXPECT_EQ(assembled->kept, direct->kept);
  EXPECT_EQ(assembled->eliminated, direct->eliminated);
  ASSERT_EQ(assembled->recoveries.size(), 1u);
  EXPECT_EQ(assembled->recoveries[0].has_value(), direct->recoveries[0].has_value());
  StatusOr<EliminatedSystem> pairs = AssembleRedundantPairs(s, {*a, *b});
  StatusOr<EliminatedSystem> pairs_direct = EliminatePairsRedundantly(s, {t1t6, t2t3});
  ASSERT_TRUE(pairs.ok() && pairs_direct.ok());
  ExpectSameEquations(pairs->reduced, pairs_direct->reduced);
  EXPECT_FALSE(AssembleElimination(s, {}).ok());
  EXPECT_FALSE(AssembleElimination(s, {*a, *b}).ok());  // one loop twice
  // 6r-16's axes 1, 2, 3 do not meet: their right side spans every component, which
  // R̄'s rank shows before the magnitudes are expanded.
  EXPECT_FALSE(ReduceLoop(s, {0, Mask({0, 1, 2})}).ok());
}

}  // namespace
}  // namespace constraint
