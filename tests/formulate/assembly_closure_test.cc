#include "constraint/formulate/assembly_closure.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/algebra/dual_quaternion.h"
#include "constraint/formulate/cyclic_permutation.h"
#include "constraint/system/loop_closure.h"
#include "model/motion_matrices.h"

namespace constraint {
namespace {

using testing::IsLength;
using testing::Mat4;
using testing::MaxAbsDifference;
using testing::Motion;
using testing::RandomRigid;
using testing::RigidInverse;
using testing::RotZ;
using testing::Trans;
using testing::VariableCount;

constexpr double kPi = std::numbers::pi;
constexpr JointType kAllTypes[] = {JointType::kRevolute,  JointType::kPrismatic,
                                   JointType::kCylindrical, JointType::kSpherical,
                                   JointType::kUniversal, JointType::kPlanar,
                                   JointType::kFixed};

// The README's variable names, "<joint>.<suffix>".
std::vector<std::string> Suffixes(JointType type) {
  switch (type) {
    case JointType::kRevolute: return {"theta"};
    case JointType::kPrismatic: return {"d"};
    case JointType::kCylindrical: return {"theta", "d"};
    case JointType::kUniversal: return {"theta1", "theta2"};
    case JointType::kSpherical: return {"theta1", "theta2", "theta3"};
    case JointType::kPlanar: return {"theta", "x", "y"};
    case JointType::kFixed: return {};
  }
  return {};
}

// The test's own model of an assembly at a known configuration q*: every joint's exact
// frames and values, and every body's pose, computed with plain 4×4 matrices.
class KnownAssembly {
 public:
  explicit KnownAssembly(std::mt19937* rng) : rng_(rng) {}

  // A body; its pose is the identity until a joint to it sets it (the ground, or the
  // root of a free-floating part).
  void AddBody(const std::string& name, bool fixed = false) {
    builder_.AddBody({name, fixed});
    body_names_.push_back(name);
    pose_[name] = Mat4::Identity();
  }

  // A joint of `type` at random values from `from` (pose known) to the new body `to`;
  // `reversed` defines it the other way round (body_a = to).
  void Link(const std::string& name, JointType type, const std::string& from,
            const std::string& to, bool reversed, std::vector<double> q = {}) {
    AddBody(to);
    std::uniform_real_distribution<double> angle(-kPi + 0.01, kPi - 0.01), length(-1.5, 1.5);
    std::vector<JointVariableSetting> settings;
    if (q.empty()) {
      for (int i = 0; i < VariableCount(type); ++i) q.push_back(IsLength(type, i) ? length(*rng_) : angle(*rng_));
    }
    for (int i = 0; i < VariableCount(type); ++i) {
      JointVariableSetting s;
      const int pick = std::uniform_int_distribution<int>(0, 2)(*rng_);
      if (IsLength(type, i)) {
        s.range = Range{-2, 2};
      } else if (pick == 1) {
        s.range = Range{-kPi, kPi};
      } else if (pick == 2) {
        s.range = Range{q[i] - 1, q[i] + 1};
      }
      settings.push_back(s);
    }
    const Mat4 fa = RandomRigid(*rng_), fb = RandomRigid(*rng_);
    const Mat4 relative = fa * Motion(type, q) * RigidInverse(fb);
    pose_[to] = reversed ? pose_.at(from) * RigidInverse(relative) : pose_.at(from) * relative;
    AddJoint(name, type, reversed ? to : from, reversed ? from : to, fa, fb, q, settings);
  }

  // A fixed joint from `a` to `b` (both poses known), with frame_b computed to close.
  void Close(const std::string& name, const std::string& a, const std::string& b) {
    const Mat4 fa = RandomRigid(*rng_);
    const Mat4 fb = RigidInverse(pose_.at(b)) * pose_.at(a) * fa;
    AddJoint(name, JointType::kFixed, a, b, fa, fb, {}, {});
  }

  // Makes variable `index` of joint `name` driven at its value q*.
  void Drive(const std::string& name, int index) {
    for (size_t j = 0; j < joints_.size(); ++j) {
      if (joints_[j].name != name) continue;
      joints_[j].variables[index].value = q_[j][index];
      return;
    }
    ADD_FAILURE() << "no joint " << name;
  }

  Assembly Build() const {
    AssemblyBuilder builder = builder_;
    for (const Joint& j : joints_) builder.AddJoint(j);
    StatusOr<Assembly> built = builder.Build();
    EXPECT_TRUE(built.ok()) << built.status().message();
    return std::move(built).value();
  }

  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<std::vector<double>>& q() const { return q_; }
  const Mat4& pose(const std::string& body) const { return pose_.at(body); }
  const std::vector<std::string>& body_names() const { return body_names_; }

