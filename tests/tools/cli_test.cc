// Tests of the `constraint` program as a user runs it: exit status, what goes to stdout
// and stderr, and the result file (README, "Command line" and "Result files").
#include <cmath>
#include <filesystem>
#include <numbers>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gmock/gmock.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "constraint/io/mechanism_file.h"
#include "constraint/model/dh_chain.h"
#include "cli_runner.h"
#include "test_support.h"

namespace constraint {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using nlohmann::json;
using testing::CliRun;
using testing::ExpectOneLineError;
using testing::Lines;
using testing::Quote;
using testing::ReadText;
using testing::RunCli;

const std::string kData = CONSTRAINT_DATA_DIR;

std::string SixR() { return kData + "/mechanisms/6r-16-solutions.json"; }

const char* const kOptions[] = {"--sigma", "--rho",  "--threads", "--max-boxes", "--max-memory", "--time-limit",
                                "--redundant", "--no-redundant", "--verify-along", "--pruner", "--filter", "--json", "--plot", "-q", "--quiet",
                                "--cyclic", "--redundant-loops", "--eliminate", "--skip-unsupported", "--free-motions",
                                "--joints"};

TEST(CliTest, HelpMentionsEveryOption) {
  for (const std::string args : {"--help", "solve --help"}) {
    const CliRun run = RunCli(args);
    EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
    EXPECT_THAT(run.out, HasSubstr("solve")) << args;
    EXPECT_THAT(run.out, HasSubstr("file")) << args;
    for (const char* option : kOptions) EXPECT_THAT(run.out, HasSubstr(option)) << args;
  }
}

TEST(CliTest, NoArgumentsIsAnError) {
  const CliRun run = RunCli("");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_EQ(Lines(run.err).size(), 1u) << run.err;
}

TEST(CliTest, SolvesSixRWithSixteenCertifiedSolutions) {
  testing::ScratchDir dir;
  const std::string out = dir.Path("result.json");
  const CliRun run = RunCli("solve " + Quote(SixR()) + " --json " + Quote(out));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("16 solutions (16 certified)"));
  for (const std::string& line : Lines(run.err)) EXPECT_THAT(line, HasSubstr("warning"));

  const json result = json::parse(ReadText(out));
  const std::vector<std::string> names = {"theta1", "theta2", "theta3",
                                          "theta4", "theta5", "theta6"};
  EXPECT_EQ(result.at("variables").get<std::vector<std::string>>(), names);
  EXPECT_EQ(result.at("dimension"), 0);
  ASSERT_TRUE(result.at("boxes").is_array());
  EXPECT_FALSE(result.at("boxes").empty());
  for (const json& box : result.at("boxes")) {
    EXPECT_EQ(box.at("lo").size(), 6u);
    EXPECT_EQ(box.at("hi").size(), 6u);
    EXPECT_TRUE(box.at("certified").is_boolean());
  }

  // Check every solution independently: plug it into the 4×4 DH product.
  StatusOr<Problem> mechanism = ReadMechanismFile(SixR());
  ASSERT_TRUE(mechanism.ok()) << mechanism.status().message();
  const json& solutions = result.at("solutions");
  ASSERT_EQ(solutions.size(), 16u);
  for (const json& s : solutions) {
    ASSERT_EQ(s.at("joints").size(), 6u);
    std::vector<double> values;
    for (const std::string& name : names) values.push_back(s.at("joints").at(name).get<double>());
    EXPECT_EQ(s.at("certified"), true);
    ASSERT_TRUE(s.at("residual").is_number());
    EXPECT_LT(s.at("residual").get<double>(), 1e-6);
    EXPECT_LT(ClosureResidual(mechanism->chain, values), 1e-6);
  }

  const json& stats = result.at("stats");
  for (const char* key : {"processed_boxes", "box_reductions", "bisections", "empty_boxes",
                          "solution_boxes", "verified_boxes", "time_s"}) {
    ASSERT_TRUE(stats.contains(key)) << key;
    EXPECT_TRUE(stats.at(key).is_number()) << key;
    EXPECT_GE(stats.at(key).get<double>(), 0) << key;
  }
  EXPECT_GT(stats.at("processed_boxes").get<double>(), 0);
  EXPECT_GE(stats.at("solution_boxes").get<double>(), 16);
}

