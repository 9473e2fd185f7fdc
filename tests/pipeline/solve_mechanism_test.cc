// The pipeline's time limit, cancel and progress over all its searches: the planner's
// race, both phases of an elimination, and the plain search.
#include "constraint/pipeline/solve_mechanism.h"

#include <string>

#include <gtest/gtest.h>

#include "test_support.h"

namespace constraint {
namespace {

// Progress over the whole solve, for each way of choosing the formulation: the planner
// (6r-16 races six and eliminates theta1, theta6), the same elimination by hand, and
// the plain system.
TEST(SolveMechanismTest, ProgressNeverDecreasesAndReachesOne) {
  for (const std::string how : {"auto", "eliminate", "plain"}) {
    SCOPED_TRACE(how);
    Problem m = testing::LoadMechanism("6r-16-solutions");
    if (how == "eliminate") m.eliminate = {"theta1", "theta6"};
    if (how == "plain") m.strategy = "plain";
    testing::ProgressLog log;
    SolverOptions options = m.solver;
    options.progress = log.Callback();
    const StatusOr<SolveReport> report = SolveMechanism(m, options);
    ASSERT_TRUE(report.ok()) << report.status().message();
    ASSERT_TRUE(report->summary.complete());
    EXPECT_EQ(report->solutions.solutions.size(), 16u);  // thesis Fig. 4.2
    EXPECT_EQ(log.Problems(), "");
    EXPECT_TRUE(log.ReportedOnTheWay());
    EXPECT_TRUE(log.ReachedOne());
  }
}

// The trihedral Bricard loop at σ = 1e-5: the race alone would take many seconds.
Problem LongSolve(const std::string& strategy) {
  Problem m = testing::LoadMechanism("bricard-trihedral-6r");
  m.solver.sigma = 1e-5;
  m.strategy = strategy;
  return m;
}

TEST(SolveMechanismTest, ACancelFromAnotherThreadEndsTheSolvePromptly) {
  for (const std::string strategy : {"auto", "plain"}) {
    SCOPED_TRACE(strategy);
    const Problem m = LongSolve(strategy);
    const CancelToken token = m.solver.cancel;
    StatusOr<SolveReport> report = Status::Internal("not run");
    double seconds = 0;
    {
      const testing::RunLater cancel(0.2, [token] { token.Cancel(); });
      seconds = testing::SecondsTaken([&] { report = SolveMechanism(m, m.solver); });
    }
    ASSERT_FALSE(report.ok());
    EXPECT_EQ(report.status().code(), StatusCode::kCancelled) << report.status().message();
    EXPECT_NE(report.status().message().find("bricard-trihedral-6r.json"), std::string::npos)
        << report.status().message();
    EXPECT_GE(seconds, 0.2);
    EXPECT_LT(seconds, 5.0);
    EXPECT_TRUE(token.cancelled());  // left raised: lowering it is the caller's
  }
}

TEST(SolveMechanismTest, ACancelBeforeTheCallReturnsAtOnce) {
  const Problem m = LongSolve("auto");
  m.solver.cancel.Cancel();
  StatusOr<SolveReport> report = Status::Internal("not run");
  const double seconds = testing::SecondsTaken([&] { report = SolveMechanism(m, m.solver); });
  EXPECT_EQ(report.status().code(), StatusCode::kCancelled);
  EXPECT_LT(seconds, 2.0);
}

// The limit covers the race and what follows; the report is incomplete and names it.
TEST(SolveMechanismTest, ATimeLimitEndsTheSearchesAndTheReportSaysSo) {
  for (const std::string strategy : {"auto", "plain"}) {
    SCOPED_TRACE(strategy);
    const Problem m = LongSolve(strategy);
    SolverOptions options = m.solver;
    options.time_limit_s = 0.3;
    StatusOr<SolveReport> report = Status::Internal("not run");
    const double seconds = testing::SecondsTaken([&] { report = SolveMechanism(m, options); });
    ASSERT_TRUE(report.ok()) << report.status().message();
    EXPECT_EQ(report->summary.termination, Termination::kTimeLimit);
    EXPECT_NE(report->summary.message.find("time_limit_s = 0.3"), std::string::npos)
        << report->summary.message;
    EXPECT_NE(report->summary.BriefReport().find("stopped at the time limit"), std::string::npos);
    EXPECT_GE(seconds, 0.3);
    EXPECT_LT(seconds, 5.0);
  }
}

}  // namespace
}  // namespace constraint
