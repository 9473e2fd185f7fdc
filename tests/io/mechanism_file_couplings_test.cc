// The "couplings" array of the JSON assembly form (README, "Couplings").
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint {
namespace {

std::string GearPair(const std::string& coupling) {
  return R"({"format": "constraint-mechanism/1", "name": "gears",
    "bodies": [{"name": "ground", "fixed": true}, {"name": "pinion"}, {"name": "wheel"}],
    "joints": [
      {"name": "pa", "type": "revolute", "body_a": "ground", "body_b": "pinion"},
      {"name": "pb", "type": "revolute", "body_a": "ground", "frame_a": {"origin": [3, 0, 0]},
       "body_b": "wheel", "value": 0.25}],
    "couplings": [)" + coupling + "]}";
}

TEST(MechanismFileCouplingsTest, ACouplingIsReadWithItsDefaultVariables) {
  const StatusOr<Problem> p = ParseMechanism(
      GearPair(R"({"name": "mesh", "kind": "gear", "joint_a": "pa", "joint_b": "pb", "ratio": -0.5, "offset": 0.1})"),
      "gears.json");
  ASSERT_TRUE(p.ok()) << p.status().message();
  ASSERT_EQ(p->assembly->couplings().size(), 1u);
  const Coupling& c = p->assembly->couplings()[0];
  EXPECT_EQ(c.kind, CouplingKind::kGear);
  EXPECT_EQ(c.variable_a, 0);
  EXPECT_EQ(c.variable_b, 0);
  EXPECT_EQ(c.ratio, -0.5);
  ASSERT_TRUE(c.offset.has_value());
  EXPECT_EQ(*c.offset, 0.1);
}

TEST(MechanismFileCouplingsTest, ErrorsNameTheCouplingAndTheField) {
  const StatusOr<Problem> kind = ParseMechanism(
      GearPair(R"({"name": "mesh", "kind": "worm", "joint_a": "pa", "joint_b": "pb", "ratio": 2})"), "gears.json");
  ASSERT_FALSE(kind.ok());
  EXPECT_EQ(kind.status().message(),
            "gears.json: couplings[0] (mesh).kind: unknown coupling kind \"worm\" (expected gear, belt, "
            "rack_pinion or screw)");
  const StatusOr<Problem> var = ParseMechanism(
      GearPair(R"({"name": "mesh", "kind": "gear", "joint_a": "pa", "variable_a": "d", "joint_b": "pb", "ratio": 2})"),
      "gears.json");
  ASSERT_FALSE(var.ok());
  EXPECT_EQ(var.status().message(),
            "gears.json: couplings[0] (mesh).variable_a: the revolute joint 'pa' has no variable \"d\"");
  const StatusOr<Problem> zero = ParseMechanism(
      GearPair(R"({"name": "mesh", "kind": "gear", "joint_a": "pa", "joint_b": "pb", "ratio": 0})"), "gears.json");
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.status().message(), "gears.json: coupling 'mesh': ratio: expected a finite non-zero number, got 0");
}

}  // namespace
}  // namespace constraint
