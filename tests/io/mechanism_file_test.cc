// Tests of ReadMechanismFile / ParseMechanism: a good file is read field by field, and
// every bad input is refused with one line naming the file and the offending field.
#include "constraint/io/mechanism_file.h"
#include "test_support.h"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

namespace constraint {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using nlohmann::json;

constexpr const char* kFile = "bad-mechanism.json";

// Rz(0.3) with translation (1, 2, 3), written out from cos/sin, not from the code under test.
Eigen::Matrix4d ExactTarget() {
  const double c = std::cos(0.3), s = std::sin(0.3);
  Eigen::Matrix4d m;
  m << c, -s, 0, 1,  //
      s, c, 0, 2,    //
      0, 0, 1, 3,    //
      0, 0, 0, 1;
  return m;
}

json TargetJson(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

// A valid file with one link of each joint type, an exact target and every option.
json GoodDocument() {
  return json{
      {"format", "constraint-mechanism/1"},
      {"name", "three kinds"},
      {"dh_chain",
       {{"links",
         {{{"joint", "R"}, {"d", 0.1}, {"alpha", 1.5707963267948966}, {"a", 0.3},
           {"range", {-1.0, 1.0}}},
          {{"joint", "P"}, {"theta", 0.2}, {"alpha", 0.5}, {"a", 1.0}, {"range", {0.0, 2.0}}},
          {{"joint", "C"}, {"alpha", 0.0}, {"a", 0.5}, {"range", {-3.0, 3.0}},
           {"d_range", {-1.0, 1.5}}}}},
        {"target", TargetJson(ExactTarget())}}},
      {"options", {{"sigma", 0.001}, {"rho", 0.6}, {"redundant_equation", true},
                   {"max_boxes", 1000}}}};
}

StatusOr<Problem> ParseJson(const json& doc) { return ParseMechanism(doc.dump(1), kFile); }

// The document with the number `placeholder` (as dumped) replaced by raw `text`, for
// inputs that a json value cannot hold (1e999, NaN).
std::string WithRawValue(json doc, const std::string& pointer, const std::string& text) {
  doc[json::json_pointer(pointer)] = 123456.75;
  std::string dumped = doc.dump(1);
  const auto at = dumped.find("123456.75");
  EXPECT_NE(at, std::string::npos);
  return dumped.replace(at, 9, text);
}

// The contract for every refused input: an error, on one line, naming file and field.
void ExpectRefused(const StatusOr<Problem>& result, const std::string& file,
                   const std::string& field) {
  ASSERT_FALSE(result.ok()) << "accepted; expected an error naming " << field;
  const std::string& message = result.status().message();
  EXPECT_THAT(message, HasSubstr(file));
  EXPECT_THAT(message, HasSubstr(field));
  EXPECT_THAT(message, Not(HasSubstr("\n")));
}

void ExpectRefused(const json& doc, const std::string& field) {
  ExpectRefused(ParseJson(doc), kFile, field);
}

void ExpectRefused(const std::string& text, const std::string& field) {
  ExpectRefused(ParseMechanism(text, kFile), kFile, field);
}


// ---------------------------------------------------------------------------------------
// Good input.

TEST(MechanismFileTest, ReadsLinksTargetAndOptions) {
  StatusOr<Problem> result = ParseJson(GoodDocument());
  ASSERT_TRUE(result.ok()) << result.status().message();
  const Problem& m = *result;
  EXPECT_EQ(m.path, kFile);
  EXPECT_EQ(m.name, "three kinds");
  ASSERT_EQ(m.chain.links.size(), 3u);

  const DhLink& r = m.chain.links[0];
  EXPECT_EQ(r.joint, DhJoint::kRevolute);
  EXPECT_DOUBLE_EQ(r.d, 0.1);
  EXPECT_DOUBLE_EQ(r.alpha, 1.5707963267948966);
  EXPECT_DOUBLE_EQ(r.a, 0.3);
  ASSERT_TRUE(r.theta_range.has_value());
  EXPECT_DOUBLE_EQ(r.theta_range->lo, -1.0);
  EXPECT_DOUBLE_EQ(r.theta_range->hi, 1.0);
  EXPECT_FALSE(r.d_range.has_value());

  const DhLink& p = m.chain.links[1];
  EXPECT_EQ(p.joint, DhJoint::kPrismatic);
  EXPECT_DOUBLE_EQ(p.theta, 0.2);
  EXPECT_DOUBLE_EQ(p.alpha, 0.5);
  EXPECT_DOUBLE_EQ(p.a, 1.0);
  ASSERT_TRUE(p.d_range.has_value());  // A P link's "range" bounds d.
  EXPECT_DOUBLE_EQ(p.d_range->lo, 0.0);
  EXPECT_DOUBLE_EQ(p.d_range->hi, 2.0);
  EXPECT_FALSE(p.theta_range.has_value());

  const DhLink& c = m.chain.links[2];
  EXPECT_EQ(c.joint, DhJoint::kCylindrical);
  ASSERT_TRUE(c.theta_range.has_value());
  EXPECT_DOUBLE_EQ(c.theta_range->lo, -3.0);
  EXPECT_DOUBLE_EQ(c.theta_range->hi, 3.0);
  ASSERT_TRUE(c.d_range.has_value());
  EXPECT_DOUBLE_EQ(c.d_range->lo, -1.0);
  EXPECT_DOUBLE_EQ(c.d_range->hi, 1.5);

  EXPECT_EQ(m.chain.VariableNames(),
            (std::vector<std::string>{"theta1", "d2", "theta3", "d3"}));

  ASSERT_TRUE(m.chain.target.has_value());
  EXPECT_TRUE(m.chain.target->isApprox(ExactTarget(), 1e-12));
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();

  EXPECT_DOUBLE_EQ(m.solver.sigma, 0.001);
  EXPECT_DOUBLE_EQ(m.solver.rho, 0.6);
  EXPECT_EQ(m.solver.max_boxes, 1000);
  EXPECT_TRUE(m.formulation.redundant_equation);
}

TEST(MechanismFileTest, DefaultsWithoutOptionsAndIdentityTarget) {
  json doc = GoodDocument();
  doc.erase("options");
  doc.erase("name");
  doc["dh_chain"]["target"] = "identity";
  doc["dh_chain"]["links"][0].erase("range");
  StatusOr<Problem> result = ParseJson(doc);
  ASSERT_TRUE(result.ok()) << result.status().message();
  const SolverOptions defaults;
  EXPECT_EQ(result->solver.sigma, defaults.sigma);
  EXPECT_EQ(result->solver.rho, defaults.rho);
  EXPECT_EQ(result->solver.max_boxes, defaults.max_boxes);
  EXPECT_EQ(result->solver.max_memory_bytes, SolverOptions::kDefaultMaxMemoryBytes);
  EXPECT_EQ(result->solver.time_limit_s, 0.0);  // no time limit by default
  EXPECT_GT(result->solver.max_memory_bytes, 0);  // memory is bounded by default
  EXPECT_FALSE(result->chain.links[0].theta_range.has_value());
  EXPECT_TRUE(result->chain.TargetOrIdentity().isIdentity(0.0));
  EXPECT_TRUE(result->warnings.empty());
}

TEST(MechanismFileTest, ProjectsARotationThatIsNotOrthonormalAndWarns) {
  // A target given to four decimals, as in the thesis tables.
  Eigen::Matrix4d rounded = ExactTarget();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rounded(r, c) = std::round(rounded(r, c) * 1e4) / 1e4;
  }
  json doc = GoodDocument();
  doc["dh_chain"]["target"] = TargetJson(rounded);
  StatusOr<Problem> result = ParseJson(doc);
  ASSERT_TRUE(result.ok()) << result.status().message();
  ASSERT_EQ(result->warnings.size(), 1u);
  EXPECT_THAT(result->warnings[0], HasSubstr("dh_chain.target"));
  EXPECT_THAT(result->warnings[0], HasSubstr("orthonormal"));

  const Eigen::Matrix4d& t = *result->chain.target;
  const Eigen::Matrix3d rotation = t.topLeftCorner<3, 3>();
  EXPECT_TRUE((rotation.transpose() * rotation).isIdentity(1e-12));
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-12);
  EXPECT_TRUE(t.isApprox(ExactTarget(), 1e-4));  // Close to the rotation it rounds.
  const Eigen::Vector3d translation = t.topRightCorner<3, 1>();
  EXPECT_TRUE(translation.isApprox(Eigen::Vector3d(1, 2, 3), 1e-12));
  EXPECT_TRUE(t.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 0.0));
}

