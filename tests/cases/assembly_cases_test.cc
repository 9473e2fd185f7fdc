// Multi-body assemblies (data/assemblies): the planar four-bar against its closed form,
// the agile eye's forward kinematics against a closed form, and the closure equations of
// the 3-RPS platform at its assembly modes found by Newton's method on the platform pose.
// The expected values, the joint transforms X_b = X_a · F_a · M(q) · F_b⁻¹ and the closure
// checks are computed here with plain 4×4 matrices from the files' JSON text (read here,
// not through the library's parser), independently of the library.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cases/motion_points.h"
#include "constraint/formulate/assembly_closure.h"
#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "test_support.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Values = std::map<std::string, double>;  // joint variable name → value

double Wrap(double x) { return std::remainder(x, 2 * kPi); }  // into [-π, π]

Problem LoadAssembly(const std::string& name) {
  StatusOr<Problem> file = ReadMechanismFile(testing::DataPath("assemblies/" + name + ".json"));
  EXPECT_TRUE(file.ok()) << file.status().message();
  return file.ok() ? file.value() : Problem{};
}

SolveReport SolveAssembly(const Problem& m) {
  StatusOr<SolveReport> report = SolveMechanism(m, m.solver);
  EXPECT_TRUE(report.ok()) << report.status().message();
  return report.ok() ? report.value() : SolveReport{};
}

// ---- The file's joints as 4×4 matrices, from its JSON text.

struct FileJoint {
  std::string name, type, body_a, body_b;
  Matrix4d frame_a, frame_b;
  double value = 0;  // a driven joint's "value" (one-variable joints only)
  bool driven = false;
};

struct FileAssembly {
  std::vector<std::string> bodies;
  std::vector<bool> fixed;
  std::vector<FileJoint> joints;
  const FileJoint& Joint(const std::string& name) const {
    for (const FileJoint& j : joints) {
      if (j.name == name) return j;
    }
    ADD_FAILURE() << "no joint " << name;
    return joints.front();
  }
};