  // Values of every joint variable by name: q* with the listed joints' values replaced.
  std::map<std::string, double> Values(const std::vector<std::vector<double>>& q) const {
    std::map<std::string, double> values;
    for (size_t j = 0; j < joints_.size(); ++j) {
      const std::vector<std::string> suffixes = Suffixes(joints_[j].type);
      for (size_t i = 0; i < suffixes.size(); ++i) values[joints_[j].name + "." + suffixes[i]] = q[j][i];
    }
    return values;
  }

  // Random values, keeping driven ones at their values.
  std::vector<std::vector<double>> RandomQ() const {
    std::uniform_real_distribution<double> angle(-kPi, kPi), length(-2, 2);
    std::vector<std::vector<double>> q = q_;
    for (size_t j = 0; j < joints_.size(); ++j) {
      for (size_t i = 0; i < q[j].size(); ++i) {
        if (joints_[j].variables[i].value) continue;
        q[j][i] = IsLength(joints_[j].type, static_cast<int>(i)) ? length(*rng_) : angle(*rng_);
      }
    }
    return q;
  }

  // The relative transform of a joint step at values q, from the test's exact frames.
  Mat4 StepMatrix(const JointStep& step, const std::vector<std::vector<double>>& q) const {
    const Mat4 m = fa_[step.joint] * Motion(joints_[step.joint].type, q[step.joint]) *
                   RigidInverse(fb_[step.joint]);
    return step.forward ? m : RigidInverse(m);
  }

  Mat4 LoopMatrix(const Loop& loop, const std::vector<std::vector<double>>& q) const {
    Mat4 product = Mat4::Identity();
    for (const JointStep& s : loop.steps) product = product * StepMatrix(s, q);
    return product;
  }
  // The loop product as the formulation writes it: conjugated by the frame its first step
  // starts from (F₀⁻¹ · Π · F₀), which is the identity exactly when Π is.
  Mat4 ConjugatedLoopMatrix(const Loop& loop, const std::vector<std::vector<double>>& q) const {
    const JointStep& s = loop.steps.front();
    const Mat4& f0 = s.forward ? fa_[s.joint] : fb_[s.joint];
    return RigidInverse(f0) * LoopMatrix(loop, q) * f0;
  }

 private:
  // The frames are handed to the builder with rescaled axes: it must normalize them.
  void AddJoint(const std::string& name, JointType type, const std::string& a,
                const std::string& b, const Mat4& fa, const Mat4& fb, std::vector<double> q,
                std::vector<JointVariableSetting> settings) {
    std::uniform_real_distribution<double> scale(0.5, 2.0);
    auto frame = [&](const Mat4& m) {
      Frame f;
      f.origin = m.block<3, 1>(0, 3);
      f.x = scale(*rng_) * m.block<3, 1>(0, 0);
      f.z = scale(*rng_) * m.block<3, 1>(0, 2);
      return f;
    };
    Joint j;
    j.name = name;
    j.type = type;
    j.body_a = a;
    j.frame_a = frame(fa);
    j.body_b = b;
    j.frame_b = frame(fb);
    j.variables = std::move(settings);
    joints_.push_back(j);
    fa_.push_back(fa);
    fb_.push_back(fb);
    q_.push_back(std::move(q));
  }