TEST(MechanismFileTest, ReadsEveryExampleFile) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(CONSTRAINT_DATA_DIR) + "/mechanisms")) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    StatusOr<Problem> result = ReadMechanismFile(entry.path().string());
    EXPECT_TRUE(result.ok()) << result.status().message();
    if (result.ok()) {
      EXPECT_FALSE(result->chain.links.empty()) << entry.path();
    }
  }
  EXPECT_GE(files, 10);
}

TEST(MechanismFileTest, ReadsAFileFromDisk) {
  testing::ScratchDir dir;
  const std::string path = dir.Write("good.json", GoodDocument().dump());
  StatusOr<Problem> result = ReadMechanismFile(path);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_EQ(result->path, path);
  EXPECT_EQ(result->chain.links.size(), 3u);
}

// ---------------------------------------------------------------------------------------
// Files that cannot be read or are not JSON.

TEST(MechanismFileTest, RefusesANonexistentFile) {
  const std::string path = "/nonexistent-dir/no-such-mechanism.json";
  ExpectRefused(ReadMechanismFile(path), path, "no-such-mechanism.json");
}

TEST(MechanismFileTest, RefusesADirectory) {
  testing::ScratchDir dir;
  ExpectRefused(ReadMechanismFile(dir.path().string()), dir.path().string(), "directory");
}

