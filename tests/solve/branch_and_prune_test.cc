#include "constraint/search/branch_and_prune.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "constraint/analyze/solution_set.h"
#include "constraint/formulate/dh_closure.h"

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

}  // namespace
}  // namespace constraint