Vector3d Vec(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

// Columns x, y = z × x, z and the origin; z defaults to +z and x to +x. The files give x
// wherever they give z, so no default direction has to be guessed.
Matrix4d FrameMatrix(const nlohmann::json& f) {
  EXPECT_TRUE(f.contains("x") || !f.contains("z")) << f.dump();
  const Vector3d origin = f.contains("origin") ? Vec(f["origin"]) : Vector3d::Zero();
  const Vector3d z = f.contains("z") ? Vec(f["z"]).normalized() : Vector3d::UnitZ();
  Vector3d x = f.contains("x") ? Vec(f["x"]) : Vector3d::UnitX();
  x = (x - x.dot(z) * z).normalized();
  Matrix4d m = Matrix4d::Identity();
  m.block<3, 1>(0, 0) = x;
  m.block<3, 1>(0, 1) = z.cross(x);
  m.block<3, 1>(0, 2) = z;
  m.block<3, 1>(0, 3) = origin;
  return m;
}

FileAssembly ReadFileAssembly(const std::string& name) {
  std::ifstream in(testing::DataPath("assemblies/" + name + ".json"));
  const nlohmann::json doc = nlohmann::json::parse(in);
  FileAssembly a;
  for (const auto& b : doc.at("bodies")) {
    a.bodies.push_back(b.at("name").get<std::string>());
    a.fixed.push_back(b.value("fixed", false));
  }
  for (const auto& j : doc.at("joints")) {
    FileJoint joint;
    joint.name = j.at("name").get<std::string>();
    joint.type = j.at("type").get<std::string>();
    joint.body_a = j.at("body_a").get<std::string>();
    joint.body_b = j.at("body_b").get<std::string>();
    joint.frame_a = FrameMatrix(j.value("frame_a", nlohmann::json::object()));
    joint.frame_b = FrameMatrix(j.value("frame_b", nlohmann::json::object()));
    if (j.contains("value")) joint.value = j["value"].get<double>(), joint.driven = true;
    a.joints.push_back(joint);
  }
  return a;
}

Matrix4d Rotation(const Vector3d& axis, double angle) {
  Matrix4d m = Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return m;
}

// M(q) of the README ("Assembly form"): Rz(θ) revolute, Tz(d) prismatic, Rz(θ₁)·Ry(θ₂)·Rx(θ₃) spherical.
Matrix4d Motion(const FileJoint& j, const Values& q) {
  if (j.type == "revolute") return Rotation(Vector3d::UnitZ(), q.at(j.name + ".theta"));
  if (j.type == "prismatic") {
    Matrix4d m = Matrix4d::Identity();
    m(2, 3) = q.at(j.name + ".d");
    return m;
  }
  if (j.type == "spherical") {
    return Rotation(Vector3d::UnitZ(), q.at(j.name + ".theta1")) *
           Rotation(Vector3d::UnitY(), q.at(j.name + ".theta2")) *
           Rotation(Vector3d::UnitX(), q.at(j.name + ".theta3"));
  }
  ADD_FAILURE() << "joint type " << j.type << " is not modelled by this test";
  return Matrix4d::Identity();
}

Matrix4d Relative(const FileJoint& j, const Values& q) {
  return j.frame_a * Motion(j, q) * j.frame_b.inverse();
}

// Places the bodies from the fixed ones (at the identity) along joints, each joint that
// reaches an unplaced body placing it; then measures how far every joint is from
// X_b = X_a · F_a · M(q) · F_b⁻¹. The joints that placed nothing close the loops.
struct JointCheck {
  std::map<std::string, Matrix4d> poses;
  double closure = 0;  // largest entry of X_b − X_a · F_a · M · F_b⁻¹ over every joint
};

JointCheck CheckJoints(const FileAssembly& a, const Values& q) {
  JointCheck check;
  for (size_t b = 0; b < a.bodies.size(); ++b) {
    if (a.fixed[b]) check.poses[a.bodies[b]] = Matrix4d::Identity();
  }
  for (bool placed = true; placed;) {
    placed = false;
    for (const FileJoint& j : a.joints) {
      const bool has_a = check.poses.count(j.body_a) > 0, has_b = check.poses.count(j.body_b) > 0;
      if (has_a && !has_b) check.poses[j.body_b] = check.poses[j.body_a] * Relative(j, q);
      if (has_b && !has_a) check.poses[j.body_a] = check.poses[j.body_b] * Relative(j, q).inverse();
      placed = placed || has_a != has_b;
    }
  }
  EXPECT_EQ(check.poses.size(), a.bodies.size()) << "a body is not connected to the ground";
  for (const FileJoint& j : a.joints) {
    const Matrix4d error = check.poses[j.body_b] - check.poses[j.body_a] * Relative(j, q);
    check.closure = std::max(check.closure, error.cwiseAbs().maxCoeff());
  }
  return check;
}

Values NamedValues(const AssemblyReport& r, const std::vector<double>& joint_values) {
  Values q;
  for (size_t i = 0; i < r.joint_variables.size(); ++i) q[r.joint_variables[i].name] = joint_values[i];
  return q;
}

double MaxAngleDifference(const Values& x, const Values& y) {
  double d = 0;
  for (const auto& [name, value] : x) d = std::max(d, std::abs(Wrap(value - y.at(name))));
  return d;
}

// ---- 1. The planar four-bar of four-bar.json.

// Ground pivots O2 = (0, 0) and O4 = (3.5, 0), crank 1, coupler 3, rocker 2.5.
constexpr double kGround = 3.5, kCrank = 1, kCoupler = 3, kRocker = 2.5;

// The joint values (A, B, C, D) at crank angle a on branch ±1. The crank pin is
// P = (cos a, sin a); the coupler-rocker pin Q is an intersection of the circles
// |Q − P| = 3 and |Q − O4| = 2.5, on side `branch` of the line P → O4 (the two assembly
// branches; they never meet, since 3 − 2.5 < |O4 − P| < 3 + 2.5 for every a). The joint
// variables are relative angles: the coupler's absolute angle φ is the direction P → Q
// (its pin C sits at (3, 0) in its frame) and the rocker's ψ the direction O4 → Q (its
// pin C at (2.5, 0), its pivot D at its origin), so A = a, B = φ − a, C = ψ − φ, D = ψ.
std::array<double, 4> FourBarJoints(double a, int branch) {
  const Eigen::Vector2d p(kCrank * std::cos(a), kCrank * std::sin(a)), o4(kGround, 0);
  const double d = (o4 - p).norm();
  const Eigen::Vector2d e = (o4 - p) / d, n(-e.y(), e.x());
  const double along = (d * d + kCoupler * kCoupler - kRocker * kRocker) / (2 * d);
  const Eigen::Vector2d q = p + along * e + branch * std::sqrt(kCoupler * kCoupler - along * along) * n;
  const double phi = std::atan2(q.y() - p.y(), q.x() - p.x());
  const double psi = std::atan2(q.y() - o4.y(), q.x() - o4.x());
  return {a, Wrap(phi - a), Wrap(psi - phi), Wrap(psi)};
}

// Freudenstein's equation K1 cos ψ − K2 cos a + K3 = cos(a − ψ), a check of the closed form.
double Freudenstein(double a, double psi) {
  const double k1 = kGround / kCrank, k2 = kGround / kRocker;
  const double k3 = (kCrank * kCrank - kCoupler * kCoupler + kRocker * kRocker + kGround * kGround) /
                    (2 * kCrank * kRocker);
  return k1 * std::cos(psi) - k2 * std::cos(a) + k3 - std::cos(a - psi);
}

struct CurveDistance {
  int branch = 0;
  double distance = 1e9;  // max-norm, angles modulo 2π
};

// The closed-form point nearest to `centre` (A, B, C, D) among crank angles within
// `window` of the centre's.
CurveDistance NearestOnCurve(const std::array<double, 4>& centre, double window) {
  CurveDistance best;
  for (int branch : {-1, 1}) {
    for (int s = -60; s <= 60; ++s) {
      const std::array<double, 4> q = FourBarJoints(centre[0] + window * s / 60.0, branch);
      double d = 0;
      for (int i = 0; i < 4; ++i) d = std::max(d, std::abs(Wrap(q[i] - centre[i])));
      if (d < best.distance) best = {branch, d};
    }
  }
  return best;
}

TEST(AssemblyCasesTest, FourBarFollowsItsClosedForm) {
  const Problem m = LoadAssembly("four-bar");
  const FileAssembly file = ReadFileAssembly("four-bar");
  const SolveReport r = SolveAssembly(m);
  ASSERT_TRUE(r.assembly.has_value());
  EXPECT_EQ(r.assembly->mobility.grubler, -2);  // 6·(4 − 1) − 4·5
  EXPECT_EQ(r.assembly->mobility.found, 1);
  ASSERT_TRUE(r.summary.complete());
  ASSERT_EQ(r.solutions.dimension, 1);
  const double sigma = m.solver.sigma;
  ::testing::Test::RecordProperty("four-bar boxes", std::to_string(r.solutions.boxes.size()));
  ::testing::Test::RecordProperty("four-bar solve_ms", std::to_string(1e3 * r.total_time_s));

  // Where A..D sit among the unknowns of the solution boxes.
  std::array<int, 4> unknown{};
  const char* names[] = {"A.theta", "B.theta", "C.theta", "D.theta"};
  for (int i = 0; i < 4; ++i) {
    unknown[i] = -1;
    for (const JointVariableInfo& v : r.assembly->joint_variables) {
      if (v.name == names[i]) unknown[i] = v.unknown;
    }
    ASSERT_GE(unknown[i], 0) << names[i];
  }

  // The closed form closes the file's loop and satisfies Freudenstein's equation.
  for (int k = 0; k < 24; ++k) {
    for (int branch : {-1, 1}) {
      const std::array<double, 4> q = FourBarJoints(-kPi + 2 * kPi * k / 24, branch);
      const Values values = {{"A.theta", q[0]}, {"B.theta", q[1]}, {"C.theta", q[2]}, {"D.theta", q[3]}};
      EXPECT_LT(CheckJoints(file, values).closure, 1e-12);
      EXPECT_NEAR(Freudenstein(q[0], q[3]), 0, 1e-12);
    }
  }

  // The two largest components hold nearly every box, and each is one branch.
  std::vector<int> order(r.solutions.components.size());
  for (size_t c = 0; c < order.size(); ++c) order[c] = static_cast<int>(c);
  std::sort(order.begin(), order.end(), [&](int x, int y) {
    return r.solutions.components[x].boxes > r.solutions.components[y].boxes;
  });
  ASSERT_GE(order.size(), 2u);
  const int big[2] = {order[0], order[1]};
  EXPECT_GE(r.solutions.components[big[0]].boxes + r.solutions.components[big[1]].boxes,
            0.99 * r.solutions.boxes.size());
  for (int c : big) EXPECT_EQ(r.solutions.components[c].dimension, 1);

  // Every box's centre lies within a few σ of the curve; the boxes of each big
  // component are all nearest to one branch, and the two components to different ones.
  std::map<int, std::map<int, int>> branch_boxes;  // component → branch → boxes
  double farthest = 0;
  for (const JointBox& b : r.solutions.boxes) {
    std::array<double, 4> centre{};
    for (int i = 0; i < 4; ++i) centre[i] = (b.lo[unknown[i]] + b.hi[unknown[i]]) / 2;
    const CurveDistance near = NearestOnCurve(centre, 3 * sigma);
    EXPECT_LT(near.distance, 3 * sigma) << "box centre " << centre[0] << " " << centre[1] << " "
                                        << centre[2] << " " << centre[3];
    farthest = std::max(farthest, near.distance);
    ++branch_boxes[b.component][near.branch];
  }
  ::testing::Test::RecordProperty("four-bar farthest centre / sigma", std::to_string(farthest / sigma));
  int branch_of[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const std::map<int, int>& counts = branch_boxes[big[k]];
    ASSERT_EQ(counts.size(), 1u) << "component " << big[k] << " holds boxes of both branches";
    branch_of[k] = counts.begin()->first;
  }
  EXPECT_NE(branch_of[0], branch_of[1]);

  // Completeness: both branches' joint values at many crank angles lie in a returned box
  // of that branch's component (within the box tolerance σ). The pruning never discards
  // a solution, so each also lies in some box up to rounding.
  for (int k = 0; k < 180; ++k) {
    const double a = -kPi + 2 * kPi * (k + 0.5) / 180;
    for (int j = 0; j < 2; ++j) {
      const std::array<double, 4> q = FourBarJoints(a, branch_of[j]);
      std::vector<double> x(4);
      for (int i = 0; i < 4; ++i) x[unknown[i]] = q[i];
      bool covered = false, inside = false;
      for (const JointBox& b : r.solutions.boxes) {
        covered = covered || (b.component == big[j] && testing::InJointBox(b, x, sigma));
        inside = inside || testing::InJointBox(b, x, 1e-9);
      }
      EXPECT_TRUE(covered) << "crank angle " << a << ", branch " << branch_of[j];
      EXPECT_TRUE(inside) << "crank angle " << a << ", branch " << branch_of[j];
    }
  }
}

// ---- 2. The agile eye (agile-eye.json).

struct AgileEyeLeg {
  Vector3d u, w0, v0;  // motor, intermediate and platform axes at home
  double motor = 0;
};

Vector3d Axis(const Matrix4d& frame) { return frame.block<3, 1>(0, 2); }

// The legs M_i → E_i → P_i of the file. The closed form below relies on the file's
// structure: every axis through the origin and every body's frame the world's at home
// (frame_a = frame_b), so that X_proximal = Rot(u, θ_M), X_distal = X_proximal · Rot(w0, θ_E)
// and X_platform = X_distal · Rot(v0, θ_P).
std::vector<AgileEyeLeg> AgileEyeLegs(const FileAssembly& file) {
  std::vector<AgileEyeLeg> legs;
  for (const char* leg : {"1", "2", "3"}) {
    for (const char* j : {"M", "E", "P"}) {
      const FileJoint& joint = file.Joint(std::string(j) + leg);
      const Matrix4d difference = joint.frame_a - joint.frame_b;
      EXPECT_LT(difference.cwiseAbs().maxCoeff(), 1e-15) << joint.name;
      EXPECT_LT(joint.frame_a.col(3).head(3).norm(), 1e-15) << joint.name;
    }
    const FileJoint& m = file.Joint(std::string("M") + leg);
    EXPECT_TRUE(m.driven);
    legs.push_back({Axis(m.frame_a), Axis(file.Joint(std::string("E") + leg).frame_a),
                    Axis(file.Joint(std::string("P") + leg).frame_a), m.value});
  }
  // The agile eye: adjacent axes orthogonal, the motor axes and the platform axes each
  // mutually orthogonal.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(legs[i].u.dot(legs[i].w0), 0, 1e-15);
    EXPECT_NEAR(legs[i].w0.dot(legs[i].v0), 0, 1e-15);
    EXPECT_NEAR(legs[i].u.dot(legs[(i + 1) % 3].u), 0, 1e-15);
    EXPECT_NEAR(legs[i].v0.dot(legs[(i + 1) % 3].v0), 0, 1e-15);
  }
  return legs;
}