TEST(MechanismFileTest, RefusesMalformedJson) {
  ExpectRefused(std::string("{\"format\": \"constraint-mechanism/1\", "), "malformed JSON");
  ExpectRefused(std::string(""), "malformed JSON");
  ExpectRefused(std::string("{\"format\": }"), "format");
}

TEST(MechanismFileTest, RefusesATopLevelThatIsNotAnObject) {
  ExpectRefused(json::array({1, 2}), "object");
  ExpectRefused(json("constraint-mechanism/1"), "object");
}

TEST(MechanismFileTest, RefusesAMissingOrWrongFormat) {
  json doc = GoodDocument();
  doc.erase("format");
  ExpectRefused(doc, "format");
  doc["format"] = "constraint-mechanism/2";
  ExpectRefused(doc, "format");
  doc["format"] = 1;
  ExpectRefused(doc, "format");
}

TEST(MechanismFileTest, RefusesAnUnknownTopLevelField) {
  json doc = GoodDocument();
  doc["optoins"] = json::object();
  ExpectRefused(doc, "optoins");
}

TEST(MechanismFileTest, RefusesAMissingChainOrLinks) {
  json doc = GoodDocument();
  doc.erase("dh_chain");
  ExpectRefused(doc, "dh_chain");

  doc = GoodDocument();
  doc["dh_chain"].erase("links");
  ExpectRefused(doc, "dh_chain.links");

  doc = GoodDocument();
  doc["dh_chain"]["links"] = json::array();
  ExpectRefused(doc, "dh_chain.links");

  doc = GoodDocument();
  doc["dh_chain"]["links"] = json::object();
  ExpectRefused(doc, "dh_chain.links");

  doc = GoodDocument();
  doc["dh_chain"] = json::array();
  ExpectRefused(doc, "dh_chain");
}

