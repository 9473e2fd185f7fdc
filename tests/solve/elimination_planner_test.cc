// The elimination planner (thesis chapter 6 chosen automatically): what it rejects, what
// it picks on the thesis's 6R loops, and that its answer is the plain search's.
#include "constraint/strategy/elimination_planner.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/formulate/dh_closure.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "test_support.h"

namespace constraint {
namespace {

using testing::LoadMechanism;

bool Mentions(const std::vector<std::string>& lines, const std::string& what) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.rfind(what, 0) == 0; });
}

// In 6r-16, a3 = a5 = 0 (thesis Table 4.4): axes 3, 4 and axes 5, 6 intersect, and their
// elimination leaves a one-dimensional set (§6.2.1). No other pair meets (axes 6 and 1
// are related through the target pose, not link 6 alone).
TEST(EliminationPlannerTest, RejectsExactlyThePairsWhoseAxesMeet) {
  const Problem m = LoadMechanism("6r-16-solutions");
  std::vector<std::string> expected;
  const int n = static_cast<int>(m.chain.links.size());
  for (int i = 0; i + 1 < n; ++i) {
    const DhLink& link = m.chain.links[i];
    const bool parallel = std::abs(std::sin(link.alpha)) < 1e-12;
    if (link.a == 0 || parallel) {
      expected.push_back("theta" + std::to_string(i + 1) + ", theta" + std::to_string(i + 2));
    }
  }
  ASSERT_EQ(expected.size(), 2u);  // the table's two zero link lengths
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  std::vector<std::string> rejected;
  const std::vector<EliminationCandidate> candidates = EliminationCandidates(system, &rejected);
  EXPECT_EQ(rejected.size(), expected.size());
  for (const std::string& pair : expected) EXPECT_TRUE(Mentions(rejected, pair)) << pair;
  // The other four consecutive pairs, one at a time and (§6.2.1) all four at once.
  int single = 0, together = 0;
  for (const EliminationCandidate& c : candidates) {
    ASSERT_TRUE(c.reduced.has_value());
    single += c.eliminations.size() == 1;
    together += c.eliminations.empty() && c.reduced->eliminated == 0;
  }
  EXPECT_EQ(single, 4);
  EXPECT_EQ(together, 1);
}

struct Answer {
  SolveReport report;
  std::vector<std::vector<double>> certified;
};

Answer SolveWith(const std::string& name, const std::string& strategy) {
  Problem m = LoadMechanism(name);
  m.strategy = strategy;
  StatusOr<SolveReport> r = SolveMechanism(m, m.solver);
  EXPECT_TRUE(r.ok()) << r.status().message();
  Answer a{r.ok() ? *r : SolveReport{}, {}};
  for (const Solution& s : a.report.solutions.solutions) {
    if (s.certified) a.certified.push_back(s.values);
  }
  return a;
}

double AngleDistance(const std::vector<double>& x, const std::vector<double>& y) {
  double d = 0;
  for (size_t i = 0; i < x.size(); ++i) d = std::max(d, std::abs(std::remainder(x[i] - y[i], 2 * M_PI)));
  return d;
}

// The planner's strategy never loses a solution the plain search certifies, nor adds one.
void ExpectSameCertifiedSolutions(const Answer& plain, const Answer& planned) {
  ASSERT_EQ(plain.certified.size(), planned.certified.size());
  for (const std::vector<double>& x : plain.certified) {
    int found = 0;
    for (const std::vector<double>& y : planned.certified) found += AngleDistance(x, y) < 1e-7;
    EXPECT_EQ(found, 1);
  }
}

TEST(EliminationPlannerTest, SolvesThe16Solution6RLoopInAFewHundredBoxes) {
  const Answer plain = SolveWith("6r-16-solutions", "plain");
  const Answer planned = SolveWith("6r-16-solutions", "auto");
  EXPECT_EQ(planned.report.strategy, "auto");
  EXPECT_EQ(planned.report.eliminated.size(), 2u) << planned.report.strategy_reason;
  EXPECT_EQ(plain.certified.size(), 16u);  // thesis Fig. 4.2
  ExpectSameCertifiedSolutions(plain, planned);
  // Thesis Table 6.1: 338 boxes with t1, t6 eliminated; we measure 266 + 88.
  const std::int64_t boxes =
      planned.report.reduced_summary.processed_boxes + planned.report.summary.processed_boxes;
  EXPECT_LT(boxes, 600);
  EXPECT_LT(boxes, plain.report.summary.processed_boxes / 20);
}

