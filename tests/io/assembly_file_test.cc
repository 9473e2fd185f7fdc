// The assembly form of a mechanism file: a good file is read body by body and joint by
// joint, and every bad input is refused with one line naming the file, the joint or
// body, and the field.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "constraint/io/mechanism_file.h"
#include "constraint/io/result_file.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "test_support.h"

namespace constraint {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using nlohmann::json;

constexpr const char* kFile = "bad-assembly.json";

// A slider-crank with a planar joint and a spherical joint hanging off it: every kind of
// field, every joint type but the fixed one in a loop or a branch.
json GoodDocument() {
  return json{
      {"format", "constraint-mechanism/1"},
      {"name", "slider-crank"},
      {"bodies",
       {{{"name", "ground"}, {"fixed", true}},
        {{"name", "crank"}},
        {{"name", "rod"}},
        {{"name", "slider"}},
        {{"name", "pendulum"}},
        {{"name", "base"}, {"fixed", true}}}},
      {"joints",
       {{{"name", "A"}, {"type", "revolute"}, {"body_a", "ground"}, {"body_b", "crank"},
         {"value", 0.4}},
        {{"name", "B"}, {"type", "revolute"}, {"body_a", "crank"},
         {"frame_a", {{"origin", {1, 0, 0}}}}, {"body_b", "rod"}, {"range", {-3.0, 3.0}}},
        {{"name", "C"}, {"type", "revolute"}, {"body_a", "rod"},
         {"frame_a", {{"origin", {3, 0, 0}}}}, {"body_b", "slider"}},
        {{"name", "S"}, {"type", "prismatic"}, {"body_a", "base"},
         {"frame_a", {{"origin", {0, 0, 0}}, {"z", {1, 0, 0}}, {"x", {0, 1, 0}}}},
         {"body_b", "slider"}, {"frame_b", {{"z", {1, 0, 0}}, {"x", {0, 1, 0}}}},
         {"range", {0.0, 5.0}}},
        {{"name", "ball"}, {"type", "spherical"}, {"body_a", "slider"}, {"body_b", "pendulum"},
         {"range", {{"theta2", {-1.0, 1.0}}}}},
        {{"name", "weld"}, {"type", "fixed"}, {"body_a", "ground"}, {"body_b", "base"}}}},
      {"options", {{"sigma", 0.001}, {"redundant_loops", true}, {"cyclic_permutations", "variables"}}}};
}

StatusOr<Problem> ParseJson(const json& doc) { return ParseMechanism(doc.dump(1), kFile); }

void ExpectRefused(const json& doc, const std::string& field) {
  const StatusOr<Problem> result = ParseJson(doc);
  ASSERT_FALSE(result.ok()) << "accepted; expected an error naming " << field;
  const std::string& message = result.status().message();
  EXPECT_THAT(message, HasSubstr(kFile));
  EXPECT_THAT(message, HasSubstr(field));
  EXPECT_THAT(message, Not(HasSubstr("\n")));
}

TEST(AssemblyFileTest, ReadsBodiesJointsFramesAndSettings) {
  const StatusOr<Problem> file = ParseJson(GoodDocument());
  ASSERT_TRUE(file.ok()) << file.status().message();
  ASSERT_TRUE(file->is_assembly());
  const Assembly& a = *file->assembly;
  ASSERT_EQ(a.bodies().size(), 6u);
  EXPECT_TRUE(a.bodies()[0].fixed);
  EXPECT_FALSE(a.bodies()[1].fixed);
  ASSERT_EQ(a.joints().size(), 6u);
  const Joint& s = a.joints()[3];
  EXPECT_EQ(s.type, JointType::kPrismatic);
  EXPECT_EQ(s.body_a, "base");
  EXPECT_EQ(s.frame_a.z, Eigen::Vector3d(1, 0, 0));
  ASSERT_TRUE(s.setting(0).range.has_value());
  EXPECT_EQ(s.setting(0).range->hi, 5.0);
  EXPECT_EQ(a.joints()[0].setting(0).value, 0.4);
  const Joint& ball = a.joints()[4];
  EXPECT_FALSE(ball.setting(0).range.has_value());
  ASSERT_TRUE(ball.setting(1).range.has_value());
  EXPECT_EQ(ball.setting(1).range->lo, -1.0);
  EXPECT_TRUE(file->assembly_formulation.redundant_loops);
  EXPECT_EQ(file->assembly_formulation.cyclic_permutations, CyclicPermutations::kVariables);
  // A frame given by its z axis alone gets an x orthogonal to it.
  EXPECT_NEAR(a.joints()[1].frame_a.x.dot(a.joints()[1].frame_a.z), 0.0, 1e-15);
}

TEST(AssemblyFileTest, SolvesWithDrivenAndFreeJointsAndReportsPoses) {
  const StatusOr<Problem> file = ParseJson(GoodDocument());
  ASSERT_TRUE(file.ok()) << file.status().message();
  const StatusOr<SolveReport> r = SolveMechanism(*file, file->solver);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r->assembly.has_value());
  // Crank at 0.4 rad: two modes of the rod (slider ahead of or behind the crank pin,
  // only one with the slider in [0, 5]); the ball joint hangs free.
  ASSERT_EQ(r->solutions.solutions.size(), 1u);
  EXPECT_TRUE(r->solutions.solutions[0].certified);
  const AssemblyConfiguration& c = r->assembly->configurations[0];
  // Independent check: crank pin at (cos 0.4, sin 0.4), rod of length 3 to the x axis.
  const double px = std::cos(0.4), py = std::sin(0.4);
  const double slider_x = px + std::sqrt(9 - py * py);
  EXPECT_NEAR(c.poses[3](0, 3), slider_x, 1e-9);  // the slider body
  EXPECT_NEAR(c.poses[3](1, 3), 0.0, 1e-9);
  EXPECT_NEAR(c.poses[2](0, 3), px, 1e-9);        // the rod starts at the crank pin
  EXPECT_NEAR(c.poses[2](1, 3), py, 1e-9);
  // The pendant pendulum sits on the slider (free joint at 0).
  EXPECT_LT((c.poses[4] - c.poses[3]).cwiseAbs().maxCoeff(), 1e-12);
  bool noted = false;
  for (const std::string& w : r->warnings) noted |= w.find("ball.theta1") != std::string::npos;
  EXPECT_TRUE(noted);
  const std::string json_text = ResultJson(*r);
  const json result = json::parse(json_text);
  EXPECT_EQ(result["solutions"][0]["joints"]["A.theta"], 0.4);
  EXPECT_TRUE(result["solutions"][0]["poses"].contains("slider"));
  EXPECT_EQ(result["solutions"][0]["poses"]["slider"]["quaternion"].size(), 4u);
  EXPECT_EQ(result["mobility"]["grubler_kutzbach"], r->assembly->mobility.grubler);
}