TEST(MechanismFileTest, RefusesALinkThatIsNotAnObject) {
  json doc = GoodDocument();
  doc["dh_chain"]["links"][1] = 5;
  ExpectRefused(doc, "dh_chain.links[1]");
  doc["dh_chain"]["links"][1] = nullptr;
  ExpectRefused(doc, "dh_chain.links[1]");
}

TEST(MechanismFileTest, RefusesAMissingUnknownOrNonStringJoint) {
  json doc = GoodDocument();
  doc["dh_chain"]["links"][1].erase("joint");
  ExpectRefused(doc, "dh_chain.links[1].joint");

  doc = GoodDocument();
  doc["dh_chain"]["links"][1]["joint"] = "X";
  ExpectRefused(doc, "dh_chain.links[1].joint");
  EXPECT_THAT(ParseJson(doc).status().message(), HasSubstr("\"X\""));

  doc["dh_chain"]["links"][1]["joint"] = 7;
  ExpectRefused(doc, "dh_chain.links[1].joint");
}

TEST(MechanismFileTest, RefusesMissingParameters) {
  json doc = GoodDocument();
  doc["dh_chain"]["links"][1].erase("alpha");
  ExpectRefused(doc, "dh_chain.links[1].alpha");

  doc = GoodDocument();
  doc["dh_chain"]["links"][2].erase("a");
  ExpectRefused(doc, "dh_chain.links[2].a");

  doc = GoodDocument();  // d is a constant of an R link, so it is required there.
  doc["dh_chain"]["links"][0].erase("d");
  ExpectRefused(doc, "dh_chain.links[0].d");
}

TEST(MechanismFileTest, RefusesAParameterThatIsNotANumber) {
  json doc = GoodDocument();
  doc["dh_chain"]["links"][1]["alpha"] = "0.5";
  ExpectRefused(doc, "dh_chain.links[1].alpha");
  doc["dh_chain"]["links"][1]["alpha"] = nullptr;
  ExpectRefused(doc, "dh_chain.links[1].alpha");
  doc["dh_chain"]["links"][1]["alpha"] = true;
  ExpectRefused(doc, "dh_chain.links[1].alpha");
  doc = GoodDocument();
  doc["dh_chain"]["links"][1]["theta"] = json::array({0.2});
  ExpectRefused(doc, "dh_chain.links[1].theta");
}

TEST(MechanismFileTest, RefusesAValueForTheLinksOwnVariable) {
  // θ of an R link and d of a P link are the joint variables: a value there (meant as
  // an offset, say) would otherwise be dropped silently.
  json doc = GoodDocument();
  doc["dh_chain"]["links"][0]["theta"] = 0.3;
  ExpectRefused(doc, "dh_chain.links[0].theta");
  doc = GoodDocument();
  doc["dh_chain"]["links"][1]["d"] = 0.3;
  ExpectRefused(doc, "dh_chain.links[1].d");
}

TEST(MechanismFileTest, RefusesInfiniteNumbers) {
  // JSON has no infinity; 1e999 overflows a double.
  ExpectRefused(WithRawValue(GoodDocument(), "/dh_chain/links/1/alpha", "1e999"),
                "dh_chain.links[1].alpha");
  ExpectRefused(WithRawValue(GoodDocument(), "/dh_chain/links/0/d", "-1e999"),
                "dh_chain.links[0].d");
  ExpectRefused(WithRawValue(GoodDocument(), "/dh_chain/target/1/2", "1e999"),
                "dh_chain.target[1][2]");
  ExpectRefused(WithRawValue(GoodDocument(), "/options/sigma", "1e999"), "options.sigma");
}

TEST(MechanismFileTest, RefusesNaN) {
  // NaN is not JSON: a syntax error, reported where it occurs.
  const std::string text = WithRawValue(GoodDocument(), "/dh_chain/links/1/alpha", "NaN");
  ExpectRefused(text, "dh_chain.links[1].alpha");
  EXPECT_THAT(ParseMechanism(text, kFile).status().message(), HasSubstr("malformed JSON"));
}

