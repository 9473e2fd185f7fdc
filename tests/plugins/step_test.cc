// The STEP plugin: assemblies built with OpenCASCADE in the test, written as STEP, read
// back, joints inferred or read from a side file, solved, written per mode, read again
// and checked geometrically on the output shapes; the real STEP files of data/step.
#include <gtest/gtest.h>

#ifndef CONSTRAINT_HAVE_STEP

TEST(StepPlugin, Available) {
  GTEST_SKIP() << "built without the STEP plugin (CONSTRAINT_WITH_OCCT=OFF or OpenCASCADE not "
                  "found): install OpenCASCADE with scripts/deps.sh";
}

#else

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRep_Builder.hxx>
#include <Eigen/Geometry>
#include <TopoDS_Compound.hxx>
#include <gp_Ax2.hxx>
#include <gp_Dir.hxx>
#include <gp_Pnt.hxx>

#include "constraint/pipeline/solve_mechanism.h"
#include "constraint/step/joint_file.h"
#include "constraint/step/joint_inference.h"
#include "constraint/step/part_features.h"
#include "constraint/step/step_assembly.h"
#include "constraint/step/step_mechanism.h"
#include "constraint/step/step_reader.h"

namespace constraint::step {
namespace {

constexpr double kPinRadius = 0.05;

std::string TempPath(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / "constraint_step_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string DataPath(const std::string& name) { return std::string(CONSTRAINT_DATA_DIR) + "/step/" + name; }

// A z-axis cylinder of radius kPinRadius at (x, 0) from z0 to z1.
TopoDS_Shape Pin(double x, double z0, double z1) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, 0, z0), gp::DZ()), kPinRadius, z1 - z0).Shape();
}

// A link along its local x axis: a bar from x = 0 to `length` (with margins) in the
// layer z0…z1, with pin holes at `holes` and pins from pin_z0 to pin_z1 at `pins`.
TopoDS_Shape Link(double length, double z0, double z1, std::vector<double> holes,
                  std::vector<double> pins, double pin_z0, double pin_z1) {
  TopoDS_Shape bar = BRepPrimAPI_MakeBox(gp_Pnt(-0.15, -0.1, z0), gp_Pnt(length + 0.15, 0.1, z1)).Shape();
  for (double x : holes) bar = BRepAlgoAPI_Cut(bar, Pin(x, z0 - 0.1, z1 + 0.1)).Shape();
  TopoDS_Compound compound;
  BRep_Builder builder;
  builder.MakeCompound(compound);
  builder.Add(compound, bar);
  for (double x : pins) builder.Add(compound, Pin(x, pin_z0, pin_z1));
  return compound;
}

// A placement in the xy plane: a turn by `angle` about z, then a shift to (x, y).
Eigen::Matrix4d PlanarPlacement(double x, double y, double angle) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  m(0, 3) = x;
  m(1, 3) = y;
  return m;
}

// The planar four-bar of data/assemblies/four-bar.json (ground 3.5, crank 1, coupler 3,
// rocker 2.5) at crank angle 0.4 on its upper branch, with real pins in real holes.
std::vector<NewPart> FourBarParts() {
  const double crank = 0.4;
  const Eigen::Vector2d b(std::cos(crank), std::sin(crank)), d(3.5, 0);
  // C: |C − B| = 3, |C − D| = 2.5, above the line BD.
  const Eigen::Vector2d bd = d - b;
  const double l = bd.norm(), a = (9.0 - 6.25 + l * l) / (2 * l), h = std::sqrt(9.0 - a * a);
  const Eigen::Vector2d u = bd / l, c = b + a * u + h * Eigen::Vector2d(-u.y(), u.x());
  std::vector<NewPart> parts(4);
  parts[0] = {"ground", Link(3.5, 0.0, 0.2, {}, {0.0, 3.5}, 0.1, 0.55), Eigen::Matrix4d::Identity(),
              Rgb{0.5, 0.5, 0.5}};
  parts[1] = {"crank", Link(1.0, 0.3, 0.5, {0.0}, {1.0}, 0.4, 0.85), PlanarPlacement(0, 0, crank),
              Rgb{0.8, 0.1, 0.1}};
  parts[2] = {"coupler", Link(3.0, 0.6, 0.8, {0.0, 3.0}, {}, 0, 0),
              PlanarPlacement(b.x(), b.y(), std::atan2((c - b).y(), (c - b).x())), Rgb{0.1, 0.6, 0.1}};
  parts[3] = {"rocker", Link(2.5, 0.3, 0.5, {0.0}, {2.5}, 0.4, 0.85),
              PlanarPlacement(d.x(), d.y(), std::atan2((c - d).y(), (c - d).x())), Rgb{0.1, 0.1, 0.8}};
  return parts;
}