// Every assembly mode at the file's motor angles, in closed form. The intermediate axes
// are w_i = Rot(u_i, θ_i) w0_i, and the platform rotation Q must make each platform axis
// c_i = Q v0_i orthogonal to w_i. With c1 ⊥ w1 a unit vector, c2 ⊥ w2 and c2 ⊥ c1 give
// c2 = ±(w2 × c1)/|w2 × c1|, and c3 = s c1 × c2 (s the handedness of the v0) must be
// orthogonal to w3: w2·w3 − (c1·w2)(c1·w3) = 0, a quadratic form in c1 on the circle
// ⊥ w1. An indefinite form has two lines of roots; with the signs of c1 and c2 that makes
// 8 rotations (two orbits of the sign flips of two axes). One line is always c1 = ±u1 —
// the folded modes c_i = ±u_i, which close for any motor angles — so the other is real
// too: 8 real modes unless the roots coincide.
std::vector<Values> AgileEyeModes(const std::vector<AgileEyeLeg>& legs) {
  std::array<Vector3d, 3> w;
  for (int i = 0; i < 3; ++i) w[i] = Eigen::AngleAxisd(legs[i].motor, legs[i].u) * legs[i].w0;
  const double handedness = legs[0].v0.cross(legs[1].v0).dot(legs[2].v0);
  const Vector3d p = w[0].unitOrthogonal(), r = w[0].cross(p);
  const double k = w[1].dot(w[2]);
  Eigen::Matrix2d form;
  form(0, 0) = p.dot(w[1]) * p.dot(w[2]) - k;
  form(1, 1) = r.dot(w[1]) * r.dot(w[2]) - k;
  form(0, 1) = form(1, 0) = (p.dot(w[1]) * r.dot(w[2]) + r.dot(w[1]) * p.dot(w[2])) / 2;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(form);
  const double low = eigen.eigenvalues()(0), high = eigen.eigenvalues()(1);
  EXPECT_LT(low, -1e-3);  // indefinite, with two distinct lines of roots
  EXPECT_GT(high, 1e-3);
  std::vector<Values> modes;
  for (int line : {-1, 1}) {
    const double alpha = line * std::atan(std::sqrt(high / -low));
    const Eigen::Vector2d coefficients =
        std::cos(alpha) * eigen.eigenvectors().col(1) + std::sin(alpha) * eigen.eigenvectors().col(0);
    const Vector3d c1_line = coefficients(0) * p + coefficients(1) * r;
    for (int sign1 : {-1, 1}) {
      for (int sign2 : {-1, 1}) {
        const Vector3d c1 = sign1 * c1_line;
        const Vector3d c2 = sign2 * w[1].cross(c1).normalized();
        const Vector3d c3 = handedness * c1.cross(c2);
        EXPECT_NEAR(c3.dot(w[2]), 0, 1e-12);
        const Matrix3d q = c1 * legs[0].v0.transpose() + c2 * legs[1].v0.transpose() +
                           c3 * legs[2].v0.transpose();
        Values mode;
        for (int i = 0; i < 3; ++i) {
          const std::string n = std::to_string(i + 1);
          const AgileEyeLeg& leg = legs[i];
          const Matrix3d proximal = Eigen::AngleAxisd(leg.motor, leg.u).toRotationMatrix();
          // Rot(w0, θ_E) v0 = proximalᵀ c_i: both sides orthogonal to w0.
          const Vector3d target = proximal.transpose() * q * leg.v0;
          const double elbow = std::atan2(leg.v0.cross(target).dot(leg.w0), leg.v0.dot(target));
          const Matrix3d distal = proximal * Eigen::AngleAxisd(elbow, leg.w0).toRotationMatrix();
          // distalᵀ Q is a rotation about v0.
          const Matrix3d rest = distal.transpose() * q;
          const Vector3d axial(rest(2, 1) - rest(1, 2), rest(0, 2) - rest(2, 0), rest(1, 0) - rest(0, 1));
          mode["M" + n + ".theta"] = leg.motor;
          mode["E" + n + ".theta"] = elbow;
          mode["P" + n + ".theta"] = std::atan2(axial.dot(leg.v0) / 2, (rest.trace() - 1) / 2);
        }
        modes.push_back(mode);
      }
    }
  }
  return modes;
}

