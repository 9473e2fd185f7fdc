#include "constraint/search/branch_and_prune.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "constraint/analyze/solution_set.h"
#include "constraint/formulate/dh_closure.h"
#include "test_support.h"

namespace constraint {
namespace {

// A component that does not involve some θ_i in the near chart (f₁ ≡ 0) involves it in the
// far chart (−f₀ t'); the corner tables must span it. (This crashed once.)
TEST(BranchAndPruneTest, EquationsGainAnAngleInTheFarChart) {
  DhChain chain;
  chain.links = {DhLink::Revolute(0, 0, 1), DhLink::Revolute(0, 1, 1), DhLink::Revolute(0, 1, 1)};
  const EquationSystem system = BuildDhSystem(chain);
  bool some_equation_lacks_an_angle = false;
  for (const Equation& e : system.equations()) {
    some_equation_lacks_an_angle |= e.polynomial.variables() != 0b111;
  }
  EXPECT_TRUE(some_equation_lacks_an_angle);
  SolverOptions options;
  options.sigma = 1e-6;
  const SearchResult search = Solve(system, options);
  EXPECT_TRUE(search.summary.complete());
  AnalysisOptions analysis;
  analysis.closure_residual = [&](std::span<const double> q) { return ClosureResidual(chain, q); };
  const SolutionSet set = AnalyzeSolutions(system, search, analysis);
  for (const Solution& s : set.solutions) EXPECT_LT(s.residual, 1e-9);
}

TEST(BranchAndPruneTest, RootBoxesCombineChartPiecesAndRanges) {
  DhChain chain;
  chain.links = {DhLink::Revolute(0, 0.5, 1), DhLink::Revolute(0, 0.5, 1),
                 DhLink::Prismatic(0, 0.5, 1, {-1, 2})};
  chain.links[1].theta_range = Range{0.1, 0.4};  // inside the near chart only
  const EquationSystem system = BuildDhSystem(chain);
  const std::vector<Box> roots = RootBoxes(system);
  ASSERT_EQ(roots.size(), 2u);  // θ1: two charts; θ2: one piece; d3: one range
  for (const Box& b : roots) {
    EXPECT_NEAR(b.lo[1], std::tan(0.05), 4e-15);  // rounded outward
    EXPECT_NEAR(b.hi[1], std::tan(0.2), 4e-15);
    EXPECT_LE(b.lo[1], std::tan(0.05));
    EXPECT_GE(b.hi[1], std::tan(0.2));
    EXPECT_EQ(b.lo[2], -1);
    EXPECT_EQ(b.hi[2], 2);
  }
  EXPECT_NE(roots[0].far_charts & 1, roots[1].far_charts & 1);
}

// Bounds that are finite but whose width is not: the search's volume ratio was inf/inf
// = NaN, so the reduction loop never ended, whatever the box limit.
TEST(BranchAndPruneTest, ARootWhoseWidthIsNotFiniteIsRefused) {
  DhChain chain;  // reaches its target at d1 = 0.3, θ2 = 0
  chain.links = {DhLink::Prismatic(0, 0, 1, {-1e308, 1e308}), DhLink::Revolute(0, 0, 1)};
  Eigen::Matrix4d target = Eigen::Matrix4d::Identity();
  target(0, 3) = 2;
  target(2, 3) = 0.3;
  chain.target = target;
  const EquationSystem system = BuildDhSystem(chain);
  SolverOptions options;
  options.max_boxes = 1;
  try {
    Solve(system, options);
    ADD_FAILURE() << "searched a root box of infinite width";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("d1"), std::string::npos) << e.what();
  }
}

TEST(BranchAndPruneTest, OptionsBoundThreadsAndMemory) {
  SolverOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(&why)) << why;
  EXPECT_GT(options.max_memory_bytes, 0);  // bounded by default
  options.threads = SolverOptions::kMaxThreads;
  EXPECT_TRUE(options.IsValid(&why)) << why;
  options.threads = 65537;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("threads"), std::string::npos) << why;
  EXPECT_NE(why.find("1024"), std::string::npos) << why;
  options.threads = 1;
  options.max_memory_bytes = -1;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("max_memory_bytes"), std::string::npos) << why;
  // Solve reports invalid options instead of handing oneTBB 65537 threads.
  options.max_memory_bytes = 0;
  options.threads = 65537;
  DhChain chain;
  chain.links = {DhLink::Revolute(0, 0.5, 1), DhLink::Revolute(0, 0.5, 1)};
  const SearchResult r = Solve(BuildDhSystem(chain), options);
  EXPECT_EQ(r.summary.termination, Termination::kInvalidOptions);
  EXPECT_NE(r.summary.message.find("threads"), std::string::npos) << r.summary.message;
}