  std::mt19937* rng_;
  AssemblyBuilder builder_;
  std::vector<std::string> body_names_;
  std::map<std::string, Mat4> pose_;
  std::vector<Joint> joints_;
  std::vector<Mat4> fa_, fb_;
  std::vector<std::vector<double>> q_;
};

// A chain from `from` through new bodies <prefix>1, <prefix>2… by joints of `types`,
// random ones defined backwards, closed onto `to` by a fixed joint (defined either way).
void AddChain(KnownAssembly* known, std::mt19937& rng, const std::string& prefix,
              const std::vector<JointType>& types, const std::string& from, const std::string& to) {
  std::bernoulli_distribution coin(0.5);
  std::string at = from;
  for (size_t i = 0; i < types.size(); ++i) {
    const std::string body = prefix + std::to_string(i + 1);
    known->Link(prefix + "j" + std::to_string(i + 1), types[i], at, body, coin(rng));
    at = body;
  }
  if (coin(rng)) {
    known->Close(prefix + "close", at, to);
  } else {
    known->Close(prefix + "close", to, at);
  }
}

// The system's point for joint values: chart coordinates t = tan(θ/2) (near chart for
// |θ| ≤ π/2, else t' = tan((θ − π)/2) in the far chart) and lengths as they are.
struct SystemPoint {
  std::vector<double> x;         // chart coordinates
  std::vector<double> unknowns;  // joint space (radians, lengths)
  Monomial far = 0;
};

SystemPoint PointOf(const EquationSystem& system, const std::map<std::string, double>& values) {
  SystemPoint p;
  for (int i = 0; i < system.num_variables(); ++i) {
    const Variable& v = system.variables()[i];
    const auto it = values.find(v.name);
    if (it == values.end()) {
      ADD_FAILURE() << "the system has a variable '" << v.name << "' the assembly does not";
      p.x.push_back(0), p.unknowns.push_back(0);
      continue;
    }
    p.unknowns.push_back(it->second);
    if (v.kind == VariableKind::kLength) {
      p.x.push_back(it->second / v.scale);  // lengths are searched in the system's unit
      continue;
    }
    const double theta = std::remainder(it->second, 2 * kPi);
    if (std::abs(theta) <= kPi / 2) {
      p.x.push_back(std::tan(theta / 2));
    } else {
      p.far |= Monomial{1} << i;
      p.x.push_back(std::tan(std::remainder(theta - kPi, 2 * kPi) / 2));
    }
  }
  return p;
}

// Largest |f(x)| relative to the magnitudes summed to form f, over all equations.
double RelativeResidual(const EquationSystem& system, const SystemPoint& p) {
  std::vector<double> abs_x(p.x.size());
  for (size_t i = 0; i < p.x.size(); ++i) abs_x[i] = std::abs(p.x[i]);
  double worst = 0;
  for (int e = 0; e < system.num_equations(); ++e) {
    const double value = system.ChartPolynomial(e, p.far).Evaluate(p.x);
    const double scale = system.ChartMagnitudes(e, p.far).Evaluate(abs_x);
    worst = std::max(worst, std::abs(value) / scale);
  }
  return worst;
}

Mat4 NormalizedTransform(DualQuaternion<double> g) {
  const double n = std::sqrt(g.real.w * g.real.w + g.real.x * g.real.x + g.real.y * g.real.y +
                             g.real.z * g.real.z);
  for (Quaternion<double>* q : {&g.real, &g.dual}) q->w /= n, q->x /= n, q->y /= n, q->z /= n;
  return TransformFromDualQuaternion(g);
}

// The variables of every joint, expected in joint order with the README's names.
void ExpectVariables(const AssemblyFormulation& f, const KnownAssembly& known) {
  std::vector<std::string> names;
  for (const Joint& j : known.joints()) {
    for (const std::string& s : Suffixes(j.type)) names.push_back(j.name + "." + s);
  }
  ASSERT_EQ(f.joint_variables().size(), names.size());
  int unknowns = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    const JointVariableInfo& info = f.joint_variables()[i];
    EXPECT_EQ(info.name, names[i]);
    const Joint& joint = known.joints()[info.joint];
    EXPECT_EQ(info.kind == VariableKind::kLength, IsLength(joint.type, info.index));
    const bool driven = joint.variables[info.index].value.has_value();
    if (driven) {
      EXPECT_EQ(info.role, VariableRole::kDriven) << info.name;
      EXPECT_EQ(info.value, *joint.variables[info.index].value);
    }
    if (info.role == VariableRole::kUnknown) {
      ASSERT_GE(info.unknown, 0);
      ASSERT_LT(info.unknown, f.system().num_variables());
      EXPECT_EQ(f.system().variables()[info.unknown].name, info.name);
      ++unknowns;
    }
  }
  EXPECT_EQ(unknowns, f.system().num_variables());
  for (const Variable& v : f.system().variables()) {
    if (v.kind == VariableKind::kLength) {
      EXPECT_EQ(v.range.lo, -2.0) << v.name;  // the joint's range
      EXPECT_EQ(v.range.hi, 2.0) << v.name;
    }
  }
}

// Checks (a)–(c) of a formulation of `known` at its configuration q*.
void ExpectClosesAtKnownConfiguration(const AssemblyFormulation& f, const KnownAssembly& known) {
  ExpectVariables(f, known);
  const EquationSystem& system = f.system();
  ASSERT_GT(system.num_equations(), 0);
  const SystemPoint star = PointOf(system, known.Values(known.q()));

  // (a) Every equation vanishes at q*, and so does every loop product's non-scalar part.
  EXPECT_LT(RelativeResidual(system, star), 1e-12);
  for (const LoopClosure& loop : system.loops()) {
    const DualQuaternion<double> g = loop.Evaluate<double>(star.x, star.far);
    for (int c = 1; c < 8; ++c) EXPECT_LT(std::abs(g.component(c)), 1e-9 * std::abs(g.component(0)));
  }
  // …and not at a point nearby (six orders above the residual at q*).
  SystemPoint off = star;
  for (double& x : off.x) x += 0.03;
  EXPECT_GT(RelativeResidual(system, off), 1e-6);

  // (b) At random values the loop products are the test's matrix products, and the
  // matrix residual is theirs.
  for (int trial = 0; trial < 3; ++trial) {
    const std::vector<std::vector<double>> q = known.RandomQ();
    const SystemPoint p = PointOf(system, known.Values(q));
    double residual = 0;
    for (size_t l = 0; l < f.loops().loops.size(); ++l) {
      const Mat4 expected = known.LoopMatrix(f.loops().loops[l], q);
      Mat4 product = NormalizedTransform(system.loops()[l].Evaluate<double>(p.x, p.far));
      product.topRightCorner<3, 1>() *= system.length_unit();  // back to the file's units
      EXPECT_LT(MaxAbsDifference(product, known.ConjugatedLoopMatrix(f.loops().loops[l], q)), 1e-9)
          << "loop " << l;
      if (static_cast<int>(l) < f.loops().independent) {
        residual = std::max(residual, MaxAbsDifference(expected, Mat4::Identity()));
      }
    }
    EXPECT_NEAR(f.ClosureResidual(p.unknowns), residual, 1e-12);
  }

  // (c) The matrix residual and the poses.
  EXPECT_LT(f.ClosureResidual(star.unknowns), 1e-12);
  const std::vector<double> values = f.JointValues(star.unknowns);
  ASSERT_EQ(values.size(), f.joint_variables().size());
  const std::map<std::string, double> expected = known.Values(known.q());
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(values[i], expected.at(f.joint_variables()[i].name)) << f.joint_variables()[i].name;
  }
  const std::vector<Mat4> poses = f.BodyPoses(star.unknowns);
  ASSERT_EQ(poses.size(), known.body_names().size());
  for (size_t b = 0; b < poses.size(); ++b) {
    EXPECT_LT(MaxAbsDifference(poses[b], known.pose(known.body_names()[b])), 1e-10)
        << known.body_names()[b];
  }
}