TEST(AssemblyCasesTest, AgileEyeHasItsEightAssemblyModes) {
  const Problem m = LoadAssembly("agile-eye");
  const FileAssembly file = ReadFileAssembly("agile-eye");
  const std::vector<Values> modes = AgileEyeModes(AgileEyeLegs(file));
  ASSERT_EQ(modes.size(), 8u);
  for (const Values& mode : modes) EXPECT_LT(CheckJoints(file, mode).closure, 1e-12);
  for (size_t x = 0; x < modes.size(); ++x) {
    for (size_t y = 0; y < x; ++y) EXPECT_GT(MaxAngleDifference(modes[x], modes[y]), 1e-3);
  }

  const SolveReport r = SolveAssembly(m);
  ASSERT_TRUE(r.assembly.has_value());
  ::testing::Test::RecordProperty("agile-eye processed boxes", std::to_string(r.summary.processed_boxes));
  ::testing::Test::RecordProperty("agile-eye solve_ms", std::to_string(1e3 * r.total_time_s));
  EXPECT_TRUE(r.summary.complete());
  EXPECT_EQ(r.solutions.dimension, 0);
  EXPECT_EQ(r.assembly->independent_loops, 2);
  EXPECT_EQ(r.assembly->mobility.found, 0);
  ASSERT_EQ(r.solutions.solutions.size(), 8u);
  ASSERT_EQ(r.assembly->configurations.size(), 8u);
  EXPECT_EQ(r.solutions.certified(), 8);
  std::vector<int> matched(modes.size(), 0);
  for (size_t s = 0; s < r.solutions.solutions.size(); ++s) {
    EXPECT_TRUE(r.solutions.solutions[s].certified) << "configuration " << s + 1;
    const AssemblyConfiguration& c = r.assembly->configurations[s];
    const Values q = NamedValues(*r.assembly, c.joint_values);
    const JointCheck check = CheckJoints(file, q);
    EXPECT_LT(check.closure, 1e-9) << "configuration " << s + 1;
    for (size_t b = 0; b < r.assembly->bodies.size(); ++b) {
      EXPECT_LT((c.poses[b] - check.poses.at(r.assembly->bodies[b])).cwiseAbs().maxCoeff(), 1e-9)
          << "configuration " << s + 1 << ", body " << r.assembly->bodies[b];
    }
    for (size_t k = 0; k < modes.size(); ++k) matched[k] += MaxAngleDifference(modes[k], q) < 1e-8;
  }
  for (size_t k = 0; k < modes.size(); ++k) EXPECT_EQ(matched[k], 1) << "closed-form mode " << k;
}