TEST(MechanismFileTest, RefusesBadRanges) {
  json doc = GoodDocument();
  doc["dh_chain"]["links"][0]["range"] = {1.0, -1.0};
  ExpectRefused(doc, "dh_chain.links[0].range");

  doc["dh_chain"]["links"][0]["range"] = {1.0};
  ExpectRefused(doc, "dh_chain.links[0].range");
  doc["dh_chain"]["links"][0]["range"] = {-1.0, 0.0, 1.0};
  ExpectRefused(doc, "dh_chain.links[0].range");
  doc["dh_chain"]["links"][0]["range"] = {-1.0, "1"};
  ExpectRefused(doc, "dh_chain.links[0].range[1]");
  doc["dh_chain"]["links"][0]["range"] = 1.0;
  ExpectRefused(doc, "dh_chain.links[0].range");

  doc = GoodDocument();
  doc["dh_chain"]["links"][2]["d_range"] = {2.0, 1.0};
  ExpectRefused(doc, "dh_chain.links[2].d_range");
}

TEST(MechanismFileTest, RefusesARangeWhoseWidthOverflows) {
  // Each bound is finite, but hi - lo is not: the search's volume shares and bisection
  // turned to inf and NaN, and the search never ended, even under a box limit.
  json doc = GoodDocument();
  doc["dh_chain"]["links"][1]["range"] = {-1e308, 1e308};
  ExpectRefused(doc, "dh_chain.links[1].range");
  EXPECT_THAT(ParseJson(doc).status().message(), HasSubstr("width"));
  doc = GoodDocument();
  doc["dh_chain"]["links"][2]["d_range"] = {-1.7e308, 1.7e308};
  ExpectRefused(doc, "dh_chain.links[2].d_range");
  // As wide as a double allows is still accepted.
  doc = GoodDocument();
  doc["dh_chain"]["links"][1]["range"] = {-8e307, 8e307};
  EXPECT_TRUE(ParseJson(doc).ok());
}

TEST(MechanismFileTest, RefusesASlidingJointWithoutBounds) {
  json doc = GoodDocument();
  doc["dh_chain"]["links"][1].erase("range");
  ExpectRefused(doc, "dh_chain.links[1].range");

  doc = GoodDocument();
  doc["dh_chain"]["links"][2].erase("d_range");
  ExpectRefused(doc, "dh_chain.links[2].d_range");
}

TEST(MechanismFileTest, RefusesADRangeOnALinkWithoutSeparateD) {
  json doc = GoodDocument();
  doc["dh_chain"]["links"][0]["d_range"] = {0.0, 1.0};
  ExpectRefused(doc, "dh_chain.links[0].d_range");
}

TEST(MechanismFileTest, RefusesAnUnknownLinkField) {
  json doc = GoodDocument();
  json& link = doc["dh_chain"]["links"][1];
  link["alhpa"] = link["alpha"];
  link.erase("alpha");
  ExpectRefused(doc, "dh_chain.links[1].alhpa");
}

TEST(MechanismFileTest, RefusesATargetThatIsNotFourByFour) {
  json doc = GoodDocument();
  doc["dh_chain"]["target"].erase(3);  // 3 rows.
  ExpectRefused(doc, "dh_chain.target");

  doc = GoodDocument();
  doc["dh_chain"]["target"][2].erase(3);  // A row with 3 entries.
  ExpectRefused(doc, "dh_chain.target[2]");

  doc = GoodDocument();
  doc["dh_chain"]["target"][1][0] = "0";
  ExpectRefused(doc, "dh_chain.target[1][0]");

  doc = GoodDocument();
  doc["dh_chain"]["target"] = "identiti";
  ExpectRefused(doc, "dh_chain.target");

  doc = GoodDocument();
  doc["dh_chain"]["target"] = 1;
  ExpectRefused(doc, "dh_chain.target");

  doc = GoodDocument();
  doc["dh_chain"].erase("target");
  ExpectRefused(doc, "dh_chain.target");
}

