// Planted-root property test: chains posed at known joint values (tests/cases/planted_roots.h,
// whose 4×4 DH products are independent of the library's forward kinematics) must have
// their planted root among the solutions, certified where a proof is possible, or, for a
// singular root, inside a solution box; no certified solution may fail to close the loop.
// bench/planted_roots runs the same generators on thousands of cases.
//
// 306 cases in all, and two that the bench found. Before the rigor fixes two families failed: shifted ranges with
// |k| ≥ 4 (no search boxes past about ±23.5 rad) and lengths scaled by 1e4 or 1e5 (the
// search ran into the box limit); both pass now, with the same checks.
#include <string>

#include <gtest/gtest.h>

#include "cases/planted_roots.h"

namespace constraint::planted {
namespace {

constexpr std::uint64_t kSeed = 20240601;

// Runs `count` cases of the family and expects every one to pass; a failure prints the
// case's mechanism file, to be pasted into a file and run with `constraint solve`.
void CheckFamily(const std::string& name, int count) {
  const Family* family = nullptr;
  for (const Family& f : Families()) {
    if (f.name == name) family = &f;
  }
  ASSERT_NE(family, nullptr) << name;
  int failed = 0;
  double seconds = 0;
  for (int index = 0; index < count; ++index) {
    const PlantedCase c = MakeCase(*family, kSeed, index);
    const CaseResult r = CheckPlantedCase(c);
    seconds += r.seconds;
    failed += !r.passed;
    EXPECT_TRUE(r.passed) << c.label << ": " << r.reason << (c.note.empty() ? "" : " (" + c.note + ")")
                          << "\n" << MechanismJson(c, kDefaultMaxBoxes);
  }
  ::testing::Test::RecordProperty("cases", count);
  ::testing::Test::RecordProperty("failed", failed);
  ::testing::Test::RecordProperty("solve_s", std::to_string(seconds));
}

TEST(PlantedRootsTest, General6R) { CheckFamily("general-6r", 20); }

TEST(PlantedRootsTest, TwistsOfZeroAndHalfPiWithZeroOffsets) { CheckFamily("twists-6r", 30); }

TEST(PlantedRootsTest, RootsAtZeroHalfPiAndPi) { CheckFamily("special-angles", 20); }

TEST(PlantedRootsTest, RootsOnRangeEnds) { CheckFamily("range-ends", 30); }

TEST(PlantedRootsTest, RangesShiftedByWholeTurns) { CheckFamily("shifted-ranges", 30); }

TEST(PlantedRootsTest, LengthsScaledByPowersOfTen) { CheckFamily("scaled-lengths", 26); }

TEST(PlantedRootsTest, PrismaticAndCylindricalJoints) { CheckFamily("prismatic-cylindrical", 30); }

TEST(PlantedRootsTest, NearSingularRootsLieInABox) { CheckFamily("near-singular", 40); }

TEST(PlantedRootsTest, SmallPlanarAndSpatialChains) { CheckFamily("small-chains", 80); }

// Cases that bench/planted_roots runs found, each of which failed once:
// - twists-6r#912 (--cases 9000 --seed 7): the structure's choice, theta1, theta6, has a
//   reduced system with a curve, whose boxes filled the box limit in phase 1, while the
//   other candidates complete in a few thousand. The race now goes on without a
//   candidate that reaches the limit.
// - near-singular#67 (the default run, seed 1): a wrist at theta5 = -0.001, where
//   phase 2 needs phase 1's seeds narrowed by Krawczyk's operator. Skipping seeds
//   already below sigma/8 stopped it at the box limit.
TEST(PlantedRootsTest, CasesTheBenchFound) {
  struct Found {
    const char* family;
    std::uint64_t seed;
    int index;
  };
  for (const Found& f : {Found{"twists-6r", 7, 912}, Found{"near-singular", 1, 67}}) {
    const Family* family = nullptr;
    for (const Family& candidate : Families()) {
      if (std::string(candidate.name) == f.family) family = &candidate;
    }
    ASSERT_NE(family, nullptr) << f.family;
    const PlantedCase c = MakeCase(*family, f.seed, f.index);
    const CaseResult r = CheckPlantedCase(c);
    EXPECT_TRUE(r.passed) << c.label << ": " << r.reason << "\n" << MechanismJson(c, kDefaultMaxBoxes);
    EXPECT_EQ(r.certified, r.solutions) << c.label;
  }
}

}  // namespace
}  // namespace constraint::planted