int BackwardSteps(const LoopSet& set) {
  int n = 0;
  for (const Loop& loop : set.loops) {
    for (const JointStep& s : loop.steps) n += !s.forward;
  }
  return n;
}

KnownAssembly SingleLoop(std::mt19937& rng) {
  KnownAssembly known(&rng);
  known.AddBody("ground", true);
  std::vector<JointType> types(std::begin(kAllTypes), std::end(kAllTypes));
  std::shuffle(types.begin(), types.end(), rng);
  AddChain(&known, rng, "b", types, "ground", "ground");
  return known;
}

KnownAssembly TwoLoops(std::mt19937& rng) {
  KnownAssembly known(&rng);
  known.AddBody("ground", true);
  std::vector<JointType> types(std::begin(kAllTypes), std::end(kAllTypes));
  std::shuffle(types.begin(), types.end(), rng);
  AddChain(&known, rng, "b", {types[0], types[1], types[2], types[3]}, "ground", "ground");
  // The second chain leaves the first loop at b2 and returns to the ground or to b4.
  AddChain(&known, rng, "c", {types[4], types[5], types[6], JointType::kRevolute}, "b2",
           std::bernoulli_distribution(0.5)(rng) ? "ground" : "b4");
  return known;
}

TEST(AssemblyFormulationTest, SingleLoopOfEveryJointTypeClosesAtItsConfiguration) {
  std::mt19937 rng(21);
  int backward = 0;
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const KnownAssembly known = SingleLoop(rng);
    const AssemblyFormulation f(known.Build());
    EXPECT_EQ(f.loops().independent, 1);
    EXPECT_EQ(f.loops().loops[0].steps.size(), 8u);
    EXPECT_EQ(f.system().num_variables(), 12);  // 1 + 1 + 2 + 3 + 2 + 3 + 0
    EXPECT_EQ(f.num_loop_products(), 1);
    EXPECT_EQ(f.system().primary_equations().size(), 6u);
    EXPECT_EQ(f.system().num_equations(), 7);  // and ε, redundant
    backward += BackwardSteps(f.loops());
    ExpectClosesAtKnownConfiguration(f, known);
  }
  EXPECT_GT(backward, 6);  // the loops run against many joints
}

TEST(AssemblyFormulationTest, TwoLoopsCloseAtTheirConfiguration) {
  std::mt19937 rng(22);
  int backward = 0;
  for (int trial = 0; trial < 5; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const KnownAssembly known = TwoLoops(rng);
    const AssemblyFormulation f(known.Build(), {.redundant_equation = false});
    EXPECT_EQ(f.loops().independent, 2);
    EXPECT_EQ(f.num_loop_products(), 2);
    EXPECT_EQ(f.system().num_variables(), 13);  // 12 + the extra revolute
    EXPECT_EQ(f.system().num_equations(), static_cast<int>(f.system().primary_equations().size()));
    backward += BackwardSteps(f.loops());
    ExpectClosesAtKnownConfiguration(f, known);
  }
  EXPECT_GT(backward, 5);
}

TEST(AssemblyFormulationTest, RedundantLoopsVanishAndAreMarkedRedundant) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const KnownAssembly known = TwoLoops(rng);
    const AssemblyFormulation plain(known.Build());
    const AssemblyFormulation f(known.Build(), {.redundant_loops = true});
    ASSERT_EQ(f.loops().independent, 2);
    ASSERT_EQ(f.loops().loops.size(), 3u);  // the two chains share the b-joints up to b2
    EXPECT_EQ(f.num_loop_products(), 3);
    EXPECT_EQ(f.system().primary_equations().size(), plain.system().primary_equations().size());
    for (const Equation& e : f.system().equations()) {
      if (e.loop >= 2) {
        EXPECT_TRUE(e.redundant);
      }
    }
    ExpectClosesAtKnownConfiguration(f, known);
  }
}