TEST(EliminationPlannerTest, EliminatesTheSphericalWristOfBadEg0) {
  const Answer plain = SolveWith("6r-bad-eg0", "plain");
  const Answer planned = SolveWith("6r-bad-eg0", "auto");
  EXPECT_EQ(plain.certified.size(), 8u);  // thesis Table 4.7
  ExpectSameCertifiedSolutions(plain, planned);
  // Axes 4-6 meet in a point: the three are eliminated together (thesis Eq. 6.14).
  EXPECT_EQ(planned.report.eliminated,
            (std::vector<std::string>{"theta4", "theta5", "theta6"}));
}

TEST(EliminationPlannerTest, KeepsThePlainSystemWhenItIsFastest) {
  // The spherical wrist alone: three unknowns, nothing left to eliminate into.
  const Answer planned = SolveWith("spherical-wrist", "auto");
  EXPECT_TRUE(planned.report.eliminated.empty());
  EXPECT_EQ(planned.certified.size(), 2u);
  EXPECT_EQ(planned.report.planner_formulation_time_s, 0.0);  // nothing to formulate
}

TEST(EliminationPlannerTest, AgreesWithThePlainSearchOnTheRobots) {
  for (const std::string name : {"puma560-ik", "ur5-ik", "stanford-arm-ik"}) {
    SCOPED_TRACE(name);
    ExpectSameCertifiedSolutions(SolveWith(name, "plain"), SolveWith(name, "auto"));
  }
}

// Where the structure leaves no doubt, the favourite runs alone: a triple where no
// other candidate eliminates three (the wrists, UR5's parallel axes). The choices are
// the thesis's (Table 6.2 for bad-eg0).
TEST(EliminationPlannerTest, TheStructureDecidesWithoutARace) {
  struct Case {
    const char* name;
    const char* chosen;
  };
  for (const Case& c : {Case{"6r-bad-eg0", "eliminate theta4, theta5, theta6"},
                        Case{"puma560-ik", "eliminate theta4, theta5, theta6"},
                        Case{"stanford-arm-ik", "eliminate theta4, theta5, theta6"},
                        Case{"ur5-ik", "eliminate theta2, theta3, theta4"}}) {
    SCOPED_TRACE(c.name);
    const Problem m = testing::LoadMechanism(c.name);
    const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
    const EliminationPlan plan = PlanElimination(system, m.solver);
    ASSERT_TRUE(plan.search.summary.complete()) << plan.reason;
    EXPECT_EQ(plan.chosen.description, c.chosen) << plan.reason;
    EXPECT_TRUE(plan.race.empty()) << plan.reason;
    EXPECT_EQ(plan.probe_boxes, plan.search.summary.processed_boxes);
    EXPECT_NE(plan.reason.find("not raced"), std::string::npos) << plan.reason;
    // The triple's reduction and assembly, within the planner's time.
    EXPECT_GT(plan.formulation_time_s, 0.0);
    EXPECT_LT(plan.formulation_time_s, plan.probe_time_s);
  }
}