// ---- 3. The 3-RPS platform (3-rps.json): the formulation only.

// Thesis §6.2.2 (from its reference [116, §5.3]): base points a_i, platform points b_i
// (platform frame), base revolute axes w_i (in the base plane), leg lengths l_i.
struct RpsLeg {
  Vector3d a, b, w;
  double length;
};
const std::array<RpsLeg, 3> kRpsLegs = {{
    {{0, 0, 0}, {0, 0, 0}, Vector3d(-3, 5, 0).normalized(), 2},
    {{18.0 / 13, 0, 0}, {-135.0 / 91, 0, 0}, Vector3d(-3, 2, 0).normalized(), 2},
    {{2, 2, 0}, {-12.0 / 7, 3, 0}, Vector3d(2, 1, 0).normalized(), 3},
}};

struct PlatformPose {
  Vector3d p;
  Matrix3d rotation;
};

// The six conditions on the platform pose: each leg end B_i = p + R b_i at distance l_i
// from a_i ((|B_i − a_i|² − l_i²) / 2l_i) and in the plane through a_i orthogonal to w_i.
Eigen::Matrix<double, 6, 1> RpsConditions(const PlatformPose& x, Eigen::Matrix<double, 6, 6>* jacobian) {
  Eigen::Matrix<double, 6, 1> g;
  for (int i = 0; i < 3; ++i) {
    const RpsLeg& leg = kRpsLegs[i];
    const Vector3d rb = x.rotation * leg.b, d = x.p + rb - leg.a;
    g(2 * i) = (d.squaredNorm() - leg.length * leg.length) / (2 * leg.length);
    g(2 * i + 1) = d.dot(leg.w);
    // Derivatives in p and in a small rotation ω applied on the left (R → exp(ω×) R).
    jacobian->block<1, 3>(2 * i, 0) = d.transpose() / leg.length;
    jacobian->block<1, 3>(2 * i, 3) = rb.cross(d).transpose() / leg.length;
    jacobian->block<1, 3>(2 * i + 1, 0) = leg.w.transpose();
    jacobian->block<1, 3>(2 * i + 1, 3) = rb.cross(leg.w).transpose();
  }
  return g;
}