// The Bennett linkage: links a, b, a, b with twists α, β, α, β, a / sin α = b / sin β and
// no offsets. Frame k has its z axis on joint axis k and its x axis along the common
// normal to axis k + 1 (mod 4), which link k spans: W₀ = I and
// W_{k+1} = W_k · Tx(a_k) · Rx(α_k) · Rz(θ_{k+1}).
struct Bennett {
  double a = 1.0, alpha = std::numbers::pi / 3, beta = 2 * std::numbers::pi / 9;

  double Length(int k) const { return k % 2 == 0 ? a : a * std::sin(beta) / std::sin(alpha); }
  double Twist(int k) const { return k % 2 == 0 ? alpha : beta; }

  // Tx(a_k) · Rx(α_k) · Rz(θ): from frame k to frame k + 1.
  Eigen::Matrix4d Step(int k, double theta) const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = (Eigen::AngleAxisd(Twist(k), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    m(0, 3) = Length(k);
    return m;
  }

  // The joint angles θ₀…θ₃ for θ₁ = theta, in closed form:
  // tan(θ₀/2) · tan(θ₁/2) = sin((β + α)/2) / sin((β − α)/2), θ₂ = −θ₀, θ₃ = −θ₁.
  std::vector<double> Angles(double theta) const {
    const double k = std::sin((beta + alpha) / 2) / std::sin((beta - alpha) / 2);
    const double theta0 = 2 * std::atan(k / std::tan(theta / 2));
    return {theta0, theta, -theta0, -theta};
  }

  // W₀…W₃ for θ₁ = theta.
  std::vector<Eigen::Matrix4d> Frames(double theta) const {
    const std::vector<double> t = Angles(theta);
    std::vector<Eigen::Matrix4d> w = {Eigen::Matrix4d::Identity()};
    for (int k = 0; k < 3; ++k) w.push_back(w.back() * Step(k, t[k + 1]));
    return w;
  }

  // How far the loop is from closing: W₃ · Tx(a₃) · Rx(α₃) · Rz(θ₀) against W₀ = I.
  double ClosureDefect(double theta) const {
    return (Frames(theta)[3] * Step(3, Angles(theta)[0]) - Eigen::Matrix4d::Identity())
        .cwiseAbs()
        .maxCoeff();
  }
};

// Link k of a Bennett linkage in its frame: a bar along x in the layer z = 0.05…0.2 with
// a pin hole on axis k (the z axis) and, at x = `length`, a pin along axis k + 1 (z
// turned by `twist` about x) from −0.5 to 0.5 about the common normal's foot.
TopoDS_Shape BennettLink(double length, double twist) {
  TopoDS_Shape bar = BRepPrimAPI_MakeBox(gp_Pnt(-0.15, -0.1, 0.05), gp_Pnt(length + 0.15, 0.1, 0.2)).Shape();
  bar = BRepAlgoAPI_Cut(bar, Pin(0.0, -0.05, 0.3)).Shape();
  const double s = std::sin(twist), c = std::cos(twist);
  TopoDS_Compound compound;
  BRep_Builder builder;
  builder.MakeCompound(compound);
  builder.Add(compound, bar);
  builder.Add(compound, BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(length, 0.5 * s, -0.5 * c), gp_Dir(0, -s, c)),
                                                 kPinRadius, 1.0)
                            .Shape());
  return compound;
}

// Writes `parts` as a STEP file and reads it back.
StepAssembly WriteAndRead(const std::string& name, const std::vector<NewPart>& parts) {
  StatusOr<StepAssembly> created = CreateStepAssembly(name, parts);
  EXPECT_TRUE(created.ok()) << created.status().message();
  const std::string path = TempPath(name + ".step");
  const Status written = WriteStepAssembly(*created, created->Placements(), path);
  EXPECT_TRUE(written.ok()) << written.message();
  StatusOr<StepAssembly> read = ReadStepAssembly(path);
  EXPECT_TRUE(read.ok()) << read.status().message();
  return *read;
}

// The face `face` of part `part` of `step`, in the world.
FaceFeature WorldFace(const StepAssembly& step, int part, int face) {
  const std::vector<FaceFeature> faces = FaceFeatures(step.parts[part].shape);
  EXPECT_LE(face, static_cast<int>(faces.size()));
  return Transformed(faces.at(face - 1), step.parts[part].placement);
}

// The two faces' axis lines coincide: parallel, and each point on the other's line.
void ExpectCoaxial(const FaceFeature& a, const FaceFeature& b, double tol, const std::string& what) {
  ASSERT_EQ(a.kind, FaceKind::kCylinder) << what;
  ASSERT_EQ(b.kind, FaceKind::kCylinder) << what;
  EXPECT_LE(a.direction.cross(b.direction).norm(), tol) << what;
  EXPECT_LE((b.point - a.point).cross(a.direction).norm(), tol) << what;
}

int PartIndex(const StepAssembly& step, const std::string& name) {
  StatusOr<int> p = step.FindPart(name);
  EXPECT_TRUE(p.ok()) << p.status().message();
  return p.ok() ? *p : -1;
}