// Elimination from the command line: both phases in the summary and the result file, the
// same 16 certified solutions; a name that is not an unknown is a one-line error.
TEST(CliTest, EliminatesInTwoPhases) {
  testing::ScratchDir dir;
  const std::string out = dir.Path("result.json");
  const CliRun run = RunCli("solve " + Quote(SixR()) + " --eliminate theta1,theta6 --json " + Quote(out));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("16 solutions (16 certified)"));
  EXPECT_THAT(run.out, HasSubstr("Phase 1"));
  const json result = json::parse(ReadText(out));
  EXPECT_EQ(result["elimination"]["variables"], json({"theta1", "theta6"}));
  EXPECT_GT(result["elimination"]["phase1_stats"]["processed_boxes"].get<int>(), 0);
  EXPECT_EQ(result["solutions"].size(), 16u);
  const CliRun bad =
      RunCli("solve " + Quote(kData + "/mechanisms/spherical-wrist.json") + " --eliminate theta9");
  EXPECT_EQ(bad.exit_code, 2);
  ExpectOneLineError(bad, "theta9");
}

// A FreeCAD assembly file: every mode, the one nearest the file's placement first.
TEST(CliTest, SolvesAFreeCadAssemblyFileNearestModeFirst) {
  const CliRun run = RunCli("solve " + Quote(kData + "/asmt/fourbar.asmt"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("2 modes (2 certified)"));
  EXPECT_THAT(run.out, HasSubstr("(nearest)"));
  // Without a closed loop: no search, the file's placement as the configuration.
  const std::string out = ::testing::TempDir() + "limits-result.json";
  const CliRun tree = RunCli("solve " + Quote(kData + "/asmt/limits.asmt") + " --json " + Quote(out));
  ASSERT_EQ(tree.exit_code, 0) << tree.err;
  const json result = json::parse(ReadText(out));
  EXPECT_EQ(result["dimension"], 2);
  ASSERT_EQ(result["parts"].size(), 2u);
  EXPECT_FALSE(result["parts"][0]["on_loops"].get<bool>());
  EXPECT_LT(result["solutions"][0]["placement_distance"].get<double>(), 1e-9);
  // A moving assembly asked for its motion set gets one.
  const CliRun moving = RunCli("solve " + Quote(kData + "/asmt/dragCrankSlider.asmt") + " --motion-set --sigma 1e-2");
  ASSERT_EQ(moving.exit_code, 0) << moving.err;
  EXPECT_THAT(moving.out, HasSubstr("motion set of dimension 1"));
  // A rack and pinion: the pinion held, the rack follows by substitution.
  const CliRun rack = RunCli("solve " + Quote(kData + "/asmt/rackPinion.asmt"));
  ASSERT_EQ(rack.exit_code, 0) << rack.err;
  EXPECT_THAT(rack.out, HasSubstr("the coupled variables follow by substitution"));
}

// A STEP file of data/step with its joints file: AS1's rod turns in the two fixed
// L-brackets (revolute A, driven 0.5 rad, and cylindrical B, on one axis), so in the one
// configuration B turns as A does and does not slide, and the rod is its placement in
// the file turned 0.5 rad about its own axis (its z, along world x through (-10, 75, 60)).
TEST(CliTest, SolvesAStepFileWithItsJointsFile) {
  const std::string model = kData + "/step/as1-oc-214.stp";
  const std::string joints = kData + "/step/as1-oc-214-joints.json";
  testing::ScratchDir dir;
  const std::string out = dir.Path("result.json");
  const CliRun run = RunCli("solve " + Quote(model) + " --joints " + Quote(joints) + " --json " + Quote(out));
#ifndef CONSTRAINT_HAVE_STEP
  ExpectOneLineError(run, model + ": cannot read STEP files: the STEP plugin (plugins/step) was not built");
#else
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Mechanism: " + model + " (as1)"));
  EXPECT_THAT(run.out, HasSubstr("1 mode (1 certified)"));
  const json result = json::parse(ReadText(out));
  ASSERT_EQ(result.at("solutions").size(), 1u);
  const json& solution = result["solutions"][0];
  EXPECT_NEAR(solution.at("joints").at("A.theta").get<double>(), 0.5, 1e-15);
  EXPECT_NEAR(solution["joints"].at("B.theta").get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(solution["joints"].at("B.d").get<double>(), 0.0, 1e-9);
  Eigen::Matrix4d placement, turn = Eigen::Matrix4d::Identity();
  placement << 0, 0, 1, -10, 0, 1, 0, 75, -1, 0, 0, 60, 0, 0, 0, 1;
  turn.topLeftCorner<2, 2>() << std::cos(0.5), -std::sin(0.5), std::sin(0.5), std::cos(0.5);
  const Eigen::Matrix4d expected = placement * turn;
  const json& pose = solution.at("poses").at("rod_1").at("matrix");
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(pose.at(r).at(c).get<double>(), expected(r, c), 1e-9) << r << ", " << c;
    }
  }
  // Without the joints file: one line saying how to give it.
  const CliRun no_joints = RunCli("solve " + Quote(model));
  ExpectOneLineError(no_joints, model + ": a STEP file holds no joints");
  EXPECT_THAT(no_joints.err, HasSubstr("--joints"));
#endif
}