TEST(AssemblyFileTest, RefusesUnknownAndDuplicateNames) {
  json doc = GoodDocument();
  doc["joints"][1]["body_b"] = "rodd";
  ExpectRefused(doc, "joint 'B': body_b: no body named 'rodd'");
  doc = GoodDocument();
  doc["bodies"][2]["name"] = "crank";
  ExpectRefused(doc, "body 'crank': name");
  doc = GoodDocument();
  doc["joints"][2]["name"] = "A";
  ExpectRefused(doc, "joint 'A': name");
  doc = GoodDocument();
  doc["joints"][2]["body_b"] = "rod";
  ExpectRefused(doc, "joint 'C': body_b");
}

TEST(AssemblyFileTest, RefusesBadFrames) {
  json doc = GoodDocument();
  doc["joints"][1]["frame_a"]["z"] = {0, 0, 0};
  ExpectRefused(doc, "joints[1] (B).frame_a.z");
  doc = GoodDocument();
  doc["joints"][3]["frame_b"]["x"] = {1, 1, 0};
  ExpectRefused(doc, "joints[3] (S).frame_b.x");
  doc = GoodDocument();
  doc["joints"][3]["frame_b"]["x"] = {1, 2};
  ExpectRefused(doc, "joints[3] (S).frame_b.x");
  doc = GoodDocument();
  doc["joints"][3]["frame_b"]["y"] = {0, 1, 0};
  ExpectRefused(doc, "joints[3] (S).frame_b.y");
}

