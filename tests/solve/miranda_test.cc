#include "constraint/search/miranda.h"

#include <vector>

#include <gtest/gtest.h>

namespace constraint {
namespace {

constexpr FaceSigns N = FaceSigns::kNone, I = FaceSigns::kIncreasing, D = FaceSigns::kDecreasing;

TEST(MirandaTest, NeedsADistinctEquationPerVariable) {
  // Equation 0 changes sign across both variables, equation 1 across none.
  EXPECT_FALSE(HasMirandaPairing(2, 2, std::vector<FaceSigns>{I, D, N, N}));
  // A permuted pairing: f0 ↔ x1, f1 ↔ x0.
  EXPECT_TRUE(HasMirandaPairing(2, 2, std::vector<FaceSigns>{N, I, D, N}));
  // The pairing needs the matching: f0 could take x0 or x1, f1 only x0.
  EXPECT_TRUE(HasMirandaPairing(2, 2, std::vector<FaceSigns>{I, I, D, N}));
  EXPECT_FALSE(HasMirandaPairing(1, 2, std::vector<FaceSigns>{I, I}));
}

}  // namespace
}  // namespace constraint