TEST(MechanismFileTest, RefusesATargetWhoseLastRowIsNotHomogeneous) {
  json doc = GoodDocument();
  doc["dh_chain"]["target"][3] = {0.0, 0.0, 0.1, 1.0};
  ExpectRefused(doc, "dh_chain.target[3]");
  doc["dh_chain"]["target"][3] = {0.0, 0.0, 0.0, 2.0};
  ExpectRefused(doc, "dh_chain.target[3]");
}

TEST(MechanismFileTest, RefusesATargetWithAReflection) {
  Eigen::Matrix4d mirrored = ExactTarget();
  mirrored.row(2) *= -1;  // z -> -z: determinant -1.
  mirrored(3, 3) = 1;
  mirrored.row(3) << 0, 0, 0, 1;
  const Eigen::Matrix3d mirrored_rotation = mirrored.topLeftCorner<3, 3>();
  ASSERT_NEAR(mirrored_rotation.determinant(), -1.0, 1e-12);
  json doc = GoodDocument();
  doc["dh_chain"]["target"] = TargetJson(mirrored);
  ExpectRefused(doc, "dh_chain.target");

  Eigen::Matrix4d scaled = ExactTarget();  // Not a rotation, though det > 0.
  scaled.topLeftCorner<3, 3>() *= 2;
  doc["dh_chain"]["target"] = TargetJson(scaled);
  ExpectRefused(doc, "dh_chain.target");

  Eigen::Matrix4d huge = ExactTarget();
  huge.topLeftCorner<3, 3>() *= 1e300;  // The determinant overflows.
  doc["dh_chain"]["target"] = TargetJson(huge);
  ExpectRefused(doc, "dh_chain.target");

  doc["dh_chain"]["target"] = TargetJson(Eigen::Matrix4d::Zero());  // Singular too.
  doc["dh_chain"]["target"][3] = {0.0, 0.0, 0.0, 1.0};
  ExpectRefused(doc, "dh_chain.target");
}

TEST(MechanismFileTest, RefusesInvalidOptions) {
  for (double sigma : {0.0, -1.0}) {
    json doc = GoodDocument();
    doc["options"]["sigma"] = sigma;
    ExpectRefused(doc, "options.sigma");
  }
  for (double rho : {1.0, 1.5, 0.0, -0.5}) {
    json doc = GoodDocument();
    doc["options"]["rho"] = rho;
    ExpectRefused(doc, "options.rho");
  }
  json doc = GoodDocument();
  doc["options"]["sigma"] = "1e-3";
  ExpectRefused(doc, "options.sigma");

  for (const json& boxes : {json(-1), json(2.5), json(1e300), json("10")}) {
    doc = GoodDocument();
    doc["options"]["max_boxes"] = boxes;
    ExpectRefused(doc, "options.max_boxes");
    doc = GoodDocument();
    doc["options"]["max_memory_bytes"] = boxes;
    ExpectRefused(doc, "options.max_memory_bytes");
  }
  doc = GoodDocument();
  doc["options"]["max_memory_bytes"] = 1 << 20;
  ASSERT_TRUE(ParseJson(doc).ok()) << ParseJson(doc).status().message();
  EXPECT_EQ(ParseJson(doc)->solver.max_memory_bytes, 1 << 20);

  for (const json& seconds : {json(-0.5), json("1"), json(true)}) {
    doc = GoodDocument();
    doc["options"]["time_limit_s"] = seconds;
    ExpectRefused(doc, "options.time_limit_s");
  }
  doc = GoodDocument();
  doc["options"]["time_limit_s"] = 2.5;
  ASSERT_TRUE(ParseJson(doc).ok()) << ParseJson(doc).status().message();
  EXPECT_EQ(ParseJson(doc)->solver.time_limit_s, 2.5);

  doc = GoodDocument();
  doc["options"]["redundant_equation"] = 1;
  ExpectRefused(doc, "options.redundant_equation");

  doc = GoodDocument();
  doc["options"]["sgima"] = 0.1;
  ExpectRefused(doc, "options.sgima");

  doc = GoodDocument();
  doc["options"] = json::array();
  ExpectRefused(doc, "options");
}