// The format is the extension's, in any case; an unknown one is refused in one line
// that names the file and the formats; a joints file only goes with a STEP file.
TEST(CliTest, ChoosesTheFormatByTheExtension) {
  testing::ScratchDir dir;
  const std::string upper = dir.Path("WRIST.JSON");
  std::filesystem::copy_file(kData + "/mechanisms/spherical-wrist.json", upper);
  const CliRun run = RunCli("solve " + Quote(upper));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("2 solutions (2 certified)"));

  const std::string other = dir.Write("wrist.mech", ReadText(kData + "/mechanisms/spherical-wrist.json"));
  const CliRun unknown = RunCli("solve " + Quote(other));
  ExpectOneLineError(unknown, other + ": unknown file format '.mech' (known: mechanism JSON (.json), "
                              "FreeCAD assembly (.asmt), STEP (.step, .stp");

  const CliRun joints = RunCli("solve " + Quote(upper) + " --joints " + Quote(dir.Path("j.json")));
  ExpectOneLineError(joints, upper + ": a joints file (" + dir.Path("j.json") +
                                 ") was given, but a mechanism JSON file holds its own joints");
  const CliRun piped = RunCli("solve - --joints j.json", 0, kData + "/mechanisms/spherical-wrist.json");
  ExpectOneLineError(piped, "<stdin>: a joints file (j.json) was given");
}

TEST(CliTest, QuietPrintsNothingOnStdout) {
  const CliRun run = RunCli("solve " + Quote(SixR()) + " -q");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, IsEmpty());
}

TEST(CliTest, QuietSilencesWarnings) {
  // The 6R's target is printed to four digits, so it is projected onto a rotation with
  // a warning; -q leaves stderr empty.
  const CliRun loud = RunCli("solve " + Quote(SixR()));
  ASSERT_EQ(loud.exit_code, 0) << loud.err;
  EXPECT_THAT(loud.err, HasSubstr("warning"));
  const CliRun quiet = RunCli("solve " + Quote(SixR()) + " -q");
  EXPECT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_THAT(quiet.err, IsEmpty());
}

TEST(CliTest, PrintsItsVersion) {
  const CliRun run = RunCli("--version");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, std::string(CONSTRAINT_VERSION_STRING) + "\n");
}

TEST(CliTest, ReadsTheMechanismFromStdinForADash) {
  const CliRun run = RunCli("solve -", 0, kData + "/mechanisms/spherical-wrist.json");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("2 solutions (2 certified)"));
  // A bad text on stdin is refused like a bad file, naming stdin.
  testing::ScratchDir dir;
  ExpectOneLineError(RunCli("solve -", 0, dir.Write("bad.json", "{\"format\": ")), "<stdin>");
}

TEST(CliTest, WritesTheResultFileToStdoutForADash) {
  testing::ScratchDir dir;
  const std::string file = dir.Path("result.json");
  const std::string wrist = Quote(kData + "/mechanisms/spherical-wrist.json");
  const CliRun to_file = RunCli("solve " + wrist + " --json " + Quote(file));
  ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
  const CliRun run = RunCli("solve " + wrist + " --json -");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // stdout is the result file alone (no summary), the same as the one written to a file.
  const json result = json::parse(run.out);
  EXPECT_EQ(result["solutions"].size(), 2u);
  EXPECT_EQ(result["solutions"], json::parse(ReadText(file))["solutions"]);
  EXPECT_THAT(run.out, Not(HasSubstr("certified)")));
  EXPECT_FALSE(std::filesystem::exists("-"));
}

TEST(CliTest, ReportsThatNoSolutionExistsWithStatusZero) {
  // Two unit links cannot reach a point 10 away.
  testing::ScratchDir dir;
  const std::string file = dir.Write("unreachable.json", R"({
    "format": "constraint-mechanism/1",
    "dh_chain": {
      "links": [{"joint": "R", "d": 0, "alpha": 0, "a": 1},
                {"joint": "R", "d": 0, "alpha": 0, "a": 1}],
      "target": [[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    }})");
  const CliRun run = RunCli("solve " + Quote(file) + " --sigma 1e-3");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("No solution exists"));
}