TEST(BranchAndPruneTest, OptionsBoundTheTimeLimit) {
  SolverOptions options;
  std::string why;
  EXPECT_EQ(options.time_limit_s, 0.0);  // no limit by default
  for (const double bad : {-1.0, std::nan(""), HUGE_VAL}) {
    options.time_limit_s = bad;
    EXPECT_FALSE(options.IsValid(&why)) << bad;
    EXPECT_NE(why.find("time_limit_s"), std::string::npos) << why;
  }
  options.time_limit_s = 1e300;  // far away, but a time
  EXPECT_TRUE(options.IsValid(&why)) << why;
}

// The Bennett motion set at σ = 1e-6: millions of boxes (the plain search at 1e-5 took
// 12 s), so any limit below a second stops it.
struct LongSearch {
  LongSearch() : m(testing::LoadMechanism("bennett-4r-exact")), system(BuildDhSystem(m.chain, m.formulation)) {
    options = m.solver;
    options.sigma = 1e-6;
  }
  Problem m;
  EquationSystem system;
  SolverOptions options;
};

TEST(BranchAndPruneTest, ATimeLimitStopsTheSearchAndSaysSo) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    LongSearch search;
    search.options.threads = threads;
    search.options.time_limit_s = 0.2;
    SearchResult r;
    const double seconds = testing::SecondsTaken([&] { r = Solve(search.system, search.options); });
    EXPECT_EQ(r.summary.termination, Termination::kTimeLimit);
    EXPECT_FALSE(r.summary.complete());
    EXPECT_NE(r.summary.message.find("time_limit_s = 0.2"), std::string::npos) << r.summary.message;
    EXPECT_NE(r.summary.FullReport().find("stopped at the time limit (incomplete)"), std::string::npos);
    EXPECT_GE(r.summary.time_s, 0.2);  // not before the limit
    EXPECT_LT(seconds, 5.0);           // but soon after it
    EXPECT_FALSE(r.unfinished.empty());
    EXPECT_GT(r.summary.processed_boxes, 0);
    EXPECT_LT(r.summary.resolved_share, 1.0);
  }
}

TEST(BranchAndPruneTest, ACancelFromAnotherThreadStopsTheSearchPromptly) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    LongSearch search;
    search.options.threads = threads;
    const CancelToken token = search.options.cancel;  // shares the search's flag
    SearchResult r;
    double seconds = 0;
    {
      const testing::RunLater cancel(0.2, [token] { token.Cancel(); });
      seconds = testing::SecondsTaken([&] { r = Solve(search.system, search.options); });
    }
    EXPECT_EQ(r.summary.termination, Termination::kCancelled);
    EXPECT_NE(r.summary.message.find("cancelled"), std::string::npos) << r.summary.message;
    EXPECT_GE(seconds, 0.2);  // it ran until the cancel
    EXPECT_LT(seconds, 5.0);  // and stopped soon after
    EXPECT_FALSE(r.unfinished.empty());
    // The search only reads the flag: still raised, it stops the next one at once.
    EXPECT_TRUE(token.cancelled());
    const SearchResult again = SolveFrom(search.system, r.unfinished, search.options);
    EXPECT_EQ(again.summary.termination, Termination::kCancelled);
    EXPECT_EQ(again.summary.processed_boxes, 0);
    EXPECT_EQ(again.unfinished.size(), r.unfinished.size());
  }
}

TEST(BranchAndPruneTest, ACancelBeforeTheSearchStopsItAtTheFirstBox) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  const CancelToken copy = options.cancel;
  copy.Cancel();
  const SearchResult r = Solve(system, options);
  EXPECT_EQ(r.summary.termination, Termination::kCancelled);
  EXPECT_EQ(r.summary.processed_boxes, 0);
  EXPECT_EQ(r.unfinished.size(), RootBoxes(system).size());
  EXPECT_TRUE(r.solution_boxes.empty());
  // Lowered, the flag stops nothing: the search completes with its 16 solutions' boxes.
  EXPECT_TRUE(options.cancel.Clear());
  EXPECT_FALSE(copy.cancelled());
  EXPECT_FALSE(options.cancel.Clear());
  const SearchResult whole = Solve(system, options);
  EXPECT_TRUE(whole.summary.complete());
  EXPECT_FALSE(whole.solution_boxes.empty());
}