TEST(AssemblyFormulationTest, DrivenVariablesEnterAsConstants) {
  std::mt19937 rng(24);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    KnownAssembly known = trial % 2 ? TwoLoops(rng) : SingleLoop(rng);
    const int all = AssemblyFormulation(known.Build()).system().num_variables();
    int driven = 0;
    for (const Joint& j : std::vector<Joint>(known.joints())) {
      const int n = VariableCount(j.type);
      for (int i = 0; i < n; ++i) {
        if (std::bernoulli_distribution(0.35)(rng)) known.Drive(j.name, i), ++driven;
      }
    }
    const AssemblyFormulation f(known.Build());
    EXPECT_EQ(f.system().num_variables(), all - driven);
    for (const Variable& v : f.system().variables()) {
      for (const Joint& j : known.joints()) {
        const std::vector<std::string> s = Suffixes(j.type);
        for (size_t i = 0; i < s.size(); ++i) {
          if (j.name + "." + s[i] == v.name) {
            EXPECT_FALSE(j.variables[i].value) << v.name;
          }
        }
      }
    }
    if (f.system().num_equations() > 0) ExpectClosesAtKnownConfiguration(f, known);
  }
}

TEST(AssemblyFormulationTest, EverythingDrivenLeavesConstantEquations) {
  std::mt19937 rng(25);
  KnownAssembly known = SingleLoop(rng);
  for (const Joint& j : std::vector<Joint>(known.joints())) {
    for (int i = 0; i < VariableCount(j.type); ++i) known.Drive(j.name, i);
  }
  const AssemblyFormulation f(known.Build());
  EXPECT_EQ(f.system().num_variables(), 0);
  EXPECT_LT(f.ClosureResidual({}), 1e-12);
  // The loop closes: whatever equations are left are rounding noise.
  for (int e = 0; e < f.system().num_equations(); ++e) {
    EXPECT_LT(std::abs(f.system().equations()[e].polynomial.Evaluate({})), 1e-12);
  }
}

TEST(AssemblyFormulationTest, PendantBranchesAreFreeAndPosedAtZeroOrTheirRange) {
  std::mt19937 rng(26);
  KnownAssembly known(&rng);
  known.AddBody("ground", true);
  AddChain(&known, rng, "b", {JointType::kRevolute, JointType::kSpherical, JointType::kPrismatic,
                              JointType::kRevolute},
           "ground", "ground");
  // b2 carries a branch: a revolute limited to [0.5, 1] (reported at 0.5), a prismatic
  // limited to [-2, -1] (at -1), defined backwards, and an unlimited spherical (at 0).
  known.Link("p1", JointType::kRevolute, "b2", "arm", false, {0.5});
  known.Link("p2", JointType::kPrismatic, "arm", "hand", true, {-1.0});
  known.Link("p3", JointType::kSpherical, "hand", "finger", false, {0, 0, 0});
  Assembly assembly = [&] {
    AssemblyBuilder builder;
    const Assembly base = known.Build();
    for (const Body& b : base.bodies()) builder.AddBody(b);
    for (Joint j : base.joints()) {
      if (j.name == "p1") j.variables = {{Range{0.5, 1.0}, std::nullopt}};
      if (j.name == "p2") j.variables = {{Range{-2.0, -1.0}, std::nullopt}};
      if (j.name == "p3") j.variables.clear();
      builder.AddJoint(j);
    }
    return std::move(builder.Build()).value();
  }();
  const AssemblyFormulation f(std::move(assembly));
  EXPECT_EQ(f.system().num_variables(), 6);
  for (const JointVariableInfo& info : f.joint_variables()) {
    const std::string& joint = known.joints()[info.joint].name;
    const bool pendant = joint[0] == 'p';
    EXPECT_EQ(f.loops().in_loop[info.joint], !pendant) << joint;
    EXPECT_EQ(info.role, pendant ? VariableRole::kFree : VariableRole::kUnknown) << info.name;
  }
  const SystemPoint star = PointOf(f.system(), known.Values(known.q()));
  EXPECT_LT(RelativeResidual(f.system(), star), 1e-12);
  const std::vector<double> values = f.JointValues(star.unknowns);
  const std::map<std::string, double> expected = known.Values(known.q());
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(values[i], expected.at(f.joint_variables()[i].name)) << f.joint_variables()[i].name;
  }
  const std::vector<Mat4> poses = f.BodyPoses(star.unknowns);
  for (size_t b = 0; b < poses.size(); ++b) {
    EXPECT_LT(MaxAbsDifference(poses[b], known.pose(known.body_names()[b])), 1e-10)
        << known.body_names()[b];
  }
}