// The cylindrical face of `part` whose axis passes through world point (x, y, ·).
int CylinderThrough(const StepAssembly& step, int part, double x, double y) {
  const std::vector<FaceFeature> faces = FaceFeatures(step.parts[part].shape);
  for (const FaceFeature& f : faces) {
    const FaceFeature w = Transformed(f, step.parts[part].placement);
    if (w.kind == FaceKind::kCylinder &&
        (Eigen::Vector3d(x, y, w.point.z()) - w.point).cross(w.direction).norm() < 1e-9) {
      return f.index;
    }
  }
  ADD_FAILURE() << "no cylinder through (" << x << ", " << y << ") on " << step.parts[part].name;
  return 0;
}

TEST(StepAssembly, FourBarRoundTripInferSolveWriteCheck) {
  const StepAssembly step = WriteAndRead("four-bar", FourBarParts());
  ASSERT_EQ(step.parts.size(), 4u);
  EXPECT_EQ(step.parts[1].name, "crank");
  ASSERT_TRUE(step.parts[1].color.has_value());
  EXPECT_NEAR((*step.parts[1].color)[0], 0.8, 1e-3);
  EXPECT_LT((step.parts[1].placement - PlanarPlacement(0, 0, 0.4)).cwiseAbs().maxCoeff(), 1e-12);

  // Exactly the four pins in their holes.
  const std::vector<JointCandidate> candidates = InferJoints(step);
  ASSERT_EQ(candidates.size(), 4u);
  std::vector<std::pair<int, int>> pairs;
  for (const JointCandidate& c : candidates) {
    EXPECT_EQ(c.match, FeatureMatch::kCoaxialCylinders);
    EXPECT_NEAR(c.radius_a, kPinRadius, 1e-12);
    EXPECT_NEAR(c.radius_b, kPinRadius, 1e-12);
    pairs.emplace_back(c.part_a, c.part_b);
  }
  EXPECT_EQ(pairs, (std::vector<std::pair<int, int>>{{0, 1}, {0, 3}, {1, 2}, {2, 3}}));

  // Drive the crank 0.3 rad on from the file's placement: two assembly modes.
  std::vector<StepJoint> joints;
  for (size_t i = 0; i < candidates.size(); ++i) {
    joints.push_back(candidates[i].ToJoint(std::string(1, static_cast<char>('A' + i))));
  }
  joints[0].variables = {{.value = 0.3}};
  const int ground = PartIndex(step, "ground");
  StatusOr<StepMechanism> mechanism = MakeStepMechanism(step, joints, std::vector<int>{ground});
  ASSERT_TRUE(mechanism.ok()) << mechanism.status().message();
  StatusOr<SolveReport> report = SolveAssembly(mechanism->assembly, SolverOptions{});
  ASSERT_TRUE(report.ok()) << report.status().message();
  const AssemblyReport& result = *report->assembly;
  ASSERT_EQ(result.configurations.size(), 2u);

  for (size_t m = 0; m < result.configurations.size(); ++m) {
    const std::vector<Eigen::Matrix4d> placements =
        PartPlacements(step, *mechanism, result.configurations[m].poses, result.pose_reference);
    const std::string path = TempPath("four-bar-mode" + std::to_string(m + 1) + ".step");
    const Status written = WriteStepAssembly(step, placements, path);
    ASSERT_TRUE(written.ok()) << written.message();
    StatusOr<StepAssembly> out = ReadStepAssembly(path);
    ASSERT_TRUE(out.ok()) << out.status().message();
    ASSERT_EQ(out->parts.size(), 4u);
    for (size_t p = 0; p < 4; ++p) {
      EXPECT_EQ(out->parts[p].path, step.parts[p].path);  // names and tree kept
      EXPECT_EQ(out->parts[p].color.has_value(), step.parts[p].color.has_value());
      EXPECT_LT(RigidDefect(out->parts[p].placement), 1e-12);
      EXPECT_LT((out->parts[p].placement - placements[p]).cwiseAbs().maxCoeff(), 1e-12);
    }
    // Every pin still in its hole, on the shapes as written.
    for (const JointCandidate& c : candidates) {
      ExpectCoaxial(WorldFace(*out, c.part_a, c.face_a), WorldFace(*out, c.part_b, c.face_b), 1e-9,
                    "mode " + std::to_string(m + 1) + ", parts " + out->parts[c.part_a].name + "–" +
                        out->parts[c.part_b].name);
    }
    // The crank turned by 0.3 from 0.4 (ground unchanged).
    EXPECT_LT((out->parts[1].placement - PlanarPlacement(0, 0, 0.7)).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((out->parts[0].placement - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  }
  // The two modes are the two branches: the rocker in two different places.
  const Eigen::Matrix4d r1 = PartPlacements(step, *mechanism, result.configurations[0].poses)[3];
  const Eigen::Matrix4d r2 = PartPlacements(step, *mechanism, result.configurations[1].poses)[3];
  EXPECT_GT((r1 - r2).cwiseAbs().maxCoeff(), 0.1);
}

// A slider-crank (crank 1, rod 3, slider on the x axis through the crank pivot) whose
// revolutes are named by face in a side file and whose prismatic joint has explicit
// frames.
TEST(StepAssembly, SliderCrankSideFileSolveWriteCheck) {
  const double crank = 0.4, rod = 3.0;
  const double x0 = std::cos(crank) + std::sqrt(rod * rod - std::sin(crank) * std::sin(crank));
  const Eigen::Vector2d b(std::cos(crank), std::sin(crank));
  std::vector<NewPart> parts(4);
  parts[0] = {"ground", Link(0.5, 0.0, 0.2, {}, {0.0}, 0.1, 0.55), Eigen::Matrix4d::Identity(), {}};
  parts[1] = {"crank", Link(1.0, 0.3, 0.5, {0.0}, {1.0}, 0.4, 0.85), PlanarPlacement(0, 0, crank), {}};
  parts[2] = {"rod", Link(rod, 0.6, 0.8, {0.0}, {rod}, 0.25, 0.7),
              PlanarPlacement(b.x(), b.y(), std::atan2(-b.y(), x0 - b.x())), {}};
  parts[3] = {"slider", Link(0.0, 0.3, 0.5, {0.0}, {}, 0, 0), PlanarPlacement(x0, 0, 0), {}};
  const StepAssembly step = WriteAndRead("slider-crank", parts);
  ASSERT_EQ(step.parts.size(), 4u);
  const int g = PartIndex(step, "ground"), c = PartIndex(step, "crank"), r = PartIndex(step, "rod"),
            s = PartIndex(step, "slider");
  auto face = [&](int part, double x, double y) { return std::to_string(CylinderThrough(step, part, x, y)); };
  const std::string joints_path = TempPath("slider-crank.json");
  std::ofstream(joints_path) << R"({
    "format": "constraint-step-joints/1",
    "fixed": ["ground"],
    "joints": [
      {"name": "A", "type": "revolute", "a": {"part": "ground", "face": )" << face(g, 0, 0) << R"(},
       "b": {"part": "crank", "face": )" << face(c, 0, 0) << R"(}, "value": 0.3},
      {"name": "B", "type": "revolute", "a": {"part": "crank", "face": )" << face(c, b.x(), b.y()) << R"(},
       "b": {"part": "rod", "face": )" << face(r, b.x(), b.y()) << R"(}},
      {"name": "C", "type": "revolute", "a": {"part": "slider", "face": )" << face(s, x0, 0) << R"(},
       "b": {"part": "four-bar-unused/rod", "face": 1}},
      {"name": "S", "type": "prismatic", "a": {"part": "ground", "frame": {"z": [1, 0, 0]}},
       "b": "slider", "range": [-8, 8]}
    ]})";
  // The path of the rod is "slider-crank/rod": the wrong path above must be an error.
  StatusOr<StepMechanism> bad = ReadJointFile(joints_path, step);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("joints[2] (C).b.part: no part named 'four-bar-unused/rod'"),
            std::string::npos)
      << bad.status().message();
  {
    std::ifstream in(joints_path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("four-bar-unused/rod"), 19, "slider-crank/rod");
    text.replace(text.find("\"face\": 1}"), 10, "\"face\": " + face(r, x0, 0) + "}");
    std::ofstream(joints_path) << text;
  }
  StatusOr<StepMechanism> mechanism = ReadJointFile(joints_path, step);
  ASSERT_TRUE(mechanism.ok()) << mechanism.status().message();
  StatusOr<SolveReport> report = SolveAssembly(mechanism->assembly, SolverOptions{});
  ASSERT_TRUE(report.ok()) << report.status().message();
  const AssemblyReport& result = *report->assembly;
  ASSERT_EQ(result.configurations.size(), 2u);

  // Independently: the slider at x = cos θ ± √(9 − sin² θ), θ = 0.7.
  const double theta = crank + 0.3;
  const double root = std::sqrt(rod * rod - std::sin(theta) * std::sin(theta));
  std::vector<double> expected = {std::cos(theta) - root, std::cos(theta) + root}, found;
  for (size_t m = 0; m < 2; ++m) {
    const std::vector<Eigen::Matrix4d> placements =
        PartPlacements(step, *mechanism, result.configurations[m].poses, result.pose_reference);
    const std::string path = TempPath("slider-crank-mode" + std::to_string(m + 1) + ".step");
    ASSERT_TRUE(WriteStepAssembly(step, placements, path).ok());
    StatusOr<StepAssembly> out = ReadStepAssembly(path);
    ASSERT_TRUE(out.ok()) << out.status().message();
    const std::string mode = "mode " + std::to_string(m + 1);
    // The pins in their holes, on the written shapes (faces found in the input file).
    ExpectCoaxial(WorldFace(*out, g, CylinderThrough(step, g, 0, 0)),
                  WorldFace(*out, c, CylinderThrough(step, c, 0, 0)), 1e-9, mode + " A");
    ExpectCoaxial(WorldFace(*out, c, CylinderThrough(step, c, b.x(), b.y())),
                  WorldFace(*out, r, CylinderThrough(step, r, b.x(), b.y())), 1e-9, mode + " B");
    ExpectCoaxial(WorldFace(*out, s, CylinderThrough(step, s, x0, 0)),
                  WorldFace(*out, r, CylinderThrough(step, r, x0, 0)), 1e-9, mode + " C");
    const Eigen::Matrix4d& slider = out->parts[s].placement;
    EXPECT_LT((slider.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(slider(1, 3), 0.0, 1e-12);
    found.push_back(slider(0, 3));
  }
  std::sort(found.begin(), found.end());
  EXPECT_NEAR(found[0], expected[0], 1e-9);
  EXPECT_NEAR(found[1], expected[1], 1e-9);
}

// A spatial, overconstrained loop: the Bennett linkage (a = 1, α = 60°, β = 40°) with
// real pins in real holes on four skew axes, closed at θ₁ = 2.5. Grübler counts −2, yet
// it moves (dimension 1); driving one joint makes it rigid with isolated modes, each of
// them the closed form at the driven angle.
TEST(StepAssembly, BennettSpatialOverconstrainedInferSolveWriteCheck) {
  const Bennett bennett;
  const double theta = 2.5, drive = 0.3;
  ASSERT_LT(bennett.ClosureDefect(theta), 1e-12);
  const std::vector<Eigen::Matrix4d> frames = bennett.Frames(theta);
  const std::vector<std::string> names = {"ground", "link1", "link2", "link3"};
  const std::vector<Rgb> colors = {{0.5, 0.5, 0.5}, {0.8, 0.1, 0.1}, {0.1, 0.6, 0.1}, {0.1, 0.1, 0.8}};
  std::vector<NewPart> parts(4);
  for (int k = 0; k < 4; ++k) {
    parts[k] = {names[k], BennettLink(bennett.Length(k), bennett.Twist(k)), frames[k], colors[k]};
  }
  const StepAssembly step = WriteAndRead("bennett", parts);
  ASSERT_EQ(step.parts.size(), 4u);
  for (size_t p = 0; p < 4; ++p) {
    EXPECT_EQ(step.parts[p].name, names[p]);
    EXPECT_LT((step.parts[p].placement - frames[p]).cwiseAbs().maxCoeff(), 1e-12) << names[p];
  }

  // Exactly the four pins in their holes: link k's pin in link k + 1's hole.
  const std::vector<JointCandidate> candidates = InferJoints(step);
  ASSERT_EQ(candidates.size(), 4u);
  std::vector<std::pair<int, int>> pairs;
  for (const JointCandidate& c : candidates) {
    EXPECT_EQ(c.match, FeatureMatch::kCoaxialCylinders);
    EXPECT_EQ(c.type, JointType::kRevolute);
    EXPECT_NEAR(c.radius_a, kPinRadius, 1e-12);
    EXPECT_NEAR(c.radius_b, kPinRadius, 1e-12);
    pairs.emplace_back(c.part_a, c.part_b);
  }
  ASSERT_EQ(pairs, (std::vector<std::pair<int, int>>{{0, 1}, {0, 3}, {1, 2}, {2, 3}}));
  std::vector<StepJoint> joints;
  for (size_t i = 0; i < candidates.size(); ++i) {
    joints.push_back(candidates[i].ToJoint(std::string(1, static_cast<char>('A' + i))));
  }
  const int ground = PartIndex(step, "ground");

  // Free: a one-dimensional motion set where Grübler–Kutzbach counts 6·3 − 4·5 = −2.
  {
    StatusOr<StepMechanism> mechanism = MakeStepMechanism(step, joints, std::vector<int>{ground});
    ASSERT_TRUE(mechanism.ok()) << mechanism.status().message();
    SolverOptions options;
    options.sigma = 1e-2;
    StatusOr<SolveReport> report = SolveAssembly(mechanism->assembly, options);
    ASSERT_TRUE(report.ok()) << report.status().message();
    ASSERT_TRUE(report->assembly.has_value());
    const MobilityReport& mobility = report->assembly->mobility;
    EXPECT_EQ(mobility.grubler, -2);
    EXPECT_EQ(mobility.dimension, 1);
    EXPECT_EQ(mobility.found, 1);
    EXPECT_EQ(mobility.dependent_conditions, 3);
    EXPECT_NE(mobility.verdict.find("overconstrained"), std::string::npos) << mobility.verdict;
  }

  // Driven: joint A (ground–link1, on axis 1) turned by 0.3 from the file's placement,
  // which turns θ₁ by ±0.3 as the joint's z axis runs along axis 1 or against it.
  joints[0].variables = {{.value = drive}};
  const Eigen::Vector3d joint_z =
      step.parts[candidates[0].part_a].placement.topLeftCorner<3, 3>() * candidates[0].frame_a.z;
  const double sign = joint_z.dot(frames[1].col(2).head<3>()) > 0 ? 1.0 : -1.0;
  EXPECT_NEAR(std::abs(joint_z.normalized().dot(frames[1].col(2).head<3>())), 1.0, 1e-12);
  const double driven = theta + sign * drive;
  ASSERT_LT(bennett.ClosureDefect(driven), 1e-12);
  const std::vector<Eigen::Matrix4d> expected = bennett.Frames(driven);

  StatusOr<StepMechanism> mechanism = MakeStepMechanism(step, joints, std::vector<int>{ground});
  ASSERT_TRUE(mechanism.ok()) << mechanism.status().message();
  StatusOr<SolveReport> report = SolveAssembly(mechanism->assembly, SolverOptions{});
  ASSERT_TRUE(report.ok()) << report.status().message();
  const AssemblyReport& result = *report->assembly;
  ASSERT_GE(result.configurations.size(), 1u);
  EXPECT_EQ(result.mobility.found, 0);

  for (size_t m = 0; m < result.configurations.size(); ++m) {
    const std::string mode = "mode " + std::to_string(m + 1);
    const std::vector<Eigen::Matrix4d> placements =
        PartPlacements(step, *mechanism, result.configurations[m].poses, result.pose_reference);
    const std::string path = TempPath("bennett-mode" + std::to_string(m + 1) + ".step");
    const Status written = WriteStepAssembly(step, placements, path);
    ASSERT_TRUE(written.ok()) << written.message();
    StatusOr<StepAssembly> out = ReadStepAssembly(path);
    ASSERT_TRUE(out.ok()) << out.status().message();
    ASSERT_EQ(out->parts.size(), 4u);
    for (size_t p = 0; p < 4; ++p) {
      EXPECT_EQ(out->parts[p].path, step.parts[p].path);
      EXPECT_LT(RigidDefect(out->parts[p].placement), 1e-12);
      EXPECT_LT((out->parts[p].placement - placements[p]).cwiseAbs().maxCoeff(), 1e-12);
      // Independently: the closed form at the driven angle.
      EXPECT_LT((out->parts[p].placement - expected[p]).cwiseAbs().maxCoeff(), 1e-9)
          << mode << " " << names[p];
    }
    // Every pin still in its hole on its skew axis, on the shapes as written.
    for (const JointCandidate& c : candidates) {
      ExpectCoaxial(WorldFace(*out, c.part_a, c.face_a), WorldFace(*out, c.part_b, c.face_b), 1e-9,
                    mode + ", parts " + out->parts[c.part_a].name + "–" + out->parts[c.part_b].name);
    }
    EXPECT_LT((out->parts[0].placement - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(StepAssembly, RealFilesLoadWithTreeAndRigidPlacements) {
  struct Case {
    const char* file;
    size_t parts;
  };
  for (const Case& c : {Case{"as1-oc-214.stp", 18}, Case{"as1_pe_203.stp", 18}, Case{"eight_cyl.stp", 8},
                        Case{"stp_multiple_shp_at_root.stp", 3}}) {
    SCOPED_TRACE(c.file);
    StatusOr<StepAssembly> step = ReadStepAssembly(DataPath(c.file));
    ASSERT_TRUE(step.ok()) << step.status().message();
    EXPECT_EQ(step->parts.size(), c.parts);
    for (const StepPart& part : step->parts) {
      EXPECT_LT(RigidDefect(part.placement), 1e-9) << part.path;
      EXPECT_FALSE(part.shape.IsNull()) << part.path;
      EXPECT_FALSE(FaceFeatures(part.shape).empty()) << part.path;
      // The tree leads from a root to every part.
      int depth = 0;
      for (int n = part.node; n >= 0; n = step->tree[n].parent) ++depth;
      EXPECT_GE(depth, 1);
    }
    // Inference runs on real geometry and writing back with unchanged placements works.
    (void)InferJoints(*step);
    EXPECT_TRUE(WriteStepAssembly(*step, step->Placements(), TempPath(std::string("copy-") + c.file)).ok());
    EXPECT_EQ(step->FindPart("no-such-part").status().code(), StatusCode::kNotFound);
  }
  // Without a document there is nothing to write back into yet.
  StepAssembly empty;
  EXPECT_EQ(WriteStepAssembly(empty, {}, TempPath("empty.stp")).code(), StatusCode::kFailedPrecondition);
}

// AS1's cylinders are exported as rational B-splines: each of the six bolts is found
// coaxial with its nut and with the plate, the rod with both brackets, and the AP203 and
// AP214 exports (inches and millimetres) give the same candidates.
TEST(StepAssembly, As1BoltsInHolesAreCoaxialCandidates) {
  std::vector<size_t> counts;
  for (const char* file : {"as1-oc-214.stp", "as1_pe_203.stp"}) {
    SCOPED_TRACE(file);
    StatusOr<StepAssembly> step = ReadStepAssembly(DataPath(file));
    ASSERT_TRUE(step.ok()) << step.status().message();
    InferenceOptions options;
    options.linear_tolerance = 1e-4;  // the files' model precision (mm)
    const std::vector<JointCandidate> candidates = InferJoints(*step, options);
    auto lower = [](std::string s) {
      for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      return s;
    };
    // The path down to the nut-bolt assembly occurrence.
    auto group = [&](const std::string& path) {
      const size_t at = lower(path).find("bolt");
      return path.substr(0, path.find('/', at));
    };
    auto coaxial = [&](int part, const std::string& other) {
      int n = 0;
      for (const JointCandidate& c : candidates) {
        if (c.match != FeatureMatch::kCoaxialCylinders || (c.part_a != part && c.part_b != part)) continue;
        const StepPart& o = step->parts[c.part_a == part ? c.part_b : c.part_a];
        n += lower(o.name).find(other) != std::string::npos &&
             // a nut of the same nut-bolt assembly, or any part otherwise
             (other != "nut" || group(o.path) == group(step->parts[part].path));
      }
      return n;
    };
    int bolts = 0, rods = 0;
    for (size_t p = 0; p < step->parts.size(); ++p) {
      const std::string name = lower(step->parts[p].name);
      if (name.find("bolt") != std::string::npos) {
        ++bolts;
        EXPECT_EQ(coaxial(static_cast<int>(p), "nut"), 1) << step->parts[p].path;
        EXPECT_EQ(coaxial(static_cast<int>(p), "plate"), 1) << step->parts[p].path;
      }
      if (name.find("rod") != std::string::npos) {
        ++rods;
        EXPECT_EQ(coaxial(static_cast<int>(p), "bracket"), 2) << step->parts[p].path;
      }
    }
    EXPECT_EQ(bolts, 6);
    EXPECT_EQ(rods, 1);
    counts.push_back(candidates.size());
  }
  EXPECT_EQ(counts[0], counts[1]);
}

TEST(StepAssembly, BadInputIsAOneLineErrorNamingTheFile) {
  StatusOr<StepAssembly> missing = ReadStepAssembly(TempPath("no-such-file.step"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("no-such-file.step: cannot open"), std::string::npos);

  const std::string corrupt = TempPath("corrupt.step");
  std::ofstream(corrupt) << "ISO-10303-21;\nHEADER;\nthis is not STEP at all (((\n";
  StatusOr<StepAssembly> bad = ReadStepAssembly(corrupt);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message().rfind(corrupt + ": ", 0), 0u) << bad.status().message();
  EXPECT_EQ(bad.status().message().find('\n'), std::string::npos);

  const std::string empty = TempPath("empty.step");
  std::ofstream(empty) << "";
  StatusOr<StepAssembly> nothing = ReadStepAssembly(empty);
  ASSERT_FALSE(nothing.ok());
  EXPECT_EQ(nothing.status().message().rfind(empty + ": ", 0), 0u) << nothing.status().message();
}

TEST(StepAssembly, SideFileErrorsNameTheItem) {
  const StepAssembly step = WriteAndRead("four-bar-errors", FourBarParts());
  const int crank = PartIndex(step, "crank");
  int plane = 0;
  for (const FaceFeature& f : FaceFeatures(step.parts[crank].shape)) {
    if (f.kind == FaceKind::kPlane && plane == 0) plane = f.index;
  }
  ASSERT_GT(plane, 0);
  auto error = [&](const std::string& joints) {
    StatusOr<JointFile> file = ParseJointFile(
        R"({"format": "constraint-step-joints/1", "fixed": ["ground"], "joints": [)" + joints + "]}",
        "j.json", step);
    if (!file.ok()) return file.status().message();
    StatusOr<StepMechanism> m = MakeStepMechanism(step, file->joints, file->fixed_parts);
    return m.ok() ? std::string("no error") : m.status().message();
  };
  EXPECT_EQ(error(R"({"name": "A", "type": "revolute", "a": "ground", "b": "crnk"})"),
            "j.json: joints[0] (A).b: no part named 'crnk' (parts: 'four-bar-errors/ground', "
            "'four-bar-errors/crank', 'four-bar-errors/coupler', 'four-bar-errors/rocker')");
  EXPECT_EQ(error(R"({"name": "A", "type": "revolute", "a": "ground", "b": {"part": "crank", "face": )" +
                  std::to_string(plane) + "}}"),
            "joint 'A': b.face: face " + std::to_string(plane) +
                " of part 'four-bar-errors/crank' is a plane, not what a revolute joint needs (a "
                "cylindrical face)");
  EXPECT_NE(error(R"({"name": "A", "type": "revolute", "a": "ground", "b": {"part": "crank", "face": 999}})")
                .find("b.face: part 'four-bar-errors/crank' has no face 999"),
            std::string::npos);
  EXPECT_NE(error(R"({"name": "A", "type": "hinge", "a": "ground", "b": "crank"})").find("(A).type: unknown"),
            std::string::npos);
  EXPECT_NE(error(R"({"name": "A", "type": "revolute", "a": "ground", "b": "crank", "colour": 1})")
                .find("(A).colour: unknown field"),
            std::string::npos);
}

// The STEP Reader: without a joints file an error says how to give one; with
// data/step's joints file for AS1, the problem of the rod turning in its two brackets.
TEST(StepAssembly, ReaderNeedsTheJointsFileAndGivesTheProblem) {
  ReaderRegistry readers;
  RegisterStepReader(&readers);
  const std::string model = DataPath("as1-oc-214.stp");
  StatusOr<Problem> none = readers.Read(model, {});
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().message(), model + ": a STEP file holds no joints: give them in a joints "
                                             "file (format constraint-step-joints/1) with --joints JOINTS.json");
  ReadOptions options;
  options.joints_path = TempPath("no-such-joints.json");
  StatusOr<Problem> missing = readers.Read(model, options);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message().rfind(options.joints_path + ": cannot open the joints file", 0), 0u)
      << missing.status().message();

  options.joints_path = DataPath("as1-oc-214-joints.json");
  StatusOr<Problem> problem = readers.Read(model, options);
  ASSERT_TRUE(problem.ok()) << problem.status().message();
  EXPECT_EQ(problem->name, "as1");  // the root product
  EXPECT_EQ(problem->path, model);
  ASSERT_TRUE(problem->is_assembly());
  const Assembly& assembly = *problem->assembly;
  ASSERT_EQ(assembly.bodies().size(), 3u);
  ASSERT_EQ(assembly.joints().size(), 2u);
  EXPECT_EQ(assembly.joints()[0].type, JointType::kRevolute);
  EXPECT_EQ(assembly.joints()[1].type, JointType::kCylindrical);
  // The placement: the fixed brackets at the world frame, the rod where the file has it
  // (along world x at (-10, 75, 60)).
  Eigen::Matrix4d rod;
  rod << 0, 0, 1, -10, 0, 1, 0, 75, -1, 0, 0, 60, 0, 0, 0, 1;
  ASSERT_EQ(problem->placement.size(), 3u);
  for (size_t b = 0; b < 3; ++b) {
    const Body& body = assembly.bodies()[b];
    const Eigen::Matrix4d expected = body.fixed ? Eigen::Matrix4d::Identity() : rod;
    EXPECT_EQ(body.fixed, body.name != "rod_1") << body.name;
    EXPECT_LT((problem->placement[b] - expected).cwiseAbs().maxCoeff(), 1e-12) << body.name;
  }
}

// Found by bench/fuzz/step_joint_file_fuzzer (minimised).
TEST(StepAssembly, SideFileFuzzFindingsAreOneLineErrors) {
  const StepAssembly step = WriteAndRead("four-bar-fuzz", FourBarParts());
  auto error = [&](const std::string& text) {
    StatusOr<JointFile> file = ParseJointFile(text, "j.json", step);
    return file.ok() ? std::string("no error") : file.status().message();
  };
  // A number beyond a double threw nlohmann's out_of_range out of ParseJointFile.
  EXPECT_EQ(error(R"({"format": "constraint-step-joints/1", "joints": [1e999]})"),
            "j.json: malformed JSON: number overflow parsing '1e999' (not a finite number)");
  // Syntax errors without the library's exception tag.
  EXPECT_EQ(error("{"), "j.json: malformed JSON: parse error at line 1, column 2: syntax error "
                        "while parsing object key - unexpected end of input; expected string "
                        "literal");
  // A misspelt top-level field was "j.json:.foriat".
  EXPECT_EQ(error(R"({"format": "constraint-step-joints/1", "foriat": 1, "joints": []})"),
            "j.json: foriat: unknown field (expected one of: format, name, description, fixed, "
            "joints, couplings)");
  // A name with a line break in it (as the mechanism fuzzer found there) stays one line.
  const std::string broken = error(R"({"format": "constraint-step-joints/1", "joints": [
                                      {"name": "A\nB", "type": "hinge", "a": "ground", "b": "crank"}]})");
  EXPECT_NE(broken.find("j.json: joints[0] (A\\nB).type: unknown joint type 'hinge'"), std::string::npos)
      << broken;
  EXPECT_EQ(broken.find('\n'), std::string::npos);
  // Face 2^32 + 1 was cast to int, silently face 1.
  EXPECT_EQ(error(R"({"format": "constraint-step-joints/1", "joints": [{"name": "A",
                     "type": "revolute", "a": {"part": "crank", "face": 4294967297}, "b": "ground"}]})"),
            "j.json: joints[0] (A).a.face: expected a face number ≥ 1");
}

}  // namespace
}  // namespace constraint::step

#endif  // CONSTRAINT_HAVE_STEP