TEST(CliTest, RefusesBadFilesWithOneLineNamingTheFile) {
  testing::ScratchDir dir;
  const std::vector<std::pair<std::string, std::string>> files = {
      {"malformed.json", "{\"format\": "},
      {"empty.json", ""},
      {"array.json", "[1, 2, 3]"},
      {"wrong-format.json", R"({"format": "constraint-mechanism/9", "dh_chain": {}})"},
      {"nan.json", R"({"format": "constraint-mechanism/1", "dh_chain": {"links": [
          {"joint": "R", "d": 0, "alpha": NaN, "a": 1}], "target": "identity"}})"},
      {"infinite.json", R"({"format": "constraint-mechanism/1", "dh_chain": {"links": [
          {"joint": "R", "d": 0, "alpha": 1e999, "a": 1}], "target": "identity"}})"},
      {"typo.json", R"({"format": "constraint-mechanism/1", "dh_chain": {"links": [
          {"joint": "R", "d": 0, "alhpa": 0, "a": 1}], "target": "identity"}})"},
      {"joint.json", R"({"format": "constraint-mechanism/1", "dh_chain": {"links": [
          {"joint": "X", "d": 0, "alpha": 0, "a": 1}], "target": "identity"}})"},
      {"target.json", R"({"format": "constraint-mechanism/1", "dh_chain": {"links": [
          {"joint": "R", "d": 0, "alpha": 0, "a": 1}], "target": [[1, 0, 0, 0]]}})"},
      {"sigma.json", R"({"format": "constraint-mechanism/1", "dh_chain": {"links": [
          {"joint": "R", "d": 0, "alpha": 0, "a": 1}], "target": "identity"},
          "options": {"sigma": 0}})"},
  };
  for (const auto& [name, text] : files) {
    SCOPED_TRACE(name);
    const std::string path = dir.Write(name, text);
    ExpectOneLineError(RunCli("solve " + Quote(path)), path);
  }
}

TEST(CliTest, RefusesANonexistentFile) {
  const std::string path = "/nonexistent-dir/no-such-mechanism.json";
  ExpectOneLineError(RunCli("solve " + Quote(path)), path);
}

TEST(CliTest, RefusesAnInvalidSigma) {
  for (const std::string sigma : {"0", "-1", "nan"}) {
    SCOPED_TRACE(sigma);
    ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --sigma " + sigma), "--sigma");
  }
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --sigma abc"), "--sigma");
}

TEST(CliTest, RefusesOtherInvalidOptions) {
  // Each message names the option as typed, not the SolverOptions field behind it.
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --rho 1"), "--rho");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --max-boxes -5"), "--max-boxes");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --threads 0"), "--threads");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --max-memory 2X"), "--max-memory");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --max-memory -1"), "--max-memory");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --time-limit -1"), "--time-limit");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --time-limit nan"), "--time-limit");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --no-such-option"), "no-such-option");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --pruner simplex"), "simplex");
  ExpectOneLineError(RunCli("solve " + Quote(SixR()) + " --filter simplex"), "simplex");
}

TEST(CliTest, RefusesTooManyThreadsInsteadOfCrashing) {
  // 65537 threads crashed in oneTBB.
  for (const std::string threads : {"65537", "1025", "2147483647"}) {
    SCOPED_TRACE(threads);
    const CliRun run = RunCli("solve " + Quote(SixR()) + " --threads " + threads, 60);
    ExpectOneLineError(run, "--threads");
    EXPECT_THAT(run.err, HasSubstr("1024"));
  }
}

TEST(CliTest, RefusesARangeTooWideForItsWidthToBeFinite) {
  // [-1e308, 1e308] looped forever, even with --max-boxes 1.
  testing::ScratchDir dir;
  const std::string file = dir.Write("wide.json", R"({
    "format": "constraint-mechanism/1",
    "dh_chain": {
      "links": [{"joint": "P", "alpha": 0, "a": 1, "range": [-1e308, 1e308]},
                {"joint": "R", "d": 0, "alpha": 0, "a": 1}],
      "target": [[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0.3], [0, 0, 0, 1]]
    }})");
  const CliRun run = RunCli("solve " + Quote(file) + " --max-boxes 1", 60);
  ExpectOneLineError(run, file + ": dh_chain.links[0].range");
}