TEST(AssemblyFormulationTest, FloatingPartsArePosedRelativeToTheirFirstBody) {
  std::mt19937 rng(27);
  KnownAssembly known(&rng);
  known.AddBody("a");  // no fixed body: a is the part's root
  known.Link("ab", JointType::kRevolute, "a", "b", true, {0.0});
  known.Link("bc", JointType::kCylindrical, "b", "c", false, {0.0, 0.0});
  // The test's poses take a's pose as the identity already.
  const AssemblyFormulation f(known.Build());
  EXPECT_EQ(f.system().num_variables(), 0);
  EXPECT_TRUE(f.loops().floating[2]);
  const std::vector<Mat4> poses = f.BodyPoses({});
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_EQ(poses[0], Mat4::Identity());
  EXPECT_LT(MaxAbsDifference(poses[1], known.pose("b")), 1e-12);
  EXPECT_LT(MaxAbsDifference(poses[2], known.pose("c")), 1e-12);
}

TEST(AssemblyFormulationTest, FixedJointBetweenFixedBodiesIsAOneStepLoop) {
  AssemblyBuilder builder;
  builder.AddBody({"base", true}).AddBody({"table", true});
  Joint bolt;
  bolt.name = "bolt";
  bolt.type = JointType::kFixed;
  bolt.body_a = "base";
  bolt.body_b = "table";
  bolt.frame_a.origin = {1, 2, 3};
  bolt.frame_b.origin = {1, 2, 3};
  builder.AddJoint(bolt);
  const AssemblyFormulation aligned(std::move(builder.Build()).value());
  ASSERT_EQ(aligned.loops().loops.size(), 1u);
  EXPECT_EQ(aligned.loops().loops[0].steps.size(), 1u);
  EXPECT_EQ(aligned.system().num_variables(), 0);
  EXPECT_LT(aligned.ClosureResidual({}), 1e-15);
  EXPECT_EQ(aligned.system().num_equations(), 0);  // the loop holds identically

  AssemblyBuilder skew;
  skew.AddBody({"base", true}).AddBody({"table", true});
  bolt.frame_b.origin = {1, 2, 3.5};  // the table would have to move by 0.5
  skew.AddJoint(bolt);
  const AssemblyFormulation misaligned(std::move(skew.Build()).value());
  EXPECT_NEAR(misaligned.ClosureResidual({}), 0.5, 1e-15);
  ASSERT_GT(misaligned.system().num_equations(), 0);
  double worst = 0;
  for (const Equation& e : misaligned.system().equations()) {
    worst = std::max(worst, std::abs(e.polynomial.Evaluate({})));
  }
  EXPECT_GT(worst, 0.1);  // a contradiction: no configuration closes the loop
}

TEST(AssemblyFormulationTest, TooManyUnknownsThrows) {
  AssemblyBuilder builder;
  builder.AddBody({"ground", true});
  std::string at = "ground";
  for (int i = 0; i < 22; ++i) {  // 66 angles on one loop
    const std::string body = "s" + std::to_string(i);
    builder.AddBody({body});
    Joint j;
    j.name = "ball" + std::to_string(i);
    j.type = JointType::kSpherical;
    j.body_a = at;
    j.body_b = body;
    builder.AddJoint(j);
    at = body;
  }
  Joint close;
  close.name = "close";
  close.type = JointType::kFixed;
  close.body_a = at;
  close.body_b = "ground";
  builder.AddJoint(close);
  EXPECT_THROW(AssemblyFormulation(std::move(builder.Build()).value()), std::invalid_argument);
}

TEST(AssemblyFormulationTest, JointValuesChecksTheNumberOfUnknowns) {
  std::mt19937 rng(28);
  const KnownAssembly known = SingleLoop(rng);
  const AssemblyFormulation f(known.Build());
  EXPECT_THROW(f.JointValues(std::vector<double>(3, 0.0)), std::invalid_argument);
}

// ---------------------------------------------------------------- cyclic permutations

// Unknown variables on each independent loop, counted from the test's joints.
std::vector<int> UnknownsPerLoop(const AssemblyFormulation& f, const KnownAssembly& known) {
  std::vector<int> counts;
  for (int l = 0; l < f.loops().independent; ++l) {
    int n = 0;
    for (const JointStep& s : f.loops().loops[l].steps) {
      const Joint& j = known.joints()[s.joint];
      for (int i = 0; i < VariableCount(j.type); ++i) n += !j.variables[i].value;
    }
    counts.push_back(n);
  }
  return counts;
}

// Smaller loops than above (expansion is exponential in a loop's variables, and kAll
// expands every loop again for each of its factors): one loop of 5 unknowns, or two
// sharing two joints.
KnownAssembly SmallLoops(std::mt19937& rng, bool two) {
  KnownAssembly known(&rng);
  known.AddBody("ground", true);
  using enum JointType;
  if (!two) {
    AddChain(&known, rng, "b", {kRevolute, kCylindrical, kFixed, kUniversal}, "ground", "ground");
  } else {
    AddChain(&known, rng, "b", {kRevolute, kSpherical, kPrismatic}, "ground", "ground");
    AddChain(&known, rng, "c", {kPlanar, kRevolute}, "b2", "ground");
  }
  return known;
}