// Progress on one thread and on two: every share in [0, 1], none below the one before
// (with two workers too, whichever reports), some on the way, then 1.
// A search stopped every few boxes and resumed (ResumeSearch) is the search that ran
// alone: the same boxes processed in all, the same solution boxes bit for bit. SolveFrom
// on the unfinished boxes computes their corner tables afresh, which only the first
// slice's roots had, so its counts may differ.
TEST(BranchAndPruneTest, AResumedSearchIsTheSearchThatRanAlone) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  options.threads = 1;
  const SearchResult alone = Solve(system, options);
  ASSERT_TRUE(alone.summary.complete());
  for (const std::int64_t slice : {1, 37, 500}) {
    SCOPED_TRACE(slice);
    SolverOptions sliced = options;
    sliced.max_boxes = slice;
    SearchResult r = Solve(system, sliced);
    std::int64_t processed = r.summary.processed_boxes;
    std::vector<SolutionBox> boxes = r.solution_boxes;
    int resumes = 0;
    while (r.summary.termination == Termination::kBoxLimit) {
      ASSERT_FALSE(r.unfinished.empty());
      ASSERT_NE(r.continuation, nullptr);
      r = ResumeSearch(system, r, sliced);
      processed += r.summary.processed_boxes;
      boxes.insert(boxes.end(), r.solution_boxes.begin(), r.solution_boxes.end());
      ASSERT_LT(++resumes, 100000);
    }
    ASSERT_TRUE(r.summary.complete());
    EXPECT_TRUE(r.unfinished.empty());
    EXPECT_EQ(r.continuation, nullptr);
    EXPECT_GT(resumes, 0);
    EXPECT_EQ(processed, alone.summary.processed_boxes);
    ASSERT_EQ(boxes.size(), alone.solution_boxes.size());
    auto before = [](const SolutionBox& a, const SolutionBox& b) {
      return std::tie(a.box.far_charts, a.box.lo, a.box.hi) < std::tie(b.box.far_charts, b.box.lo, b.box.hi);
    };
    std::vector<SolutionBox> expected = alone.solution_boxes;
    std::sort(boxes.begin(), boxes.end(), before);
    std::sort(expected.begin(), expected.end(), before);
    for (size_t k = 0; k < boxes.size(); ++k) {
      EXPECT_EQ(boxes[k].box.lo, expected[k].box.lo);
      EXPECT_EQ(boxes[k].box.hi, expected[k].box.hi);
      EXPECT_EQ(boxes[k].verified, expected[k].verified);
    }
  }
}

// Resumed with another system object (even an equal one), the continuation's tables
// are not trusted: SolveFrom on the unfinished boxes.
TEST(BranchAndPruneTest, AContinuationServesOnlyItsOwnSystem) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  const EquationSystem copy = system;
  SolverOptions options = m.solver;
  options.threads = 1;
  options.max_boxes = 50;
  const SearchResult stopped = Solve(system, options);
  ASSERT_EQ(stopped.summary.termination, Termination::kBoxLimit);
  options.max_boxes = 0;
  const SearchResult resumed = ResumeSearch(copy, stopped, options);
  const SearchResult fresh = SolveFrom(copy, stopped.unfinished, options);
  EXPECT_EQ(resumed.summary.processed_boxes, fresh.summary.processed_boxes);
  EXPECT_EQ(resumed.solution_boxes.size(), fresh.solution_boxes.size());
  EXPECT_TRUE(resumed.summary.complete());
}

TEST(BranchAndPruneTest, ProgressNeverDecreasesAndEndsAtOne) {
  const Problem m = testing::LoadMechanism("bricard-trihedral-6r");  // ~26000 boxes
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    testing::ProgressLog log;
    SolverOptions options = m.solver;
    options.threads = threads;
    options.progress = log.Callback();
    const SearchResult r = Solve(system, options);
    ASSERT_TRUE(r.summary.complete());
    EXPECT_EQ(log.Problems(), "");
    EXPECT_TRUE(log.ReportedOnTheWay());
    EXPECT_TRUE(log.ReachedOne());
  }
  // A search stopped short does not claim to be done.
  testing::ProgressLog log;
  SolverOptions options = m.solver;
  options.max_boxes = 9000;
  options.progress = log.Callback();
  ASSERT_EQ(Solve(system, options).summary.termination, Termination::kBoxLimit);
  EXPECT_EQ(log.Problems(), "");
  EXPECT_FALSE(log.shares().empty());
  EXPECT_LT(log.shares().back(), 1.0);
}

}  // namespace
}  // namespace constraint