// A closed DH loop of `links` revolute joints with arbitrary (fixed) geometry.
std::string LoopOf(int links) {
  json chain = json::array();
  for (int i = 0; i < links; ++i) {
    chain.push_back({{"joint", "R"}, {"d", 0.1 * (i % 3)}, {"alpha", 0.3 + 0.1 * i}, {"a", 1 + 0.05 * i}});
  }
  return json{{"format", "constraint-mechanism/1"},
              {"dh_chain", {{"links", chain}, {"target", "identity"}}}}
      .dump();
}

TEST(CliTest, RefusesALoopTooLargeToFormulateBeforeExpandingIt) {
  // 33 links grew past 3 GB in the expansion of the loop product (2^33 terms).
  testing::ScratchDir dir;
  for (const int links : {15, 33, 64}) {
    SCOPED_TRACE(links);
    const std::string file = dir.Write("loop.json", LoopOf(links));
    const CliRun run = RunCli("solve " + Quote(file) + " --max-boxes 1", 60);
    ExpectOneLineError(run, fmt::format("{} unknown joint variables; at most 14 are supported", links));
  }
  // At the limit the set-up is quick; the box limit then ends the search.
  const std::string file = dir.Write("loop.json", LoopOf(14));
  const CliRun run = RunCli("solve " + Quote(file) + " --max-boxes 1 --strategy plain", 60);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("stopped at the box limit"));
}

TEST(CliTest, AMemoryLimitEndsTheSearchAsIncomplete) {
  const std::string bennett = kData + "/mechanisms/bennett-4r-exact.json";
  for (const std::string threads : {"1", "2"}) {
    SCOPED_TRACE(threads);
    const CliRun run = RunCli("solve " + Quote(bennett) + " --max-memory 200K --threads " + threads);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr("WARNING: the search is incomplete"));
    EXPECT_THAT(run.out, HasSubstr("stopped at the memory limit (incomplete)"));
    EXPECT_THAT(run.out, HasSubstr("max_memory_bytes = 204800"));
  }
  // 0 lifts the limit; the file's own limit is read too.
  const CliRun unlimited = RunCli("solve " + Quote(bennett) + " --max-memory 0");
  EXPECT_EQ(unlimited.exit_code, 0) << unlimited.err;
  EXPECT_THAT(unlimited.out, HasSubstr("Search:            complete"));
  testing::ScratchDir dir;
  json doc = json::parse(ReadText(bennett));
  doc["options"]["max_memory_bytes"] = 204800;
  const std::string file = dir.Write("bennett.json", doc.dump());
  const CliRun from_file = RunCli("solve " + Quote(file));
  EXPECT_EQ(from_file.exit_code, 0) << from_file.err;
  EXPECT_THAT(from_file.out, HasSubstr("stopped at the memory limit (incomplete)"));
}

// The four-bar's motion at σ = 1e-6 would take tens of seconds; the limit ends it. The
// file's own limit is read too, and the command line overrides it.
TEST(CliTest, ATimeLimitEndsTheSearchAsIncomplete) {
  const std::string four_bar = kData + "/assemblies/four-bar.json";
  const CliRun run = RunCli("solve " + Quote(four_bar) + " --sigma 1e-6 --time-limit 0.2", 60);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("WARNING: the search is incomplete"));
  EXPECT_THAT(run.out, HasSubstr("stopped at the time limit (incomplete)"));
  EXPECT_THAT(run.out, HasSubstr("time_limit_s = 0.2 s"));
  testing::ScratchDir dir;
  json doc = json::parse(ReadText(four_bar));
  doc["options"]["sigma"] = 1e-6;
  doc["options"]["time_limit_s"] = 0.2;
  const std::string file = dir.Write("four-bar.json", doc.dump());
  const CliRun from_file = RunCli("solve " + Quote(file) + " --json -", 60);
  EXPECT_EQ(from_file.exit_code, 0) << from_file.err;
  const json result = json::parse(from_file.out);
  EXPECT_EQ(result["complete"], false);
  const CliRun overridden = RunCli("solve " + Quote(file) + " --sigma 1e-2 --time-limit 0", 60);
  EXPECT_EQ(overridden.exit_code, 0) << overridden.err;
  EXPECT_THAT(overridden.out, HasSubstr("Search:            complete"));
}

