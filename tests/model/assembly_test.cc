#include "constraint/model/assembly.h"

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "constraint/model/frame.h"
#include "constraint/model/joint.h"
#include "model/motion_matrices.h"

namespace constraint {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::Mat4;
using testing::MaxAbsDifference;
using testing::Motion;
using testing::RandomRigid;
using testing::RotX;
using testing::RotY;
using testing::RotZ;
using testing::Trans;

constexpr JointType kAllTypes[] = {JointType::kRevolute,  JointType::kPrismatic,
                                   JointType::kCylindrical, JointType::kSpherical,
                                   JointType::kUniversal, JointType::kPlanar,
                                   JointType::kFixed};

Frame MakeFrame(Eigen::Vector3d origin, Eigen::Vector3d x, Eigen::Vector3d z) {
  Frame f;
  f.origin = origin;
  f.x = x;
  f.z = z;
  return f;
}

Frame FrameOf(const Mat4& m) {
  return MakeFrame(m.block<3, 1>(0, 3), m.block<3, 1>(0, 0), m.block<3, 1>(0, 2));
}

// ---------------------------------------------------------------- Frame

TEST(FrameTest, TransformHasColumnsXYZOrigin) {
  const Frame f = MakeFrame({1, 2, 3}, {0, 1, 0}, {1, 0, 0});  // y = z × x = (0, 0, 1)
  Mat4 expected;
  expected << 0, 0, 1, 1,  //
      1, 0, 0, 2,          //
      0, 1, 0, 3,          //
      0, 0, 0, 1;
  EXPECT_EQ(f.Transform(), expected);
  const Eigen::Matrix3d rotation = f.Transform().topLeftCorner<3, 3>();
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-15);
}

TEST(FrameTest, FromTransformInvertsTransform) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 5; ++trial) {
    const Mat4 m = RandomRigid(rng);
    EXPECT_LT(MaxAbsDifference(Frame::FromTransform(m).Transform(), m), 1e-15);
  }
}

TEST(FrameTest, DefectsNameTheAxis) {
  EXPECT_FALSE(FrameDefect(Frame{}).has_value());
  EXPECT_FALSE(FrameDefect(MakeFrame({0, 0, 0}, {5, 0, 0}, {0, 0, 0.1})).has_value());
  const auto zero_z = FrameDefect(MakeFrame({0, 0, 0}, {1, 0, 0}, {0, 0, 0}));
  ASSERT_TRUE(zero_z.has_value());
  EXPECT_THAT(*zero_z, HasSubstr("z"));
  EXPECT_THAT(*zero_z, HasSubstr("zero"));
  const auto zero_x = FrameDefect(MakeFrame({0, 0, 0}, {0, 0, 0}, {0, 0, 1}));
  ASSERT_TRUE(zero_x.has_value());
  EXPECT_THAT(*zero_x, HasSubstr("x"));
  const auto skew = FrameDefect(MakeFrame({0, 0, 0}, {1, 0, 0.01}, {0, 0, 1}));
  ASSERT_TRUE(skew.has_value());
  EXPECT_THAT(*skew, HasSubstr("orthogonal"));
  // Within the tolerance of 1e-6 in the cosine.
  EXPECT_FALSE(FrameDefect(MakeFrame({0, 0, 0}, {1, 0, 1e-8}, {0, 0, 1})).has_value());
  EXPECT_TRUE(FrameDefect(MakeFrame({NAN, 0, 0}, {1, 0, 0}, {0, 0, 1})).has_value());
  EXPECT_TRUE(FrameDefect(MakeFrame({0, 0, 0}, {INFINITY, 0, 0}, {0, 0, 1})).has_value());
}