// Where it does not, the race against the favourite costs a fifth of the search: the
// challengers (the next candidate and the plain system) do at most a fifth of the
// favourite's work (boxes times BoxWork), plus one minimum slice and one box each.
// Before, every candidate raced to the winner's cost (6r-16: 5,582 boxes for a 278-box
// search), and then the challengers had a fifth of its boxes, whatever they cost (6r-16:
// 68 boxes of 7 × 64 and 16 × 16 corner values beside 278 of 4 × 16). The choices are
// the thesis's for 6r-16 (Table 6.1: theta1, theta6), §6.2.1's pairs at once where the
// pairs are alike (Dietmaier, Bennett), the first of two equal triples (Sarrus), and the
// plain system where the triples leave a curve. Pairs are always raced: the best
// separated lost to the pairs at once by 80 boxes to 152,988 on a planted chain with
// joint ranges (planted_roots, range-ends#60, seed 11).
TEST(EliminationPlannerTest, TheRaceCostsAFifthOfTheSearch) {
  struct Case {
    const char* name;
    const char* chosen;
  };
  for (const Case& c : {Case{"6r-16-solutions", "eliminate theta1, theta6"},
                        Case{"dietmaier-6r", "the 6 pairs at once"},
                        Case{"bennett-4r", "the 4 pairs at once"},
                        Case{"sarrus-6r", "eliminate theta1, theta2, theta3"},
                        Case{"bricard-trihedral-6r", "plain system"}}) {
    SCOPED_TRACE(c.name);
    const Problem m = testing::LoadMechanism(c.name);
    const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
    const EliminationPlan plan = PlanElimination(system, m.solver);
    ASSERT_TRUE(plan.search.summary.complete()) << plan.reason;
    EXPECT_EQ(plan.chosen.description.rfind(c.chosen, 0), 0u) << plan.reason;
    ASSERT_GE(plan.race.size(), 2u) << plan.reason;  // the favourite and the plain system at least
    const RaceEntry& favourite = plan.race[0];
    EXPECT_EQ(favourite.boxes, plan.search.summary.processed_boxes);
    std::int64_t boxes = 0;
    double work = 0.0, slack = 0.0;
    for (size_t k = 1; k < plan.race.size(); ++k) {
      const RaceEntry& r = plan.race[k];
      if (r.description == "plain system") {
        EXPECT_EQ(r.box_work, BoxWork(system));
      }
      EXPECT_GT(r.box_work, 256.0);
      boxes += r.boxes;
      work += static_cast<double>(r.boxes) * r.box_work;
      // A minimum slice of its weight (the challengers share 0.2), and a box.
      slack += 64 * 0.2 / static_cast<double>(plan.race.size() - 1) * favourite.box_work + r.box_work;
    }
    EXPECT_EQ(plan.probe_boxes, favourite.boxes + boxes);
    EXPECT_LE(work, 0.2 * static_cast<double>(favourite.boxes) * favourite.box_work + slack) << plan.reason;
  }
}

// On two threads the race chooses as on one, and its two challengers, searching their
// slices at once (one thread each), both run and still keep to their fifth of the work.
// The favourite's slices run on both threads, so the boxes may differ a little from
// one thread's (a parallel slice can overshoot its budget).
TEST(EliminationPlannerTest, TheRaceOnTwoThreadsChoosesAsOnOne) {
  for (const char* name : {"6r-16-solutions", "dietmaier-6r", "bennett-4r"}) {
    SCOPED_TRACE(name);
    const Problem m = testing::LoadMechanism(name);
    const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
    SolverOptions one = m.solver, two = m.solver;
    two.threads = 2;
    const EliminationPlan a = PlanElimination(system, one);
    const EliminationPlan b = PlanElimination(system, two);
    ASSERT_TRUE(b.search.summary.complete()) << b.reason;
    EXPECT_EQ(a.chosen.description, b.chosen.description) << b.reason;
    ASSERT_EQ(a.race.size(), 3u);
    ASSERT_EQ(b.race.size(), 3u);
    double work = 0.0;
    for (size_t k = 1; k < 3; ++k) {
      EXPECT_GT(b.race[k].boxes, 0) << b.race[k].description;  // both challengers ran
      work += static_cast<double>(b.race[k].boxes) * b.race[k].box_work;
    }
    const RaceEntry& favourite = b.race[0];
    EXPECT_LE(work, 0.2 * static_cast<double>(favourite.boxes) * favourite.box_work +
                        2 * (64 * 0.1 * favourite.box_work) + b.race[1].box_work + b.race[2].box_work)
        << b.reason;
    EXPECT_EQ(b.search.solution_boxes.empty(), a.search.solution_boxes.empty());
  }
}

