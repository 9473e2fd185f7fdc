// Tests of `constraint plot` (and `solve --plot`) as a user runs them: the image file
// (format, size), and the one-line refusals of bad input.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_runner.h"
#include "test_support.h"

namespace constraint {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::CliRun;
using testing::ExpectOneLineError;
using testing::Quote;
using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;

std::string Bennett() { return testing::DataPath("mechanisms/bennett-4r-exact.json"); }

// Width and height from a PNG's IHDR chunk (bytes 16..23, big-endian), after checking
// the signature; {-1, -1} if `bytes` is not a PNG.
std::pair<int64_t, int64_t> PngSize(const std::string& bytes) {
  const std::string signature = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 24 || bytes.compare(0, 8, signature) != 0 || bytes.compare(12, 4, "IHDR") != 0) {
    return {-1, -1};
  }
  auto be32 = [&bytes](size_t at) {
    int64_t v = 0;
    for (size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

// One solve of the Bennett linkage (a one-dimensional motion set) for the whole suite.
class PlotTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<ScratchDir>();
    result_ = dir_->Path("bennett.json");
    const CliRun run = RunCli("solve " + Quote(Bennett()) + " -q --json " + Quote(result_));
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(result_)) << "the suite's solve failed";
  }

  // Whether plotting reported that this build has no PLplot.
  static bool Unavailable(const CliRun& run) {
    return run.err.find("not available") != std::string::npos;
  }

  static std::unique_ptr<ScratchDir> dir_;
  static std::string result_;
};

std::unique_ptr<ScratchDir> PlotTest::dir_;
std::string PlotTest::result_;

TEST_F(PlotTest, WritesAPngOfTheRequestedSize) {
  ScratchDir out_dir;
  const std::string out = out_dir.Path("bennett.png");
  const CliRun run = RunCli("plot " + Quote(result_) + " -o " + Quote(out) + " --size 640x480");
  if (Unavailable(run)) GTEST_SKIP() << run.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, ::testing::IsEmpty());
  ASSERT_TRUE(std::filesystem::exists(out));
  const std::string bytes = ReadText(out);
  ASSERT_FALSE(bytes.empty());
  EXPECT_EQ(PngSize(bytes), std::make_pair(int64_t{640}, int64_t{480}));
}

TEST_F(PlotTest, DefaultsToTheResultNameWithPngAnd1200x900) {
  ScratchDir work;
  const std::string result = work.Path("motion.json");
  std::filesystem::copy_file(result_, result);
  const CliRun run = RunCli("plot " + Quote(result));
  if (Unavailable(run)) GTEST_SKIP() << run.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("theta1"));
  EXPECT_EQ(PngSize(ReadText(work.Path("motion.png"))), std::make_pair(int64_t{1200}, int64_t{900}));
}

TEST_F(PlotTest, WritesAnSvgForTheSvgExtension) {
  ScratchDir out_dir;
  const std::string out = out_dir.Path("bennett.SVG");
  const CliRun run = RunCli("plot " + Quote(result_) + " --out " + Quote(out) + " --input theta2");
  if (Unavailable(run)) GTEST_SKIP() << run.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("theta2"));
  const std::string text = ReadText(out);
  EXPECT_THAT(text, StartsWith("<?xml"));
  EXPECT_THAT(text, HasSubstr("<svg"));
  EXPECT_THAT(text, HasSubstr("</svg>"));
}

TEST_F(PlotTest, SolveWritesThePlotToo) {
  ScratchDir out_dir;
  const std::string out = out_dir.Path("solve.png");
  const CliRun run = RunCli("solve " + Quote(Bennett()) + " -q --plot " + Quote(out));
  if (Unavailable(run)) GTEST_SKIP() << run.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(PngSize(ReadText(out)), std::make_pair(int64_t{1200}, int64_t{900}));
}