// Assembly modes by Newton's method on the platform pose from random starts, distinct.
std::vector<PlatformPose> RpsModes() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<PlatformPose> modes;
  for (int start = 0; start < 400; ++start) {
    PlatformPose x{{1 + 3 * u(rng), 1 + 3 * u(rng), 3 * u(rng)},
                   Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
                       .toRotationMatrix()};
    Eigen::Matrix<double, 6, 6> jacobian;
    for (int it = 0; it < 60; ++it) {
      const Eigen::Matrix<double, 6, 1> g = RpsConditions(x, &jacobian);
      const Eigen::Matrix<double, 6, 1> step = jacobian.colPivHouseholderQr().solve(-g);
      x.p += step.head<3>();
      const Vector3d omega = step.tail<3>();
      if (omega.norm() > 0) x.rotation = Eigen::AngleAxisd(omega.norm(), omega.normalized()) * x.rotation;
    }
    if (!(RpsConditions(x, &jacobian).cwiseAbs().maxCoeff() < 1e-13)) continue;
    // Well-conditioned modes only: the chart test below perturbs every variable.
    if (jacobian.jacobiSvd().singularValues()(5) < 1e-3) continue;
    bool known = false;
    for (const PlatformPose& y : modes) {
      known = known || (x.p - y.p).norm() + (x.rotation - y.rotation).norm() < 1e-6;
    }
    if (!known) modes.push_back(x);
  }
  return modes;
}

