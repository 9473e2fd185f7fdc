#include <gtest/gtest.h>

#include "constraint/formulate/dh_closure.h"
#include "constraint/solve/branch_and_prune.h"
#include "test_support.h"

namespace constraint {
namespace {

// The set of boxes a branch-and-prune search processes does not depend on the order:
// two threads must reproduce the single-threaded statistics and boxes exactly.
class ParallelSearchTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ParallelSearchTest, TwoThreadsGiveTheSequentialResult) {
  const MechanismFile m = testing::LoadMechanism(GetParam());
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
  const MechanismFile m = testing::LoadMechanism("6r-16-solutions");
  const EquationSystem system = BuildDhSystem(m.chain, m.formulation);
  SolverOptions options = m.solver;
  options.threads = 2;
  options.max_boxes = 500;
  const SearchResult r = Solve(system, options);
  EXPECT_EQ(r.summary.termination, Termination::kBoxLimit);
  EXPECT_LE(r.summary.processed_boxes, 500);
}

}  // namespace
}  // namespace constraint