TEST(CliTest, HybridFilterCollapsesTheClustersOfTheSixR) {
  // Thesis §4.2.2: the LP method on the trapezoid method's solution boxes only.
  const CliRun run = RunCli("solve " + Quote(SixR()) + " --filter lp");
  if (run.err.find("not available") != std::string::npos) GTEST_SKIP() << "no Clp";
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("16 solutions (16 certified)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("Filter of the solution boxes: lp"), std::string::npos);
  // Of the 30 trapezoid solution boxes, exactly one per solution survives.
  EXPECT_NE(run.out.find("Solution boxes               16"), std::string::npos) << run.out;
}

TEST(CliTest, RefusesAnUnwritableJsonPath) {
  const std::string path = "/nonexistent-dir/x.json";
  const CliRun run = RunCli("solve " + Quote(SixR()) + " -q --json " + Quote(path));
  EXPECT_NE(run.exit_code, 0);
  const std::vector<std::string> lines = Lines(run.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_THAT(lines.back(), HasSubstr(path));
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(CliTest, RefusesADirectoryAsJsonPath) {
  testing::ScratchDir dir;
  const std::string path = dir.Path("");
  const CliRun run = RunCli("solve " + Quote(SixR()) + " -q --json " + Quote(path));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_THAT(run.err, HasSubstr(path));
}

// `constraint ik`: a batch of targets, each answered in order; the planted joint values
// of a target made by forward kinematics are among its solutions.
TEST(CliTest, IkSolvesABatchOfTargetsInOrder) {
  testing::ScratchDir dir;
  StatusOr<Problem> arm = ReadMechanismFile(kData + "/mechanisms/puma560-ik.json");
  ASSERT_TRUE(arm.ok()) << arm.status().message();
  const std::vector<double> planted = {0.4, -0.9, 0.7, 1.1, -0.6, 2.0};
  const Eigen::Matrix4d t = ForwardKinematics(arm->chain, planted);
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({t(r, 0), t(r, 1), t(r, 2), t(r, 3)});
  const json targets = {{"format", "constraint-targets/1"},
                        {"targets", {rows, {{"position", {9.0, 0.0, 0.0}}, {"quaternion", {1.0, 0.0, 0.0, 0.0}}}}}};
  const std::string in = dir.Path("targets.json"), out = dir.Path("ik.json");
  std::ofstream(in) << targets.dump();
  const CliRun run = RunCli("ik " + Quote(kData + "/mechanisms/puma560-ik.json") + " --targets " + Quote(in) +
                            " --threads 2 --json " + Quote(out));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("2 targets"));
  const json result = json::parse(ReadText(out));
  EXPECT_EQ(result["format"], "constraint-ik-result/1");
  ASSERT_EQ(result["targets"].size(), 2u);
  const json& first = result["targets"][0];
  EXPECT_TRUE(first["reachable"].get<bool>());
  bool found = false;
  for (const json& s : first["solutions"]) {
    double d = 0.0;
    for (size_t k = 0; k < planted.size(); ++k) {
      const double v = s["joints"]["theta" + std::to_string(k + 1)].get<double>();
      d = std::max(d, std::abs(std::remainder(v - planted[k], 2 * std::numbers::pi)));
    }
    found = found || (d < 1e-7 && s["certified"].get<bool>());
  }
  EXPECT_TRUE(found);
  EXPECT_FALSE(result["targets"][1]["reachable"].get<bool>());
  EXPECT_TRUE(result["targets"][1]["unreachable_proven"].get<bool>());
  EXPECT_GT(result["stats"]["time_s"].get<double>(), 0.0);
  // Bad targets: one line naming the file, the target and the field.
  std::ofstream(in) << R"({"format": "constraint-targets/1", "targets": [{"position": [1, 2], "quaternion": [1, 0, 0, 0]}]})";
  ExpectOneLineError(RunCli("ik " + Quote(kData + "/mechanisms/puma560-ik.json") + " --targets " + Quote(in)),
                     "targets.json: targets[0].position: expected an array of 3 numbers");
  std::ofstream(in) << R"({"format": "constraint-targets/1", "targets": [[[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]]})";
  ExpectOneLineError(RunCli("ik " + Quote(kData + "/mechanisms/puma560-ik.json") + " --targets " + Quote(in)),
                     "targets.json: targets[0]: the rotation is not orthonormal");
  ExpectOneLineError(RunCli("ik " + Quote(kData + "/assemblies/four-bar.json") + " --targets " + Quote(in)),
                     "ik needs an arm given as a dh_chain");
}

}  // namespace
}  // namespace constraint