TEST(FrameTest, HugeAndTinyAxesAreDirectionsToo) {
  // Finite, non-zero axes whose squared norms overflow or underflow a double.
  for (double scale : {1e200, 1e-200}) {
    const Frame f = MakeFrame({0, 0, 0}, {0, scale, 0}, {0, 0, scale});
    EXPECT_FALSE(FrameDefect(f).has_value()) << scale;
    const Frame n = Normalized(f);
    EXPECT_LT((n.x - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15) << scale;
    EXPECT_LT((n.z - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15) << scale;
    // Skew at 45°: not orthogonal, however large.
    EXPECT_TRUE(FrameDefect(MakeFrame({0, 0, 0}, {0, scale, scale}, {0, 0, scale})).has_value())
        << scale;
  }
}

TEST(FrameTest, NormalizedHasUnitOrthogonalAxes) {
  const Frame f = Normalized(MakeFrame({1, 2, 3}, {3, 0, 3e-7}, {0, 0, -2}));
  EXPECT_EQ(f.origin, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(f.z.norm(), 1.0, 1e-15);
  EXPECT_NEAR(f.x.norm(), 1.0, 1e-15);
  EXPECT_NEAR(f.x.dot(f.z), 0.0, 1e-16);
  EXPECT_LT((f.z - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((f.x - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
}

// ---------------------------------------------------------------- Joint

TEST(JointVariablesTest, SuffixesKindsAndAxesFollowTheDesign) {
  struct Expected {
    JointType type;
    std::vector<std::string> suffixes;
  };
  const std::vector<Expected> expected = {
      {JointType::kRevolute, {"theta"}},
      {JointType::kPrismatic, {"d"}},
      {JointType::kCylindrical, {"theta", "d"}},
      {JointType::kSpherical, {"theta1", "theta2", "theta3"}},
      {JointType::kUniversal, {"theta1", "theta2"}},
      {JointType::kPlanar, {"theta", "x", "y"}},
      {JointType::kFixed, {}},
  };
  for (const Expected& e : expected) {
    const auto specs = JointVariables(e.type);
    ASSERT_EQ(specs.size(), e.suffixes.size()) << JointTypeName(e.type);
    ASSERT_EQ(static_cast<int>(specs.size()), testing::VariableCount(e.type));
    for (size_t i = 0; i < specs.size(); ++i) {
      EXPECT_EQ(specs[i].suffix, e.suffixes[i]);
      EXPECT_EQ(specs[i].kind == VariableKind::kLength,
                testing::IsLength(e.type, static_cast<int>(i)))
          << JointTypeName(e.type) << " " << i;
    }
    EXPECT_EQ(ParseJointType(JointTypeName(e.type)), e.type);
  }
  EXPECT_EQ(JointTypeName(JointType::kCylindrical), "cylindrical");
  EXPECT_EQ(JointTypeName(JointType::kUniversal), "universal");
  EXPECT_FALSE(ParseJointType("hinge").has_value());
  EXPECT_FALSE(ParseJointType("").has_value());
  Joint joint;
  joint.name = "wrist";
  joint.type = JointType::kSpherical;
  EXPECT_EQ(JointVariableName(joint, 0), "wrist.theta1");
  EXPECT_EQ(JointVariableName(joint, 2), "wrist.theta3");
}

TEST(JointMotionTest, MatchesTheDesignDefinitions) {
  const double a = 0.7, b = -2.1, c = 2.9;
  using enum JointType;
  EXPECT_LT(MaxAbsDifference(JointMotionMatrix(kRevolute, std::vector{a}), RotZ(a)), 1e-15);
  EXPECT_LT(MaxAbsDifference(JointMotionMatrix(kPrismatic, std::vector{b}), Trans(0, 0, b)), 1e-15);
  EXPECT_LT(MaxAbsDifference(JointMotionMatrix(kCylindrical, std::vector{a, b}),
                             RotZ(a) * Trans(0, 0, b)),
            1e-15);
  EXPECT_LT(MaxAbsDifference(JointMotionMatrix(kUniversal, std::vector{a, b}), RotZ(a) * RotY(b)),
            1e-15);
  EXPECT_LT(MaxAbsDifference(JointMotionMatrix(kSpherical, std::vector{a, b, c}),
                             RotZ(a) * RotY(b) * RotX(c)),
            1e-15);
  EXPECT_LT(MaxAbsDifference(JointMotionMatrix(kPlanar, std::vector{a, b, c}),
                             RotZ(a) * Trans(b, c, 0)),
            1e-15);
  EXPECT_EQ(JointMotionMatrix(kFixed, std::vector<double>{}), Mat4::Identity());
}

TEST(JointMotionTest, RandomValuesOfEveryType) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-3, 3);
  for (JointType type : kAllTypes) {
    for (int trial = 0; trial < 5; ++trial) {
      std::vector<double> q(testing::VariableCount(type));
      for (double& v : q) v = u(rng);
      EXPECT_LT(MaxAbsDifference(JointMotionMatrix(type, q), Motion(type, q)), 1e-14)
          << JointTypeName(type);
    }
  }
}

TEST(JointMotionTest, WrongNumberOfValuesThrows) {
  EXPECT_THROW(JointMotionMatrix(JointType::kRevolute, std::vector<double>{}),
               std::invalid_argument);
  EXPECT_THROW(JointMotionMatrix(JointType::kSpherical, std::vector<double>{1, 2}),
               std::invalid_argument);
  EXPECT_THROW(JointMotionMatrix(JointType::kFixed, std::vector<double>{0}),
               std::invalid_argument);
}

TEST(JointTransformTest, IsFrameAMotionFrameBInverse) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (JointType type : kAllTypes) {
    for (int trial = 0; trial < 4; ++trial) {
      const Mat4 fa = RandomRigid(rng), fb = RandomRigid(rng);
      Joint joint;
      joint.type = type;
      joint.frame_a = FrameOf(fa);
      joint.frame_b = FrameOf(fb);
      std::vector<double> q(testing::VariableCount(type));
      for (double& v : q) v = u(rng);
      const Mat4 expected = fa * Motion(type, q) * fb.inverse();
      EXPECT_LT(MaxAbsDifference(JointTransform(joint, q), expected), 1e-14)
          << JointTypeName(type);
      // At q = 0 the frames coincide: X_a F_a = X_b F_b with X_a = I.
      const std::vector<double> zero(q.size(), 0.0);
      EXPECT_LT(MaxAbsDifference(JointTransform(joint, zero) * fb, fa), 1e-14);
    }
  }
}

// ---------------------------------------------------------------- AssemblyBuilder

Joint Revolute(std::string name, std::string a, std::string b) {
  Joint j;
  j.name = std::move(name);
  j.type = JointType::kRevolute;
  j.body_a = std::move(a);
  j.body_b = std::move(b);
  return j;
}

AssemblyBuilder FourBodies() {
  AssemblyBuilder builder;
  builder.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"coupler"}).AddBody({"rocker"});
  return builder;
}

// The builder's error for the single joint `joint` added to the four bodies.
std::string ErrorFor(const Joint& joint) {
  AssemblyBuilder builder = FourBodies();
  builder.AddJoint(Revolute("pin1", "ground", "crank")).AddJoint(joint);
  const StatusOr<Assembly> built = builder.Build();
  EXPECT_FALSE(built.ok()) << "expected an error for joint '" << joint.name << "'";
  if (built.ok()) return "";
  EXPECT_THAT(built.status().message(), Not(HasSubstr("\n")));
  return built.status().message();
}

TEST(AssemblyBuilderTest, BuildsAValidFourBar) {
  AssemblyBuilder builder = FourBodies();
  builder.AddJoint(Revolute("A", "ground", "crank"))
      .AddJoint(Revolute("B", "crank", "coupler"))
      .AddJoint(Revolute("C", "rocker", "coupler"))
      .AddJoint(Revolute("D", "ground", "rocker"));
  const StatusOr<Assembly> built = builder.Build();
  ASSERT_TRUE(built.ok()) << built.status().message();
  const Assembly& assembly = *built;
  ASSERT_EQ(assembly.bodies().size(), 4u);
  ASSERT_EQ(assembly.joints().size(), 4u);
  EXPECT_EQ(assembly.FindBody("coupler"), 2);
  EXPECT_EQ(assembly.FindBody("nothing"), std::nullopt);
  EXPECT_EQ(assembly.FindJoint("C"), 2);
  EXPECT_EQ(assembly.FindJoint("E"), std::nullopt);
  EXPECT_EQ(assembly.BodyA(2), 3);
  EXPECT_EQ(assembly.BodyB(2), 2);
  EXPECT_TRUE(assembly.bodies()[0].fixed);
  EXPECT_FALSE(assembly.bodies()[1].fixed);
  // Settings are filled in, one per variable.
  for (const Joint& j : assembly.joints()) EXPECT_EQ(j.variables.size(), 1u);
}

TEST(AssemblyTest, DriveChecksTheValueAsBuildDoesAndChangesNothingOnError) {
  AssemblyBuilder builder = FourBodies();
  Joint limited = Revolute("A", "ground", "crank");
  limited.variables = {{.range = Range{-0.5, 0.5}}};
  builder.AddJoint(limited)
      .AddJoint(Revolute("B", "crank", "coupler"))
      .AddJoint(Revolute("C", "rocker", "coupler"))
      .AddJoint(Revolute("D", "ground", "rocker"));
  StatusOr<Assembly> built = builder.Build();
  ASSERT_TRUE(built.ok()) << built.status().message();
  Assembly& assembly = *built;
  EXPECT_TRUE(assembly.Drive(0, 0, 0.25).ok());
  EXPECT_EQ(assembly.joints()[0].setting(0).value, 0.25);
  EXPECT_TRUE(assembly.Drive(0, 0, 0.25 + 2 * std::numbers::pi).ok());  // modulo a turn
  const Status outside = assembly.Drive(0, 0, 1.0);
  EXPECT_EQ(outside.message(), "joint 'A': value: 1 is outside the range [-0.5, 0.5] (modulo one turn)");
  EXPECT_EQ(assembly.joints()[0].setting(0).value, 0.25 + 2 * std::numbers::pi);
  EXPECT_EQ(assembly.Drive(1, 0, std::nan("")).message(), "joint 'B': value: expected a finite number");
  EXPECT_FALSE(assembly.joints()[1].setting(0).value.has_value());
  EXPECT_FALSE(assembly.Drive(4, 0, 0.0).ok());
  EXPECT_FALSE(assembly.Drive(1, 1, 0.0).ok());
}

TEST(AssemblyBuilderTest, StoresFramesNormalized) {
  Joint j = Revolute("pin2", "crank", "coupler");
  j.frame_a = MakeFrame({1, 0, 0}, {0, 4, 0}, {0, 0, 2.5});
  j.frame_b = MakeFrame({0, 1, 0}, {0.5, 0, 5e-8}, {0, 0, -0.2});  // x slightly skew
  AssemblyBuilder builder = FourBodies();
  builder.AddJoint(j);
  const StatusOr<Assembly> built = builder.Build();
  ASSERT_TRUE(built.ok()) << built.status().message();
  const Joint& stored = built->joints()[0];
  for (const Frame* f : {&stored.frame_a, &stored.frame_b}) {
    EXPECT_NEAR(f->x.norm(), 1.0, 1e-15);
    EXPECT_NEAR(f->z.norm(), 1.0, 1e-15);
    EXPECT_NEAR(f->x.dot(f->z), 0.0, 1e-16);
    const Mat4 m = f->Transform();
    EXPECT_LT((m.topLeftCorner<3, 3>().transpose() * m.topLeftCorner<3, 3>() -
               Eigen::Matrix3d::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15);
  }
  EXPECT_LT((stored.frame_a.x - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT((stored.frame_a.z - Eigen::Vector3d(0, 0, 1)).norm(), 1e-15);
  EXPECT_EQ(stored.frame_a.origin, Eigen::Vector3d(1, 0, 0));
  EXPECT_LT((stored.frame_b.z - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((stored.frame_b.x - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
}

TEST(AssemblyBuilderTest, DuplicateBodyName) {
  AssemblyBuilder builder = FourBodies();
  builder.AddBody({"crank"});
  const StatusOr<Assembly> built = builder.Build();
  ASSERT_FALSE(built.ok());
  EXPECT_THAT(built.status().message(), HasSubstr("body 'crank'"));
  EXPECT_THAT(built.status().message(), HasSubstr("name"));
}

TEST(AssemblyBuilderTest, EmptyNamesAndNoBodies) {
  EXPECT_FALSE(AssemblyBuilder().Build().ok());
  AssemblyBuilder unnamed = FourBodies();
  unnamed.AddBody({""});
  ASSERT_FALSE(unnamed.Build().ok());
  EXPECT_THAT(unnamed.Build().status().message(), HasSubstr("name"));
  EXPECT_THAT(ErrorFor(Revolute("", "crank", "coupler")), HasSubstr("name"));
}

TEST(AssemblyBuilderTest, DuplicateJointName) {
  const std::string message = ErrorFor(Revolute("pin1", "crank", "coupler"));
  EXPECT_THAT(message, HasSubstr("joint 'pin1'"));
  EXPECT_THAT(message, HasSubstr("name"));
}

TEST(AssemblyBuilderTest, UnknownBodies) {
  std::string message = ErrorFor(Revolute("pin2", "crnak", "coupler"));
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("body_a"));
  EXPECT_THAT(message, HasSubstr("'crnak'"));
  message = ErrorFor(Revolute("pin2", "crank", "coupelr"));
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("body_b"));
  EXPECT_THAT(message, HasSubstr("'coupelr'"));
}

TEST(AssemblyBuilderTest, JointFromABodyToItself) {
  const std::string message = ErrorFor(Revolute("pin2", "coupler", "coupler"));
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("body_b"));
  EXPECT_THAT(message, HasSubstr("'coupler'"));
}

TEST(AssemblyBuilderTest, TwoFixedBodiesMayBeJoined) {
  AssemblyBuilder builder;
  builder.AddBody({"base", true}).AddBody({"table", true});
  Joint bolt;
  bolt.name = "bolt";
  bolt.type = JointType::kFixed;
  bolt.body_a = "base";
  bolt.body_b = "table";
  builder.AddJoint(bolt);
  EXPECT_TRUE(builder.Build().ok());
}

TEST(AssemblyBuilderTest, BadFrames) {
  Joint j = Revolute("pin2", "crank", "coupler");
  j.frame_a.z = Eigen::Vector3d::Zero();
  std::string message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("frame_a.z"));

  j = Revolute("pin2", "crank", "coupler");
  j.frame_b.x = Eigen::Vector3d::Zero();
  message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("frame_b.x"));

  j = Revolute("pin2", "crank", "coupler");
  j.frame_b.x = Eigen::Vector3d(1, 0, 0.5);
  message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("frame_b.x"));
  EXPECT_THAT(message, HasSubstr("orthogonal"));

  j = Revolute("pin2", "crank", "coupler");
  j.frame_a.origin = Eigen::Vector3d(0, NAN, 0);
  message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("frame_a.origin"));
}

TEST(AssemblyBuilderTest, RangeLoAboveHi) {
  Joint j = Revolute("pin2", "crank", "coupler");
  j.variables = {{Range{1.0, -1.0}, std::nullopt}};
  std::string message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("range"));
  EXPECT_THAT(message, HasSubstr("lo > hi"));

  j.type = JointType::kCylindrical;  // the field names the variable
  j.variables = {{Range{-1, 1}, std::nullopt}, {Range{2, 1}, std::nullopt}};
  message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'pin2'"));
  EXPECT_THAT(message, HasSubstr("range.d"));

  j.variables = {{Range{-1, 1}, std::nullopt}, {Range{-INFINITY, 1}, std::nullopt}};
  EXPECT_THAT(ErrorFor(j), HasSubstr("range.d"));
}

TEST(AssemblyBuilderTest, LengthVariablesNeedARangeOrAValue) {
  Joint j = Revolute("slide", "crank", "coupler");
  j.type = JointType::kPrismatic;
  std::string message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'slide'"));
  EXPECT_THAT(message, HasSubstr("range"));

  j.type = JointType::kPlanar;  // x and y are lengths
  j.variables = {{}, {Range{-1, 1}, std::nullopt}, {}};
  message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'slide'"));
  EXPECT_THAT(message, HasSubstr("range.y"));

  // A range or a driven value is enough; an angle needs neither.
  AssemblyBuilder builder = FourBodies();
  j.variables = {{}, {Range{-1, 1}, std::nullopt}, {std::nullopt, 0.25}};
  builder.AddJoint(j);
  Joint slide = Revolute("slide2", "ground", "rocker");
  slide.type = JointType::kPrismatic;
  slide.variables = {{std::nullopt, 2.0}};
  builder.AddJoint(slide);
  const StatusOr<Assembly> built = builder.Build();
  ASSERT_TRUE(built.ok()) << built.status().message();
  EXPECT_EQ(built->joints()[0].setting(2).value, 0.25);
}

TEST(AssemblyBuilderTest, DrivenValueOutsideItsRange) {
  Joint j = Revolute("slide", "crank", "coupler");
  j.type = JointType::kPrismatic;
  j.variables = {{Range{0, 1}, 1.5}};
  std::string message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'slide'"));
  EXPECT_THAT(message, HasSubstr("value"));

  // Angles compare modulo one turn.
  j.type = JointType::kRevolute;
  j.variables = {{Range{0, 1}, 1.5}};
  message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'slide'"));
  EXPECT_THAT(message, HasSubstr("value"));
  for (double inside : {0.5 - 2 * std::numbers::pi, 0.0, 1.0, 1.0 + 2 * std::numbers::pi}) {
    AssemblyBuilder builder = FourBodies();
    j.variables = {{Range{0, 1}, inside}};
    builder.AddJoint(j);
    EXPECT_TRUE(builder.Build().ok()) << builder.Build().status().message();
  }
  for (double outside : {-0.1, 1.1 + 4 * std::numbers::pi}) {
    j.variables = {{Range{0, 1}, outside}};
    EXPECT_THAT(ErrorFor(j), HasSubstr("value")) << outside;
  }
  {
    AssemblyBuilder builder = FourBodies();  // a whole turn holds every angle
    j.variables = {{Range{-std::numbers::pi, std::numbers::pi}, 10.0}};
    builder.AddJoint(j);
    EXPECT_TRUE(builder.Build().ok());
  }
  // The field names the variable of a joint with several.
  j.type = JointType::kUniversal;
  j.variables.assign(2, JointVariableSetting{});
  j.variables[1] = {Range{-1, 1}, 2.0};
  EXPECT_THAT(ErrorFor(j), HasSubstr("value.theta2"));

  j.type = JointType::kRevolute;
  j.variables = {{std::nullopt, NAN}};
  EXPECT_THAT(ErrorFor(j), HasSubstr("value"));
}

TEST(AssemblyBuilderTest, WrongNumberOfVariableSettings) {
  Joint j = Revolute("ball", "crank", "coupler");
  j.type = JointType::kSpherical;
  j.variables.resize(2);
  std::string message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'ball'"));
  EXPECT_THAT(message, HasSubstr("variables"));

  j.type = JointType::kFixed;
  j.variables.resize(1);
  message = ErrorFor(j);
  EXPECT_THAT(message, HasSubstr("joint 'ball'"));
  EXPECT_THAT(message, HasSubstr("variables"));
}

}  // namespace
}  // namespace constraint