// The joint values of a platform pose: leg i points along Rot(w_i, θ_Ri) z (+z at
// θ_Ri = 0) and has length l_i; its spherical joint turns the leg's frame into the
// platform's, Rot(w_i, θ_Ri)ᵀ R = Rz(θ₁) Ry(θ₂) Rx(θ₃).
Values RpsJointValues(const PlatformPose& x) {
  Values q;
  for (int i = 0; i < 3; ++i) {
    const RpsLeg& leg = kRpsLegs[i];
    const std::string n = std::to_string(i + 1);
    const Vector3d dir = (x.p + x.rotation * leg.b - leg.a) / leg.length;
    const Vector3d z = Vector3d::UnitZ();
    const double theta = std::atan2(z.cross(dir).dot(leg.w), z.dot(dir));
    const Matrix3d rel = Eigen::AngleAxisd(theta, leg.w).toRotationMatrix().transpose() * x.rotation;
    q["R" + n + ".theta"] = theta;
    q["L" + n + ".d"] = leg.length;
    q["S" + n + ".theta1"] = std::atan2(rel(1, 0), rel(0, 0));
    q["S" + n + ".theta2"] = std::asin(-rel(2, 0));
    q["S" + n + ".theta3"] = std::atan2(rel(2, 1), rel(2, 2));
  }
  return q;
}

TEST(AssemblyCasesTest, ThreeRpsEquationsVanishExactlyAtItsAssemblyModes) {
  const Problem m = LoadAssembly("3-rps");
  const FileAssembly file = ReadFileAssembly("3-rps");
  ASSERT_TRUE(m.is_assembly());
  const AssemblyFormulation f(*m.assembly, m.assembly_formulation);
  const EquationSystem& system = f.system();
  EXPECT_EQ(system.num_variables(), 12);  // 3 revolute and 9 spherical angles
  EXPECT_EQ(system.primary_equations().size(), 12u);
  EXPECT_EQ(f.loops().independent, 2);
  for (const JointVariableInfo& v : f.joint_variables()) {
    EXPECT_EQ(v.role, v.kind == VariableKind::kLength ? VariableRole::kDriven : VariableRole::kUnknown)
        << v.name;
  }

  // The thesis reports 8 real assembly modes (Table 6.8); Newton finds as many, and each
  // closes the file's joints with the file's frames.
  const std::vector<PlatformPose> poses = RpsModes();
  EXPECT_EQ(poses.size(), 8u);
  ASSERT_FALSE(poses.empty());

  auto unknowns_of = [&](const Values& q) {
    std::vector<double> x(system.num_variables());
    for (const JointVariableInfo& v : f.joint_variables()) {
      if (v.role == VariableRole::kUnknown) x[v.unknown] = q.at(v.name);
    }
    return x;
  };
  int far_angles = 0, near_angles = 0;  // over the modes: both charts are exercised
  for (const PlatformPose& pose : poses) {
    const Values q = RpsJointValues(pose);
    const JointCheck check = CheckJoints(file, q);
    ASSERT_LT(check.closure, 1e-10);
    const Matrix4d& platform = check.poses.at("platform");
    const Matrix3d rotation_error = platform.topLeftCorner(3, 3) - pose.rotation;
    const Vector3d position_error = platform.col(3).head(3) - pose.p;
    EXPECT_LT(rotation_error.cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT(position_error.cwiseAbs().maxCoeff(), 1e-10);

    const std::vector<double> unknowns = unknowns_of(q);
    EXPECT_LT(f.ClosureResidual(unknowns), 1e-10);
    const std::vector<double> all = f.JointValues(unknowns);
    for (size_t i = 0; i < all.size(); ++i) {
      EXPECT_NEAR(all[i], q.at(f.joint_variables()[i].name), 1e-15) << f.joint_variables()[i].name;
    }
    const std::vector<Eigen::Matrix4d> body_poses = f.BodyPoses(unknowns);
    for (size_t b = 0; b < body_poses.size(); ++b) {
      EXPECT_LT((body_poses[b] - check.poses.at(f.assembly().bodies()[b].name)).cwiseAbs().maxCoeff(), 1e-10);
    }

    // Chart coordinates: each angle in the chart where |t| ≤ 1 (the far chart is θ − π).
    Monomial far = 0;
    std::vector<double> x = unknowns;
    for (int k = 0; k < system.num_variables(); ++k) {
      if (system.variables()[k].kind != VariableKind::kAngle) continue;
      const bool in_far = std::abs(Wrap(unknowns[k])) > kPi / 2;
      if (in_far) far |= Monomial{1} << k;
      ++(in_far ? far_angles : near_angles);
      x[k] = std::tan(Wrap(unknowns[k] - (in_far ? kPi : 0.0)) / 2);
    }
    for (int j = 0; j < system.num_equations(); ++j) {
      EXPECT_LT(std::abs(system.ChartPolynomial(j, far).Evaluate(x)), 1e-9) << "equation " << j;
    }
    // Moving any one variable a little opens some equation, and the loops.
    for (int k = 0; k < system.num_variables(); ++k) {
      std::vector<double> moved = x;
      moved[k] += 1e-3;
      double largest = 0;
      for (int j = 0; j < system.num_equations(); ++j) {
        largest = std::max(largest, std::abs(system.ChartPolynomial(j, far).Evaluate(moved)));
      }
      EXPECT_GT(largest, 1e-6) << system.variables()[k].name;
      std::vector<double> moved_angles = unknowns;
      moved_angles[k] += 1e-3;
      Values moved_q = q;
      moved_q[system.variables()[k].name] += 1e-3;
      EXPECT_GT(f.ClosureResidual(moved_angles), 1e-5) << system.variables()[k].name;
      EXPECT_GT(CheckJoints(file, moved_q).closure, 1e-5) << system.variables()[k].name;
    }
  }

  EXPECT_GT(far_angles, 0);
  EXPECT_GT(near_angles, 0);
  ::testing::Test::RecordProperty("3-rps angles in the far chart (of 96)", std::to_string(far_angles));

  // ClosureResidual is the largest entry of Π(step transforms) − I over the loops: the
  // same quantity from this test's matrices, at random joint values.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int trial = 0; trial < 20; ++trial) {
    Values q = RpsJointValues(poses.front());
    for (const Variable& v : system.variables()) q[v.name] = angle(rng);
    double own = 0;
    for (int l = 0; l < f.loops().independent; ++l) {
      Matrix4d product = Matrix4d::Identity();
      for (const JointStep& step : f.loops().loops[l].steps) {
        const FileJoint& j = file.Joint(f.assembly().joints()[step.joint].name);
        product = product * (step.forward ? Relative(j, q) : Relative(j, q).inverse());
      }
      own = std::max(own, (product - Matrix4d::Identity()).cwiseAbs().maxCoeff());
    }
    EXPECT_NEAR(f.ClosureResidual(unknowns_of(q)), own, 1e-12);
    EXPECT_GT(own, 1e-3);
  }
}