TEST(AssemblyFileTest, RefusesBadRangesValuesAndTypes) {
  json doc = GoodDocument();
  doc["joints"][1]["range"] = {2.0, 1.0};
  ExpectRefused(doc, "joints[1] (B).range");
  doc = GoodDocument();
  doc["joints"][3].erase("range");
  ExpectRefused(doc, "joint 'S': range");
  doc = GoodDocument();
  doc["joints"][4]["range"] = {-1.0, 1.0};
  ExpectRefused(doc, "joints[4] (ball).range");
  doc = GoodDocument();
  doc["joints"][3]["range"] = {-1e308, 1e308};  // finite bounds, but not their width
  ExpectRefused(doc, "joints[3] (S).range");
  doc = GoodDocument();
  doc["joints"][4]["range"] = {{"phi", {-1.0, 1.0}}};
  ExpectRefused(doc, "joints[4] (ball).range.phi");
  doc = GoodDocument();
  doc["joints"][5]["value"] = 1.0;
  ExpectRefused(doc, "joints[5] (weld).value");
  doc = GoodDocument();
  doc["joints"][3]["value"] = 7.0;
  ExpectRefused(doc, "joint 'S': value");
  doc = GoodDocument();
  doc["joints"][0]["type"] = "hinge";
  ExpectRefused(doc, "joints[0] (A).type");
  doc = GoodDocument();
  doc["joints"][0].erase("body_a");
  ExpectRefused(doc, "joints[0] (A).body_a");
  doc = GoodDocument();
  doc["joints"][0].erase("name");
  ExpectRefused(doc, "joints[0].name");
  doc = GoodDocument();
  doc["bodies"][0]["fixed"] = "yes";
  ExpectRefused(doc, "bodies[0].fixed");
  doc = GoodDocument();
  doc["dh_chain"] = json::object();
  ExpectRefused(doc, "dh_chain");
  doc = GoodDocument();
  doc.erase("joints");
  ExpectRefused(doc, "joints");
  doc = GoodDocument();
  doc["options"]["cyclic_permutations"] = "some";
  ExpectRefused(doc, "options.cyclic_permutations");
}

TEST(AssemblyFileTest, AnAssemblyWithoutLoopsIsAnErrorNotACrash) {
  json doc = GoodDocument();
  doc["joints"] = {doc["joints"][4]};  // only the ball joint: a serial branch
  const StatusOr<Problem> file = ParseJson(doc);
  ASSERT_TRUE(file.ok()) << file.status().message();
  const StatusOr<SolveReport> r = SolveMechanism(*file, file->solver);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("no closed loop"));
}

// Any value replaced by any other kind of value: an error on one line or a file that
// formulates (graph, loops, equations) without crashing.
TEST(AssemblyFileTest, EveryValueReplacedIsHandled) {
  const json good = GoodDocument();
  const std::vector<json> replacements = {nullptr, true, -1, 0, 1e308, "ground", "crank",
                                          json::array(), json::object(), json::array({1, 2}),
                                          json::array({0, 0, 0})};
  const json flat = good.flatten();
  for (const auto& item : flat.items()) {
    std::vector<std::string> pointers;
    for (json::json_pointer p(item.key()); !p.empty(); p = p.parent_pointer()) {
      pointers.push_back(p.to_string());
    }
    for (const std::string& where : pointers) {
      for (const json& replacement : replacements) {
        json doc = good;
        doc[json::json_pointer(where)] = replacement;
        const StatusOr<Problem> file = ParseJson(doc);
        if (!file.ok()) {
          EXPECT_THAT(file.status().message(), HasSubstr(kFile)) << where;
          EXPECT_THAT(file.status().message(), Not(HasSubstr("\n"))) << where;
          continue;
        }
        if (!file->is_assembly()) continue;
        EXPECT_NO_THROW(AssemblyFormulation(*file->assembly, file->assembly_formulation))
            << where << " = " << replacement.dump();
      }
    }
  }
}

TEST(AssemblyFileTest, ReadsEveryExampleAssembly) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(CONSTRAINT_DATA_DIR) + "/assemblies")) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    StatusOr<Problem> result = ReadMechanismFile(entry.path().string());
    EXPECT_TRUE(result.ok()) << result.status().message();
    if (result.ok()) {
      EXPECT_TRUE(result->is_assembly()) << entry.path();
    }
  }
  EXPECT_GE(files, 1);
}

}  // namespace
}  // namespace constraint