TEST_F(PlotTest, NoSolutionToPlotWarnsUnlessQuiet) {
  // Two unit links cannot reach a point 10 away: nothing to draw, and a warning.
  ScratchDir work;
  const std::string file = work.Write("unreachable.json", R"({
    "format": "constraint-mechanism/1",
    "dh_chain": {
      "links": [{"joint": "R", "d": 0, "alpha": 0, "a": 1},
                {"joint": "R", "d": 0, "alpha": 0, "a": 1}],
      "target": [[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    }})");
  const std::string out = work.Path("none.png");
  const CliRun loud = RunCli("solve " + Quote(file) + " --sigma 1e-3 --plot " + Quote(out));
  if (Unavailable(loud)) GTEST_SKIP() << loud.err;
  ASSERT_EQ(loud.exit_code, 0) << loud.err;
  EXPECT_THAT(loud.err, HasSubstr("no solution to plot"));
  const CliRun quiet = RunCli("solve " + Quote(file) + " --sigma 1e-3 -q --plot " + Quote(out));
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_THAT(quiet.err, ::testing::IsEmpty());
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(PlotTest, PlotsAHandWrittenResultWithoutComponentsAndWithLengths) {
  // No "component" fields (every box is component 0), a length variable, an angle
  // interval running past π, an isolated solution, no "dimension".
  ScratchDir work;
  const std::string result = work.Write("hand.json", R"({
    "variables": ["theta1", "d2"],
    "boxes": [{"lo": [3.1, 0.5], "hi": [3.2, 0.6], "certified": false, "verified": true},
              {"lo": [-1.0, 1.5], "hi": [-0.9, 1.6], "certified": false, "verified": false}],
    "solutions": [{"joints": {"theta1": 0.25, "d2": 1.0}, "certified": true}]})");
  const std::string out = work.Path("hand.png");
  const CliRun run = RunCli("plot " + Quote(result) + " --size 300x200");
  if (Unavailable(run)) GTEST_SKIP() << run.err;
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(PngSize(ReadText(out)), std::make_pair(int64_t{300}, int64_t{200}));
}

TEST_F(PlotTest, RefusesBadInputWithOneLineNamingTheFileOrField) {
  ScratchDir work;
  const std::string out = work.Path("out.png");
  const std::string to = " -o " + Quote(out);
  const std::string malformed = work.Write("malformed.json", "{\"variables\": [");
  const std::string nothing =
      work.Write("nothing.json", R"({"variables": ["theta1"], "boxes": [], "solutions": []})");
  const std::string short_box = work.Write(
      "short.json", R"({"variables": ["theta1", "theta2"], "boxes": [{"lo": [0], "hi": [0, 1]}]})");
  const std::string missing = work.Path("no-such-result.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plot " + Quote(missing) + to, missing},
      {"plot " + Quote(work.path().string()) + to, work.path().string()},
      {"plot " + Quote(malformed) + to, malformed},
      {"plot " + Quote(nothing) + to, nothing},
      {"plot " + Quote(short_box) + to, "boxes[0].lo"},
      {"plot " + Quote(result_) + to + " --input theta9", "theta9"},
      {"plot " + Quote(result_) + to + " --size 1200", "--size"},
      {"plot " + Quote(result_) + to + " --size 0x900", "--size"},
      {"plot " + Quote(result_) + to + " --size 1200x900x3", "--size"},
      {"plot " + Quote(result_) + to + " --size axb", "--size"},
      {"plot " + Quote(result_) + " -o /nonexistent-dir/p.png", "/nonexistent-dir/p.png"},
      {"plot " + Quote(result_) + " -o " + Quote(work.Path("p.pdf")), "p.pdf"},
      {"plot " + Quote(result_) + " -o " + Quote(work.Path("p")), "p"},
      {"plot " + Quote(result_) + to + " --no-such-option", "no-such-option"},
      {"solve " + Quote(Bennett()) + " -q --plot " + Quote(work.Path("p.pdf")), "p.pdf"},
  };
  for (const auto& [args, what] : cases) {
    SCOPED_TRACE(args);
    ExpectOneLineError(RunCli(args), what);
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

TEST(PlotHelpTest, DescribesThePlotCommandAndItsOptions) {
  for (const std::string args : {"--help", "plot --help"}) {
    const CliRun run = RunCli(args);
    EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
    for (const char* word : {"plot", "result", "--input", "--out", "-o", "--size", ".png", ".svg"}) {
      EXPECT_THAT(run.out, HasSubstr(word)) << args;
    }
  }
}

}  // namespace
}  // namespace constraint