// The race reports progress (the candidate furthest ahead), never backwards, up to 1
// when the winner completes: 6r-16 races six formulations and eliminates theta1, theta6.
TEST(EliminationPlannerTest, TheRaceReportsProgressUpToOne) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  testing::ProgressLog log;
  SolverOptions options = m.solver;
  options.progress = log.Callback();
  const EliminationPlan plan = PlanElimination(system, options);
  ASSERT_TRUE(plan.search.summary.complete());
  ASSERT_TRUE(plan.chosen.reduced.has_value()) << plan.reason;  // a real race, won by a reduction
  EXPECT_EQ(log.Problems(), "");
  EXPECT_TRUE(log.ReportedOnTheWay());
  EXPECT_TRUE(log.ReachedOne());
}

// max_boxes bounds each candidate's search: one that reaches it leaves the race, and when
// every one has, the answer is the favourite's incomplete search (6r-16 needs 278 boxes
// with its favourite, theta1, theta6). A favourite the structure decides for (a wrist's
// triple), stopped there, brings in the challengers, which race on.
TEST(EliminationPlannerTest, EachCandidateStopsAtTheBoxLimit) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  options.max_boxes = 40;
  const EliminationPlan plan = PlanElimination(system, options);
  EXPECT_EQ(plan.search.summary.termination, Termination::kBoxLimit) << plan.reason;
  ASSERT_EQ(plan.race.size(), 3u);
  EXPECT_EQ(plan.chosen.description, plan.race[0].description) << plan.reason;
  EXPECT_EQ(plan.search.summary.processed_boxes, plan.race[0].boxes);
  for (const RaceEntry& r : plan.race) EXPECT_EQ(r.boxes, 40) << r.description;
  EXPECT_FALSE(plan.search.unfinished.empty());

  // PUMA 560's wrist needs 20 boxes and runs alone; at 10 it stops, and the plain system
  // races on to the same limit.
  const Problem puma = testing::LoadMechanism("puma560-ik");
  const EquationSystem arm = BuildDhSystem(puma.chain, puma.formulation);
  SolverOptions few = puma.solver;
  few.max_boxes = 10;
  const EliminationPlan stopped = PlanElimination(arm, few);
  EXPECT_EQ(stopped.search.summary.termination, Termination::kBoxLimit) << stopped.reason;
  ASSERT_EQ(stopped.race.size(), 2u) << stopped.reason;
  EXPECT_EQ(stopped.race[0].description, "eliminate theta4, theta5, theta6");
  EXPECT_EQ(stopped.race[1].description, "plain system");
  for (const RaceEntry& r : stopped.race) EXPECT_EQ(r.boxes, 10) << r.description;
  few.max_boxes = 0;
  EXPECT_TRUE(PlanElimination(arm, few).race.empty());
}

// The trihedral Bricard loop at σ = 1e-5: seven candidates, a race of seconds (3 s at
// 1e-4). A cancel from another thread and a time limit each end it soon, saying why.
TEST(EliminationPlannerTest, TheRaceStopsAtACancelOrTheTimeLimit) {
  const Problem m = testing::LoadMechanism("bricard-trihedral-6r");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  options.sigma = 1e-5;
  {
    SolverOptions cancelled = options;
    cancelled.cancel = CancelToken();
    const CancelToken token = cancelled.cancel;
    EliminationPlan plan;
    double seconds = 0;
    {
      const testing::RunLater cancel(0.2, [token] { token.Cancel(); });
      seconds = testing::SecondsTaken([&] { plan = PlanElimination(system, cancelled); });
    }
    EXPECT_EQ(plan.search.summary.termination, Termination::kCancelled) << plan.reason;
    EXPECT_GE(seconds, 0.2);
    EXPECT_LT(seconds, 5.0);
  }
  SolverOptions limited = options;
  limited.cancel = CancelToken();  // a flag of its own: copies of the options share theirs
  limited.time_limit_s = 0.3;
  EliminationPlan plan;
  const double seconds = testing::SecondsTaken([&] { plan = PlanElimination(system, limited); });
  EXPECT_EQ(plan.search.summary.termination, Termination::kTimeLimit) << plan.reason;
  EXPECT_NE(plan.search.summary.message.find("time_limit_s = 0.3"), std::string::npos)
      << plan.search.summary.message;
  EXPECT_GE(seconds, 0.3);
  EXPECT_LT(seconds, 5.0);
}

}  // namespace
}  // namespace constraint