// Found by bench/fuzz/mechanism_file_fuzzer (minimised): the message began "f.json:: ".
TEST(MechanismFileTest, AFileWithoutAMechanismIsOneLineNamingTheFile) {
  StatusOr<Problem> result = ParseMechanism(
      R"({"format": "constraint-mechanism/1", "source": {"links": []}})", kFile);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().message(), std::string(kFile) +
                                           ": missing \"dh_chain\" or \"bodies\" and \"joints\" "
                                           "(the mechanism)");
}

// Found by bench/fuzz/mechanism_file_fuzzer (minimised): a key with a line break in it
// made the message two lines.
TEST(MechanismFileTest, AKeyWithALineBreakStaysOnOneLine) {
  StatusOr<Problem> unknown = ParseMechanism(
      R"({"format": "constraint-mechanism/1", "a\nb": 1, "dh_chain": {}})", kFile);
  ASSERT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.status().message(),
              HasSubstr(std::string(kFile) + ": a\\nb: unknown field (expected one of: "));
  EXPECT_EQ(unknown.status().message().find('\n'), std::string::npos);
  StatusOr<Problem> malformed =
      ParseMechanism("{\"format\": \"constraint-mechanism/1\", \"a\\nb\" 1}", kFile);
  ASSERT_FALSE(malformed.ok());
  EXPECT_THAT(malformed.status().message(),
              HasSubstr(std::string(kFile) + ": a\\nb: malformed JSON: "));
  EXPECT_EQ(malformed.status().message().find('\n'), std::string::npos);
}

TEST(MechanismFileTest, RefusesTooManyVariables) {
  json doc = GoodDocument();
  json link = doc["dh_chain"]["links"][0];
  doc["dh_chain"]["links"] = json::array();
  for (int i = 0; i < 65; ++i) doc["dh_chain"]["links"].push_back(link);
  ExpectRefused(doc, "dh_chain.links");
}

// ---------------------------------------------------------------------------------------
// Nothing crashes: every prefix of a good file, and every value replaced by every kind of
// JSON value, is either read or refused with one line naming the file.

void ExpectOkOrOneLine(const StatusOr<Problem>& result, const std::string& what) {
  if (result.ok()) return;
  EXPECT_THAT(result.status().message(), HasSubstr(kFile)) << what;
  EXPECT_THAT(result.status().message(), Not(HasSubstr("\n"))) << what;
}

TEST(MechanismFileTest, EveryPrefixIsRefusedCleanly) {
  const std::string text = GoodDocument().dump(1);
  for (size_t n = 0; n < text.size(); ++n) {
    StatusOr<Problem> result = ParseMechanism(text.substr(0, n), kFile);
    EXPECT_FALSE(result.ok()) << n;
    ExpectOkOrOneLine(result, text.substr(0, n));
  }
}

TEST(MechanismFileTest, EveryValueReplacedIsHandled) {
  const json good = GoodDocument();
  const std::vector<json> replacements = {nullptr,          true,  -1,  0,  1e308, -1e308,
                                          "R",              "identity", json::array(),
                                          json::object(),   json::array({1, 2}),
                                          json::array({json::array({1})})};
  const json flat = good.flatten();
  for (const auto& item : flat.items()) {
    std::vector<std::string> pointers = {item.key()};
    const std::string& pointer = item.key();
    // Also each enclosing container.
    for (json::json_pointer p(pointer); !p.empty(); p = p.parent_pointer()) {
      pointers.push_back(p.to_string());
    }
    for (const std::string& where : pointers) {
      for (const json& replacement : replacements) {
        json doc = good;
        doc[json::json_pointer(where)] = replacement;
        ExpectOkOrOneLine(ParseJson(doc), where + " = " + replacement.dump());
      }
    }
  }
}

}  // namespace
}  // namespace constraint
