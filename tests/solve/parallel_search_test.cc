#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "constraint/formulate/dh_closure.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/search/corner_tables.h"
#include "test_support.h"

namespace constraint {
namespace {

// The set of boxes a branch-and-prune search processes does not depend on the order:
// two threads must reproduce the single-threaded statistics and boxes exactly.
class ParallelSearchTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ParallelSearchTest, TwoThreadsGiveTheSequentialResult) {
  const Problem m = testing::LoadMechanism(GetParam());
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  const SearchResult one = Solve(system, options);
  options.threads = 2;
  const SearchResult two = Solve(system, options);
  if (!two.summary.message.empty()) GTEST_SKIP() << two.summary.message;  // built without TBB
  EXPECT_EQ(one.summary.processed_boxes, two.summary.processed_boxes);
  EXPECT_EQ(one.summary.box_reductions, two.summary.box_reductions);
  EXPECT_EQ(one.summary.bisections, two.summary.bisections);
  EXPECT_EQ(one.summary.empty_boxes, two.summary.empty_boxes);
  EXPECT_EQ(one.summary.solution_boxes, two.summary.solution_boxes);
  EXPECT_EQ(one.summary.verified_boxes, two.summary.verified_boxes);
  ASSERT_EQ(one.solution_boxes.size(), two.solution_boxes.size());
  for (size_t i = 0; i < one.solution_boxes.size(); ++i) {
    EXPECT_EQ(one.solution_boxes[i].box.lo, two.solution_boxes[i].box.lo);
    EXPECT_EQ(one.solution_boxes[i].box.hi, two.solution_boxes[i].box.hi);
    EXPECT_EQ(one.solution_boxes[i].verified, two.solution_boxes[i].verified);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ParallelSearchTest,
                         ::testing::Values("6r-16-solutions", "spherical-wrist", "bennett-4r-exact",
                                           "bricard-trihedral-6r"));

TEST(ParallelSearchTest, BoxLimitStopsEveryThread) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  options.threads = 2;
  options.max_boxes = 500;
  const SearchResult r = Solve(system, options);
  EXPECT_EQ(r.summary.termination, Termination::kBoxLimit);
  EXPECT_LE(r.summary.processed_boxes, 500);
}

// The memory limit ends the search like the box limit, on every thread, with the
// reason in the summary; the boxes it kept stay within it, and searching the
// unfinished boxes goes on from there.
TEST(ParallelSearchTest, MemoryLimitStopsTheSearchWithItsReason) {
  const Problem m = testing::LoadMechanism("bennett-4r-exact");  // a motion set
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  options.max_memory_bytes = 0;
  const SearchResult whole = Solve(system, options);
  ASSERT_TRUE(whole.summary.complete());
  const std::int64_t all = SolutionBoxesBytes(whole.solution_boxes.size(), system.num_variables());
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    options.threads = threads;
    // Room for the search lists (64 blocks each) and half the solution boxes.
    const std::int64_t stacks =
        threads * 64 * CornerTableLayout(system).block_size() * static_cast<std::int64_t>(sizeof(double));
    options.max_memory_bytes = stacks + all / 2;
    const SearchResult r = Solve(system, options);
    EXPECT_EQ(r.summary.termination, Termination::kMemoryLimit);
    EXPECT_FALSE(r.summary.complete());
    EXPECT_NE(r.summary.message.find("max_memory_bytes"), std::string::npos) << r.summary.message;
    EXPECT_NE(r.summary.FullReport().find("memory limit"), std::string::npos);
    EXPECT_FALSE(r.unfinished.empty());
    EXPECT_LT(r.solution_boxes.size(), whole.solution_boxes.size());
    EXPECT_LE(SolutionBoxesBytes(r.solution_boxes.size(), system.num_variables()),
              options.max_memory_bytes);
    EXPECT_LT(r.summary.resolved_share, 1.0);
    // The rest, without the limit, completes the search: together every box is found.
    SolverOptions rest = options;
    rest.max_memory_bytes = 0;
    const SearchResult more = SolveFrom(system, r.unfinished, rest);
    EXPECT_TRUE(more.summary.complete());
    EXPECT_NEAR(static_cast<double>(r.solution_boxes.size() + more.solution_boxes.size()),
                static_cast<double>(whole.solution_boxes.size()),
                0.1 * static_cast<double>(whole.solution_boxes.size()));
  }
  // A limit below one box block stops before the first box.
  options.threads = 1;
  options.max_memory_bytes = 1;
  const SearchResult none = Solve(system, options);
  EXPECT_EQ(none.summary.termination, Termination::kMemoryLimit);
  EXPECT_EQ(none.summary.processed_boxes, 0);
  EXPECT_EQ(none.unfinished.size(), RootBoxes(system).size());
}

// A search stopped by its box limit hands back the boxes it had not finished; searching
// them continues it. Every root of the uninterrupted search (its verified points) must
// lie in a solution box of the pieces, on one thread and on two.
TEST(ParallelSearchTest, ResumingFromTheUnfinishedBoxesFindsEveryRoot) {
  const Problem m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  const SearchResult whole = Solve(system, m.solver);
  ASSERT_TRUE(whole.summary.complete());
  for (const int threads : {1, 2}) {
    SolverOptions options = m.solver;
    options.threads = threads;
    options.max_boxes = 2000;
    std::vector<Box> pending = RootBoxes(system);
    std::vector<SolutionBox> found;
    std::int64_t processed = 0;
    int pieces = 0;
    while (!pending.empty()) {
      ASSERT_LT(++pieces, 100) << "threads " << threads;
      const SearchResult part = SolveFrom(system, pending, options);
      processed += part.summary.processed_boxes;
      EXPECT_EQ(part.summary.complete(), part.unfinished.empty());
      for (const SolutionBox& b : part.solution_boxes) found.push_back(b);
      pending = part.unfinished;
    }
    EXPECT_GT(pieces, 5) << "the limit must have stopped the search several times";
    // Fresh corner tables at the resumed boxes may prune a little differently.
    EXPECT_NEAR(static_cast<double>(processed), static_cast<double>(whole.summary.processed_boxes),
                0.1 * static_cast<double>(whole.summary.processed_boxes));
    int roots = 0;
    for (const SolutionBox& w : whole.solution_boxes) {
      if (!w.verified) continue;
      ++roots;
      const bool covered = std::any_of(found.begin(), found.end(), [&](const SolutionBox& b) {
        return b.box.far_charts == w.box.far_charts && b.box.Contains(w.refined_point, 1e-12);
      });
      EXPECT_TRUE(covered) << "threads " << threads;
    }
    EXPECT_EQ(roots, 16);
  }
}

}  // namespace
}  // namespace constraint
