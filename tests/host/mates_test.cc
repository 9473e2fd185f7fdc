// CAD mates become lower pairs whose frames coincide where the mate's features do.
#include "constraint/host/mates.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "constraint/model/assembly.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint {
namespace {

using ::testing::HasSubstr;

MateFeature Axis(const std::string& part, Eigen::Vector3d point, Eigen::Vector3d direction) {
  return {part, point, direction, std::nullopt};
}

TEST(MatesTest, EachMateKindIsItsLowerPair) {
  const std::pair<MateKind, JointType> kinds[] = {
      {MateKind::kConcentricCoincident, JointType::kRevolute},
      {MateKind::kConcentric, JointType::kCylindrical},
      {MateKind::kCoincidentPlanes, JointType::kPlanar},
      {MateKind::kBall, JointType::kSpherical}};
  for (const auto& [kind, type] : kinds) {
    Mate m{"m", kind, Axis("p", {1, 2, 3}, {0, 0, 2}), Axis("q", {0, 0, 0}, {0, 1, 0})};
    StatusOr<Joint> j = JointFromMate(m);
    ASSERT_TRUE(j.ok()) << j.status().message();
    EXPECT_EQ(j->type, type);
    EXPECT_EQ(j->frame_a.origin, Eigen::Vector3d(1, 2, 3));
    EXPECT_NEAR((j->frame_a.z - Eigen::Vector3d(0, 0, 1)).norm(), 0.0, 1e-15);
    // Touching planes face each other: B's normal is reversed so the frames coincide.
    const double sign = kind == MateKind::kCoincidentPlanes ? -1.0 : 1.0;
    EXPECT_NEAR((j->frame_b.z - sign * Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(j->frame_a.x.dot(j->frame_a.z), 0.0, 1e-15);
  }
}

TEST(MatesTest, SliderAndFastenedNeedReferenceDirections) {
  Mate m{"rail", MateKind::kSlider, Axis("p", {0, 0, 0}, {1, 0, 0}), Axis("q", {0, 0, 0}, {1, 0, 0})};
  StatusOr<Joint> j = JointFromMate(m);
  ASSERT_FALSE(j.ok());
  EXPECT_THAT(j.status().message(), HasSubstr("mate 'rail'"));
  m.a.reference = Eigen::Vector3d(0, 1, 0);
  m.b.reference = Eigen::Vector3d(1, 1, 0);  // not orthogonal: made orthogonal to the axis
  j = JointFromMate(m);
  ASSERT_TRUE(j.ok()) << j.status().message();
  EXPECT_EQ(j->type, JointType::kPrismatic);
  EXPECT_NEAR((j->frame_b.x - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-15);
  m.b.reference = Eigen::Vector3d(2, 0, 0);
  EXPECT_THAT(JointFromMate(m).status().message(), HasSubstr("b.reference: parallel"));
  m.b.direction = Eigen::Vector3d::Zero();
  EXPECT_THAT(JointFromMate(m).status().message(), HasSubstr("b.direction"));
}

// A slider-crank described by mates, as a CAD tool has it, solves to the two modes of
// the slider-crank, checked against the closed form.
TEST(MatesTest, ASliderCrankFromMatesSolves) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ(), x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Mate mates[] = {
      {"A", MateKind::kConcentricCoincident, Axis("ground", {0, 0, 0}, z), Axis("crank", {0, 0, 0}, z)},
      {"B", MateKind::kConcentricCoincident, Axis("crank", {1, 0, 0}, z), Axis("rod", {0, 0, 0}, z)},
      {"C", MateKind::kConcentricCoincident, Axis("rod", {3, 0, 0}, z), Axis("slider", {0, 0, 0}, z)},
      {"S", MateKind::kSlider, {"ground", {0, 0, 0}, x, y}, {"slider", {0, 0, 0}, x, y}}};
  AssemblyBuilder builder;
  builder.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"rod"}).AddBody({"slider"});
  for (const Mate& m : mates) {
    StatusOr<Joint> j = JointFromMate(m);
    ASSERT_TRUE(j.ok()) << j.status().message();
    if (m.name == "A") j->variables = {{.value = 0.7}};
    if (m.name == "S") j->variables = {{.range = Range{-5, 5}}};
    builder.AddJoint(*j);
  }
  StatusOr<Assembly> assembly = builder.Build();
  ASSERT_TRUE(assembly.ok()) << assembly.status().message();
  StatusOr<SolveReport> r = SolveAssembly(*assembly, SolverOptions{});
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->assembly->configurations.size(), 2u);
  const double root = std::sqrt(9 - std::sin(0.7) * std::sin(0.7));
  std::vector<double> xs;
  for (const AssemblyConfiguration& c : r->assembly->configurations) xs.push_back(c.poses[3](0, 3));
  std::sort(xs.begin(), xs.end());
  EXPECT_NEAR(xs[0], std::cos(0.7) - root, 1e-9);
  EXPECT_NEAR(xs[1], std::cos(0.7) + root, 1e-9);
}

}  // namespace
}  // namespace constraint