TEST(CyclicPermutationFormulationTest, PermutedLoopsVanishAtTheConfiguration) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    KnownAssembly known = SmallLoops(rng, trial % 2 == 1);
    if (trial >= 2) {  // driven factors are constants, merged with their neighbours
      for (const Joint& j : std::vector<Joint>(known.joints())) {
        if (j.type != JointType::kFixed) {
          known.Drive(j.name, 0);
          break;
        }
      }
    }
    const AssemblyFormulation plain(known.Build());
    const std::vector<int> unknowns = UnknownsPerLoop(plain, known);
    const int independent = plain.loops().independent;
    int variable_factors = 0, factors = 0;
    for (int l = 0; l < independent; ++l) {
      EXPECT_EQ(std::popcount(plain.system().loops()[l].variables()), unknowns[l]);
      // Constants are merged: the factors alternate, constant first and last.
      EXPECT_EQ(plain.system().loops()[l].factors().size(), static_cast<size_t>(2 * unknowns[l] + 1));
      variable_factors += unknowns[l];
      factors += static_cast<int>(plain.system().loops()[l].factors().size());
    }
    for (CyclicPermutations mode : {CyclicPermutations::kVariables, CyclicPermutations::kAll}) {
      const AssemblyFormulation f(known.Build(), {.cyclic_permutations = mode});
      const int extra = mode == CyclicPermutations::kVariables ? variable_factors
                                                               : factors - independent;
      EXPECT_EQ(f.num_loop_products(), independent + extra) << CyclicPermutationsName(mode);
      EXPECT_EQ(f.system().primary_equations().size(), plain.system().primary_equations().size());
      for (const Equation& e : f.system().equations()) {
        if (e.loop >= independent) {
          EXPECT_TRUE(e.redundant);
        }
      }
      ExpectClosesAtKnownConfiguration(f, known);
      // Every permuted loop is a real scalar at q*, too.
      const SystemPoint star = PointOf(f.system(), known.Values(known.q()));
      for (const LoopClosure& loop : f.system().loops()) {
        const DualQuaternion<double> g = loop.Evaluate<double>(star.x, star.far);
        for (int c = 1; c < 8; ++c) {
          EXPECT_LT(std::abs(g.component(c)), 1e-9 * std::abs(g.component(0)));
        }
      }
    }
    if (trial % 2 == 1) {  // with redundant loops, their permutations too
      const AssemblyFormulation f(known.Build(), {.redundant_loops = true,
                                                  .cyclic_permutations = CyclicPermutations::kVariables});
      ASSERT_EQ(f.loops().loops.size(), 3u);
      int expected = 3;
      for (const Loop& loop : f.loops().loops) {
        for (const JointStep& s : loop.steps) {
          const Joint& j = known.joints()[s.joint];
          for (int i = 0; i < VariableCount(j.type); ++i) expected += !j.variables[i].value;
        }
      }
      EXPECT_EQ(f.num_loop_products(), expected);
      EXPECT_EQ(f.system().primary_equations().size(), plain.system().primary_equations().size());
      ExpectClosesAtKnownConfiguration(f, known);
    }
  }
}

// A hand-made loop: constants are random rigid transforms as dual quaternions.
struct HandLoop {
  std::vector<LoopFactor> factors;
  std::vector<Mat4> constant_matrices;  // parallel to factors (identity for variables)
};

// The 4×4 matrix of factors [begin, end) at x (near charts), by the test's own matrices.
Mat4 FactorMatrix(const HandLoop& loop, size_t begin, size_t end, const std::vector<double>& x) {
  Mat4 m = Mat4::Identity();
  for (size_t i = begin; i < end; ++i) {
    const LoopFactor& f = loop.factors[i];
    switch (f.kind) {
      case LoopFactor::Kind::kConstant: m = m * loop.constant_matrices[i]; break;
      case LoopFactor::Kind::kRotationZ: m = m * RotZ(2 * std::atan(x[f.variable])); break;
      case LoopFactor::Kind::kTranslationZ: m = m * Trans(0, 0, x[f.variable]); break;
    }
  }
  return m;
}

// "C" constant, "R" rotation, "T" translation; variables numbered in order.
HandLoop MakeLoop(std::mt19937& rng, const std::string& pattern) {
  HandLoop loop;
  int variable = 0;
  for (char c : pattern) {
    LoopFactor f;
    Mat4 m = Mat4::Identity();
    if (c == 'C') {
      m = RandomRigid(rng);
      f.constant = DualQuaternionFromTransform(m);
    } else {
      f.kind = c == 'R' ? LoopFactor::Kind::kRotationZ : LoopFactor::Kind::kTranslationZ;
      f.variable = variable++;
    }
    loop.factors.push_back(f);
    loop.constant_matrices.push_back(m);
  }
  return loop;
}