// Thesis Table 6.8: the default strategy (the planner eliminates both chords' spherical
// joints) finds the 8 assembly modes, certified, in about a second; each is one of the
// modes found above by Newton on the platform pose, and closes the file's joints.
TEST(AssemblyCasesTest, ThreeRpsDefaultStrategyFindsTheEightModesCertified) {
  const Problem m = LoadAssembly("3-rps");
  const FileAssembly file = ReadFileAssembly("3-rps");
  StatusOr<SolveReport> report = SolveMechanism(m, m.solver);
  ASSERT_TRUE(report.ok()) << report.status().message();
  const SolveReport& r = *report;
  EXPECT_EQ(r.strategy, "auto");
  EXPECT_EQ(r.eliminated.size(), 6u) << r.strategy_reason;  // two spherical joints
  EXPECT_TRUE(r.summary.complete());
  const std::vector<PlatformPose> poses = RpsModes();
  ASSERT_EQ(poses.size(), 8u);
  ASSERT_EQ(r.solutions.solutions.size(), 8u);
  ASSERT_TRUE(r.assembly.has_value());
  std::vector<int> matched(poses.size(), 0);
  for (size_t s = 0; s < r.solutions.solutions.size(); ++s) {
    EXPECT_TRUE(r.solutions.solutions[s].certified) << "mode " << s + 1;
    const Values q = NamedValues(*r.assembly, r.assembly->configurations[s].joint_values);
    EXPECT_LT(CheckJoints(file, q).closure, 1e-9) << "mode " << s + 1;
    for (size_t k = 0; k < poses.size(); ++k) {
      matched[k] += MaxAngleDifference(RpsJointValues(poses[k]), q) < 1e-8;
    }
  }
  for (size_t k = 0; k < poses.size(); ++k) EXPECT_EQ(matched[k], 1) << "Newton mode " << k;
}

}  // namespace
}  // namespace constraint