TEST(CyclicPermutationTest, NamesRoundTrip) {
  for (CyclicPermutations m :
       {CyclicPermutations::kNone, CyclicPermutations::kVariables, CyclicPermutations::kAll}) {
    EXPECT_EQ(ParseCyclicPermutations(CyclicPermutationsName(m)), m);
  }
  EXPECT_EQ(CyclicPermutationsName(CyclicPermutations::kVariables), "variables");
  EXPECT_FALSE(ParseCyclicPermutations("some").has_value());
}

TEST(CyclicPermutationTest, CountsAndStartingFactors) {
  std::mt19937 rng(32);
  struct Case {
    std::string pattern;
    int variables, all;
  };
  for (const Case& c : {Case{"CRCTCRC", 3, 6}, Case{"RCRC", 1, 3}, Case{"CRTC", 2, 3},
                        Case{"C", 0, 0}, Case{"R", 0, 0}}) {
    SCOPED_TRACE(c.pattern);
    const HandLoop hand = MakeLoop(rng, c.pattern);
    const LoopClosure loop(hand.factors);
    EXPECT_TRUE(CyclicPermutationsOf(loop, CyclicPermutations::kNone).empty());
    const std::vector<LoopClosure> vars = CyclicPermutationsOf(loop, CyclicPermutations::kVariables);
    const std::vector<LoopClosure> all = CyclicPermutationsOf(loop, CyclicPermutations::kAll);
    ASSERT_EQ(static_cast<int>(vars.size()), c.variables);
    ASSERT_EQ(static_cast<int>(all.size()), c.all);
    // kVariables starts at each variable factor after the first factor, in order.
    std::vector<int> starts;
    for (size_t i = 1; i < hand.factors.size(); ++i) {
      if (hand.factors[i].kind != LoopFactor::Kind::kConstant) starts.push_back(hand.factors[i].variable);
    }
    for (size_t k = 0; k < vars.size(); ++k) {
      ASSERT_FALSE(vars[k].factors().empty());
      EXPECT_NE(vars[k].factors()[0].kind, LoopFactor::Kind::kConstant);
      EXPECT_EQ(vars[k].factors()[0].variable, starts[k]);
      EXPECT_EQ(vars[k].variables(), loop.variables());
    }
    for (const LoopClosure& p : all) EXPECT_EQ(p.variables(), loop.variables());
  }
}

TEST(CyclicPermutationTest, PermutationsAreConjugatesOfTheLoop) {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const std::string pattern : {"CRCTCRC", "RCTC", "CRTCRCTC"}) {
    SCOPED_TRACE(pattern);
    const HandLoop hand = MakeLoop(rng, pattern);
    const LoopClosure loop(hand.factors);
    const std::vector<LoopClosure> all = CyclicPermutationsOf(loop, CyclicPermutations::kAll);
    ASSERT_EQ(all.size(), hand.factors.size() - 1);
    std::vector<double> x(std::popcount(loop.variables()));
    for (double& v : x) v = u(rng);
    const Mat4 g = FactorMatrix(hand, 0, hand.factors.size(), x);
    for (size_t start = 1; start < hand.factors.size(); ++start) {
      // Starting at factor `start`: A⁻¹ G A with A the factors before it.
      const Mat4 a = FactorMatrix(hand, 0, start, x);
      const Mat4 expected = RigidInverse(a) * g * a;
      EXPECT_LT(MaxAbsDifference(NormalizedTransform(all[start - 1].Evaluate<double>(x, 0)), expected),
                1e-12)
          << "start " << start;
    }
  }
}

TEST(CyclicPermutationTest, PermutationsOfAClosedLoopVanish) {
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  HandLoop hand = MakeLoop(rng, "CRCTCRCRC");
  std::vector<double> x = {u(rng), u(rng), u(rng), u(rng)};
  // Make the last constant close the loop at x.
  const Mat4 open = FactorMatrix(hand, 0, hand.factors.size() - 1, x);
  hand.constant_matrices.back() = RigidInverse(open);
  hand.factors.back().constant = DualQuaternionFromTransform(RigidInverse(open));
  const LoopClosure loop(hand.factors);
  std::vector<LoopClosure> loops = CyclicPermutationsOf(loop, CyclicPermutations::kAll);
  loops.push_back(loop);
  for (const Monomial far : {Monomial{0}, Monomial{0b1001}}) {
    std::vector<double> chart = x;
    for (int i : {0, 3}) {
      if (far >> i & 1) chart[i] = std::tan(std::remainder(2 * std::atan(x[i]) - kPi, 2 * kPi) / 2);
    }
    for (const LoopClosure& p : loops) {
      const DualQuaternion<double> g = p.Evaluate<double>(chart, far);
      for (int c = 1; c < 8; ++c) EXPECT_LT(std::abs(g.component(c)), 1e-12 * std::abs(g.component(0)));
    }
  }
}

}  // namespace
}  // namespace constraint
