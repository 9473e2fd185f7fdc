// What an .asmt file's items mean (asmt_mapping.h): bodies and markers, joints (the
// compound ones as the model's chains, compound_joint.h), motions and limits, onto an
// Assembly with the file's placement.
#include "asmt_mapping.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "asmt_expression.h"
#include "constraint/algebra/nearest_rotation.h"
#include "constraint/analyze/placement.h"
#include "constraint/model/compound_joint.h"

namespace constraint::asmt_internal {
namespace {

constexpr double kPi = std::numbers::pi;
// A rotation block farther than this from orthonormal is refused; nearer than
// kSilentRotationDefect it is projected silently (the file's printing precision).
constexpr double kMaxRotationDefect = 1e-4;
constexpr double kSilentRotationDefect = 1e-9;

Eigen::Vector3d Position(const Node& item, const std::string& where) {
  const Node& f = Field(item, "Position3D", where);
  const std::vector<double> v = Row(Value(f, where), 3, where + ": Position3D");
  return {v[0], v[1], v[2]};
}

// Rotation blocks projected onto the nearest rotation, reported in one warning.
struct Repairs {
  int count = 0;
  double worst = 0.0;
  std::string worst_at;
};

Eigen::Matrix3d Rotation(const Node& item, const std::string& where, Repairs* repairs) {
  const Node& f = Field(item, "RotationMatrix", where);
  const std::string at = where + ": RotationMatrix";
  if (f.children.size() != 3) {
    Fail(at, fmt::format("expected 3 rows, got {}", f.children.size()), f.line);
  }
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    const std::vector<double> row =
        Row(f.children[static_cast<size_t>(i)], 3, fmt::format("{}: row {}", at, i + 1));
    r.row(i) << row[0], row[1], row[2];
  }
  const double defect = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = r.determinant();
  if (!(defect <= kMaxRotationDefect) || !(det > 0)) {
    Fail(at,
         fmt::format("not a rotation (max |RᵀR − I| = {:.2g}, det = {:.6g}; at most {:g} "
                     "is accepted)",
                     defect, det, kMaxRotationDefect),
         f.line);
  }
  if (defect > kSilentRotationDefect) {
    ++repairs->count;
    if (defect > repairs->worst) repairs->worst = defect, repairs->worst_at = at;
  }
  return NearestRotation(r);
}

Eigen::Matrix4d Placement(const Node& item, const std::string& where, Repairs* repairs) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 1>(0, 3) = Position(item, where);
  t.block<3, 3>(0, 0) = Rotation(item, where, repairs);
  return t;
}

// ---------------------------------------------------------------------------------------
// Geometry helpers.

Eigen::Matrix4d Trans(double x, double y, double z) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 1>(0, 3) << x, y, z;
  return t;
}
Eigen::Matrix4d Inverse(const Eigen::Matrix4d& t) {
  Eigen::Matrix4d inv = Eigen::Matrix4d::Identity();
  inv.block<3, 3>(0, 0) = t.block<3, 3>(0, 0).transpose();
  inv.block<3, 1>(0, 3) = -inv.block<3, 3>(0, 0) * t.block<3, 1>(0, 3);
  return inv;
}
// A turn by `angle` about coordinate axis `axis` (0 = x, 1 = y, 2 = z).
Eigen::Matrix4d AxisTurn(int axis, double angle) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 3>(0, 0) = Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
  return t;
}
// Exact rotations by π (and identity) as matrices, so snapped frames stay orthonormal.
Eigen::Matrix4d HalfTurn(int axis) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (int k = 0; k < 3; ++k) {
    if (k != axis) t(k, k) = -1.0;
  }
  return t;
}

// ---------------------------------------------------------------------------------------
// The mapping.

struct Marker {
  int body = 0;
  Eigen::Matrix4d frame;  // on its body
};

// How a file joint's variables can be driven and limited: which produced joint and
// variable carries its angle about, and its slide along, marker I's z axis.
struct JointHandle {
  std::string type;
  int angle_joint = -1, angle_index = -1;
  int slide_joint = -1, slide_index = -1;
  std::string marker_i, marker_j;
};

struct Bounds {
  std::optional<double> lo, hi;
};

class Mapper {
 public:
  Mapper(std::string path, const AsmtReadOptions& options)
      : path_(std::move(path)), options_(options) {}

  AsmtFile Read(const AsmtSyntax& syntax);

 private:
  void ReadMarkers(const Node& container, const std::string& prefix, int body,
                   const std::string& where);
  void ReadJoints(const Node& joints);
  void ReadCouplings(const Node& joints);
  void ReadMotions(const Node& motions, double time);
  void ReadGeneralMotion(const Node& motion, const std::string& name, double time);
  void ReadLimits(const Node& limits, double time);
  int AddBody(const std::string& name, bool fixed, const Eigen::Matrix4d& pose);
  int AddJoint(const std::string& name, JointType type, int body_a, const Eigen::Matrix4d& frame_a,
               int body_b, const Eigen::Matrix4d& frame_b);
  const Marker& FindMarker(const Node& item, std::string_view key, const std::string& where,
                           std::string* full_name);
  Eigen::Matrix4d World(const Marker& m) const {
    return poses_[static_cast<size_t>(m.body)] * m.frame;
  }
  std::string JointName(const std::string& reference) const;

  std::string path_;
  AsmtReadOptions options_;
  std::string name_;
  std::vector<std::string> warnings_;
  Repairs repairs_;
  std::vector<Body> bodies_;
  std::vector<Eigen::Matrix4d> poses_;
  std::vector<Joint> joints_;
  std::map<std::string, Marker> markers_;
  std::map<std::string, JointHandle> handles_;    // by file joint name
  std::map<std::pair<int, int>, Bounds> limits_;  // by (joint, variable)
  std::map<std::pair<int, int>, std::string> driven_by_;
  std::vector<Coupling> couplings_;  // gears, belts, racks and screws (ReadCouplings)
  double bound_ = 1.0;
};

int Mapper::AddBody(const std::string& name, bool fixed, const Eigen::Matrix4d& pose) {
  for (const Body& b : bodies_) {
    if (b.name == name)
      Fail(fmt::format("part '{}'", name), "Name: used twice (or the assembly's name)", 0);
  }
  bodies_.push_back({name, fixed});
  poses_.push_back(pose);
  return static_cast<int>(bodies_.size()) - 1;
}

int Mapper::AddJoint(const std::string& name, JointType type, int body_a,
                     const Eigen::Matrix4d& frame_a, int body_b, const Eigen::Matrix4d& frame_b) {
  Joint j;
  j.name = name;
  j.type = type;
  j.body_a = bodies_[static_cast<size_t>(body_a)].name;
  j.frame_a = Frame::FromTransform(frame_a);
  j.body_b = bodies_[static_cast<size_t>(body_b)].name;
  j.frame_b = Frame::FromTransform(frame_b);
  j.variables.resize(JointVariables(type).size());
  joints_.push_back(std::move(j));
  return static_cast<int>(joints_.size()) - 1;
}

void Mapper::ReadMarkers(const Node& container, const std::string& prefix, int body,
                         const std::string& where) {
  const Node* ref_points = container.Child("RefPoints");
  if (!ref_points) return;
  for (const Node& rp : ref_points->children) {
    const std::string rp_where = where + ": RefPoints";
    if (rp.text != "RefPoint") Fail(rp_where, fmt::format("unexpected '{}'", rp.text), rp.line);
    const Eigen::Matrix4d ref = Placement(rp, rp_where + ": RefPoint", &repairs_);
    const Node* list = rp.Child("Markers");
    if (!list) continue;
    for (const Node& m : list->children) {
      if (m.text != "Marker")
        Fail(rp_where + ": Markers", fmt::format("unexpected '{}'", m.text), m.line);
      const std::string name = TextValue(m, "Name", rp_where + ": Marker");
      const std::string m_where = fmt::format("{}: marker '{}'", where, name);
      const std::string full = prefix + "/" + name;
      if (markers_.count(full)) Fail(m_where, "Name: used twice", m.line);
      markers_[full] = Marker{body, ref * Placement(m, m_where, &repairs_)};
    }
  }
}

const Marker& Mapper::FindMarker(const Node& item, std::string_view key, const std::string& where,
                                 std::string* full_name) {
  const Node& f = Field(item, key, where);
  *full_name = Value(f, where).text;
  auto it = markers_.find(*full_name);
  if (it == markers_.end()) {
    Fail(fmt::format("{}: {}", where, key), fmt::format("no marker '{}'", *full_name), f.line);
  }
  return it->second;
}

std::string Mapper::JointName(const std::string& reference) const {
  const std::string prefix = "/" + name_ + "/";
  if (reference.rfind(prefix, 0) == 0) return reference.substr(prefix.size());
  return reference;
}

// The joint kinds this mapping takes, and the extra fields each reads.
enum class Kind {
  kUnsupported,
  kFixed,
  kRevolute,
  kCylindrical,
  kTranslational,
  kSpherical,
  kUniversal,
  kPlanar,
  kRevRev,
  kRevCyl,
  kCylSph,
  kSphSph,
  kPointInLine,
  kPointInPlane,
  kLineInPlane,
  kParallelAxes,
  kPerpendicular,
  kAngle,
  kNoRotation,
  kConstantVelocity
};

Kind KindOf(std::string_view type) {
  static const std::map<std::string_view, Kind> kKinds = {
      {"FixedJoint", Kind::kFixed},
      {"RevoluteJoint", Kind::kRevolute},
      {"CylindricalJoint", Kind::kCylindrical},
      {"TranslationalJoint", Kind::kTranslational},
      {"SphericalJoint", Kind::kSpherical},
      {"UniversalJoint", Kind::kUniversal},
      {"PlanarJoint", Kind::kPlanar},
      {"RevRevJoint", Kind::kRevRev},
      {"RevCylJoint", Kind::kRevCyl},
      {"CylSphJoint", Kind::kCylSph},
      {"SphSphJoint", Kind::kSphSph},
      {"PointInLineJoint", Kind::kPointInLine},
      {"PointInPlaneJoint", Kind::kPointInPlane},
      {"LineInPlaneJoint", Kind::kLineInPlane},
      {"ParallelAxesJoint", Kind::kParallelAxes},
      {"PerpendicularJoint", Kind::kPerpendicular},
      {"AngleJoint", Kind::kAngle},
      {"NoRotationJoint", Kind::kNoRotation},
      {"ConstantVelocityJoint", Kind::kConstantVelocity}};
  auto it = kKinds.find(type);
  return it == kKinds.end() ? Kind::kUnsupported : it->second;
}

bool HasDistance(Kind k) {
  return k == Kind::kRevRev || k == Kind::kRevCyl || k == Kind::kCylSph || k == Kind::kSphSph;
}
bool HasOffset(Kind k) {
  return k == Kind::kPlanar || k == Kind::kPointInPlane || k == Kind::kLineInPlane;
}
bool HasAngle(Kind k) { return k == Kind::kAngle; }

// The model's compound joint a file kind is (compound_joint.h says what each
// constrains); none for the lower pairs.
std::optional<CompoundJointType> CompoundType(Kind kind) {
  switch (kind) {
    case Kind::kPlanar: return CompoundJointType::kPlanarOffset;
    case Kind::kRevRev: return CompoundJointType::kRevRev;
    case Kind::kRevCyl: return CompoundJointType::kRevCyl;
    case Kind::kCylSph: return CompoundJointType::kCylSph;
    case Kind::kSphSph: return CompoundJointType::kSphSph;
    case Kind::kPointInLine: return CompoundJointType::kPointInLine;
    case Kind::kPointInPlane: return CompoundJointType::kPointInPlane;
    case Kind::kLineInPlane: return CompoundJointType::kLineInPlane;
    case Kind::kParallelAxes: return CompoundJointType::kParallelAxes;
    case Kind::kPerpendicular: return CompoundJointType::kPerpendicular;
    case Kind::kAngle: return CompoundJointType::kAngle;
    case Kind::kNoRotation: return CompoundJointType::kNoRotation;
    case Kind::kConstantVelocity: return CompoundJointType::kConstantVelocity;
    default: return std::nullopt;
  }
}

// Why a type is not mapped, for the message.
std::string UnsupportedWhy(std::string_view type) {
  static const std::vector<std::string_view> kKnown = {"GearJoint", "RackPinionJoint", "ScrewJoint",
                                                       "BeltJoint"};
  if (std::find(kKnown.begin(), kKnown.end(), type) != kKnown.end()) {
    return fmt::format("{}, not a lower pair", type);
  }
  if (type.rfind("CurveCurve", 0) == 0) {
    return fmt::format("{}, a cam: a contact between two curves is not a lower pair nor a chain "
                       "of them (only circles and lines would be)", type);
  }
  return fmt::format("unknown joint type '{}'", type);
}

// The couplings OndselSolver writes as joints (ReadCouplings maps them).
bool IsCouplingType(std::string_view type) {
  return type == "GearJoint" || type == "BeltJoint" || type == "RackPinionJoint" || type == "ScrewJoint";
}

// A joint's name; FreeCAD writes joints with an empty one, which get "<type>@line<N>".
std::string JointNameOf(const Node& jn) {
  if (const Node* f = jn.Child("Name"); f && f->children.empty()) {
    return fmt::format("{}@line{}", jn.text, jn.line);
  }
  return TextValue(jn, "Name", fmt::format("Joints: {}", jn.text));
}

// The lower pair a simple joint kind maps to (none for the compounds).
std::optional<JointType> SimpleType(Kind kind) {
  switch (kind) {
    case Kind::kFixed: return JointType::kFixed;
    case Kind::kRevolute: return JointType::kRevolute;
    case Kind::kCylindrical: return JointType::kCylindrical;
    case Kind::kTranslational: return JointType::kPrismatic;
    case Kind::kSpherical: return JointType::kSpherical;
    case Kind::kUniversal: return JointType::kUniversal;
    case Kind::kPlanar: return JointType::kPlanar;
    default: return std::nullopt;
  }
}

// How far a joint of `type` between frames fi and fj on one body is from holding: the
// smallest error of F_i · M(q) · F_j⁻¹ − I over the orientations OndselSolver accepts
// (z_J = ±z_I, x_J = ±x_I), q read from the frames as a placement would give it.
double SameBodyJointError(JointType type, const Eigen::Matrix4d& fi, const Eigen::Matrix4d& fj,
                          double bound) {
  double best = 1e300;
  for (int turn = -1; turn < 3; ++turn) {
    Eigen::Matrix4d fjt = turn < 0 ? fj : fj * HalfTurn(turn);
    if (type == JointType::kUniversal) {  // as mapped below: frame b is (y_J, z_J, x_J)
      Eigen::Matrix4d perm = Eigen::Matrix4d::Zero();
      perm(1, 0) = 1, perm(2, 1) = 1, perm(0, 2) = 1, perm(3, 3) = 1;
      fjt = fjt * perm;
    }
    AssemblyBuilder builder;
    builder.AddBody({"a", true}).AddBody({"b"});
    Joint joint{"check", type, "a", Frame::FromTransform(fi), "b", Frame::FromTransform(fjt), {}};
    joint.variables.resize(JointVariables(type).size());
    for (size_t v = 0; v < joint.variables.size(); ++v) {
      if (JointVariables(type)[v].kind == VariableKind::kLength) joint.variables[v].range = Range{-2 * bound, 2 * bound};
    }
    builder.AddJoint(joint);
    StatusOr<Assembly> a = builder.Build();
    if (!a.ok()) continue;
    const std::vector<Eigen::Matrix4d> same(2, Eigen::Matrix4d::Identity());
    const std::vector<double> q = JointValuesFromPlacements(*a, same);
    best = std::min(best, (JointTransform(a->joints()[0], q) - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff());
  }
  return best;
}

void Mapper::ReadJoints(const Node& joints) {
  // Refuse unsupported joints all at once, by name, before mapping anything.
  std::vector<std::string> unsupported;
  for (const Node& jn : joints.children) {
    const std::string name = JointNameOf(jn);
    if (KindOf(jn.text) == Kind::kUnsupported && !IsCouplingType(jn.text)) {
      unsupported.push_back(fmt::format("'{}' ({})", name, UnsupportedWhy(jn.text)));
      if (options_.skip_unsupported_joints) {
        warnings_.push_back(fmt::format("joint '{}': {}: left out (skip_unsupported_joints)", name,
                                        UnsupportedWhy(jn.text)));
      }
    }
  }
  if (!unsupported.empty() && !options_.skip_unsupported_joints) {
    std::string list;
    for (const std::string& u : unsupported) list += (list.empty() ? "" : ", ") + u;
    Fail(fmt::format("unsupported joint{}", unsupported.size() > 1 ? "s" : ""),
         list +
             "; only lower pairs and their compounds are mapped (skip_unsupported_joints "
             "leaves such joints out)",
         0);
  }

  for (const Node& jn : joints.children) {
    const Kind kind = KindOf(jn.text);
    if (kind == Kind::kUnsupported) continue;
    const std::string name = JointNameOf(jn);
    const std::string where = fmt::format("joint '{}'", name);
    if (handles_.count(name)) Fail(where, "Name: used twice", jn.line);
    if (jn.Child("Name") && jn.Child("Name")->children.empty()) {
      warnings_.push_back(fmt::format("{} (line {}): the file gives it no name; called '{}'", jn.text,
                                      jn.line, name));
    }
    for (const Node& f : jn.children) {
      const bool known = f.text == "Name" || f.text == "MarkerI" || f.text == "MarkerJ" ||
                         (HasDistance(kind) && f.text == "distanceIJ") ||
                         (HasOffset(kind) && f.text == "offset") ||
                         (HasAngle(kind) && f.text == "theIzJz");
      if (!known)
        warnings_.push_back(fmt::format("{}: field '{}' ignored (line {})", where, f.text, f.line));
    }
    JointHandle h;
    h.type = jn.text;
    const Marker mi = FindMarker(jn, "MarkerI", where, &h.marker_i);
    const Marker mj = FindMarker(jn, "MarkerJ", where, &h.marker_j);
    if (mi.body == mj.body) {
      // Two markers on one body (often both on the ground): nothing can move between
      // them, so the joint holds as the markers are, or the file is inconsistent.
      const std::string& body = bodies_[static_cast<size_t>(mi.body)].name;
      const std::optional<JointType> simple = SimpleType(kind);
      if (!simple || (HasDistance(kind) && jn.Child("distanceIJ"))) {
        Fail(where, fmt::format("MarkerI and MarkerJ are both on '{}' (a {} between them is not "
                                "supported)", body, jn.text), jn.line);
      }
      Eigen::Matrix4d fi = mi.frame;
      if (HasOffset(kind) && jn.Child("offset")) fi = fi * Trans(0, 0, NumberValue(jn, "offset", where));
      const double error = SameBodyJointError(*simple, fi, mj.frame, bound_);
      if (!(error <= 1e-9 * std::max(1.0, bound_))) {
        Fail(where, fmt::format("MarkerI and MarkerJ are both on '{}' and the {} does not hold "
                                "between them (off by {:.3g}): the assembly is inconsistent",
                                body, jn.text, error), jn.line);
      }
      warnings_.push_back(fmt::format("{}: MarkerI and MarkerJ are both on '{}' and it holds there; "
                                      "left out (it constrains nothing)", where, body));
      handles_[name] = JointHandle{};
      continue;
    }
    Eigen::Matrix4d fi = mi.frame, fj = mj.frame;
    const int bi = mi.body, bj = mj.body;
    if (const std::optional<CompoundJointType> compound = CompoundType(kind)) {
      // The chain of lower pairs is the model's (compound_joint.h); the file gives its
      // frames and its number.
      CompoundJoint c;
      c.name = name;
      c.type = *compound;
      c.body_a = bodies_[static_cast<size_t>(bi)].name;
      c.frame_a = Frame::FromTransform(fi);
      c.body_b = bodies_[static_cast<size_t>(bj)].name;
      c.frame_b = Frame::FromTransform(fj);
      if (HasDistance(kind)) c.distance = std::abs(NumberValue(jn, "distanceIJ", where));
      if (HasOffset(kind) && jn.Child("offset")) c.offset = NumberValue(jn, "offset", where);
      // OndselSolver holds z_I · z_J = cos(theIzJz): the angle is |θ| reduced to [0, π].
      if (HasAngle(kind) && jn.Child("theIzJz")) {
        c.angle = std::abs(std::remainder(NumberValue(jn, "theIzJz", where), 2 * kPi));
      }
      StatusOr<CompoundExpansion> e = ExpandCompoundJoint(c, poses_[static_cast<size_t>(bi)],
                                                          poses_[static_cast<size_t>(bj)]);
      if (!e.ok()) Fail(where, e.status().message(), jn.line);
      const int first = static_cast<int>(joints_.size());
      for (size_t v = 0; v < e->bodies.size(); ++v) AddBody(e->bodies[v].name, false, e->poses[v]);
      for (const Joint& j : e->joints) joints_.push_back(j);
      // The chain's own relations (a constant-velocity joint's equal turns).
      couplings_.insert(couplings_.end(), e->couplings.begin(), e->couplings.end());
      if (e->angle_about_z) {
        h.angle_joint = first + static_cast<int>(e->angle_about_z->first);
        h.angle_index = static_cast<int>(e->angle_about_z->second);
      }
      if (e->slide_along_z) {
        h.slide_joint = first + static_cast<int>(e->slide_along_z->first);
        h.slide_index = static_cast<int>(e->slide_along_z->second);
      }
      // A planar joint's turn is not one a file's motion drives (as before the model
      // held the chains).
      if (kind == Kind::kPlanar) h.angle_joint = -1, h.angle_index = -1;
      handles_[name] = h;
      continue;
    }
    const Eigen::Matrix4d wi = poses_[static_cast<size_t>(mi.body)] * fi;
    const Eigen::Matrix4d wj = poses_[static_cast<size_t>(mj.body)] * fj;
    // Marker J in marker I's frame, in the file's placement.
    const Eigen::Matrix4d rel = Inverse(wi) * wj;
    // OndselSolver's axis joints hold z_J = ±z_I: model the branch of the placement.
    auto flip_axis = [&] {
      if (rel(2, 2) < 0) fj = fj * HalfTurn(0);
    };
    // Fixed and translational joints allow four relative orientations (z_J = ±z_I,
    // x_J = ±x_I): take the nearest to the placement.
    auto snap_orientation = [&] {
      int best = -1;
      double best_trace = -1e300;
      for (int axis = -1; axis < 3; ++axis) {
        const Eigen::Matrix4d s = axis < 0 ? Eigen::Matrix4d::Identity() : HalfTurn(axis);
        const double trace = (s.block<3, 3>(0, 0).transpose() * rel.block<3, 3>(0, 0)).trace();
        if (trace > best_trace) best_trace = trace, best = axis;
      }
      if (best >= 0) fj = fj * HalfTurn(best);
    };
    switch (kind) {
      case Kind::kFixed:
        snap_orientation();
        AddJoint(name, JointType::kFixed, bi, fi, bj, fj);
        break;
      case Kind::kRevolute:
        flip_axis();
        h.angle_joint = AddJoint(name, JointType::kRevolute, bi, fi, bj, fj), h.angle_index = 0;
        break;
      case Kind::kCylindrical:
        flip_axis();
        h.angle_joint = h.slide_joint = AddJoint(name, JointType::kCylindrical, bi, fi, bj, fj);
        h.angle_index = 0, h.slide_index = 1;
        break;
      case Kind::kTranslational:
        snap_orientation();
        h.slide_joint = AddJoint(name, JointType::kPrismatic, bi, fi, bj, fj), h.slide_index = 0;
        break;
      case Kind::kSpherical:
        AddJoint(name, JointType::kSpherical, bi, fi, bj, fj);
        break;
      case Kind::kUniversal: {
        // OndselSolver: z_I ⊥ z_J. Ours: Rz(θ₁)·Ry(θ₂), whose second axis is y of frame b,
        // so frame b gets the columns (y_J, z_J, x_J).
        Eigen::Matrix4d perm = Eigen::Matrix4d::Zero();
        perm(1, 0) = 1, perm(2, 1) = 1, perm(0, 2) = 1, perm(3, 3) = 1;
        AddJoint(name, JointType::kUniversal, bi, fi, bj, fj * perm);
        break;
      }
      default:
        break;
    }
    handles_[name] = h;
  }
}

// Gears, belts, racks and screws (README, "Couplings"; OndselSolver's GearConstraintIJ,
// RackPinConstraintIJ, ScrewConstraintIJ): each relates a variable of the joint that
// carries marker I's body to one of the joint that carries marker J's body, the two
// joints to a common body (a screw: the one cylindrical joint between the two bodies).
// The offset is left to the placement (OndselSolver's aConstant is its value there).
void Mapper::ReadCouplings(const Node& joints) {
  auto body_index = [&](const std::string& name) {
    for (size_t b = 0; b < bodies_.size(); ++b) {
      if (bodies_[b].name == name) return static_cast<int>(b);
    }
    return -1;
  };
  auto world_axis = [&](const Joint& j) -> Eigen::Vector3d {
    return (poses_[static_cast<size_t>(body_index(j.body_a))] * j.frame_a.Transform()).block<3, 1>(0, 2);
  };
  for (const Node& jn : joints.children) {
    if (!IsCouplingType(jn.text)) continue;
    const std::string name = JointNameOf(jn);
    const std::string where = fmt::format("joint '{}'", name);
    std::string full_i, full_j;
    const Marker mi = FindMarker(jn, "MarkerI", where, &full_i);
    const Marker mj = FindMarker(jn, "MarkerJ", where, &full_j);
    const bool gear = jn.text == "GearJoint" || jn.text == "BeltJoint";
    const bool rack = jn.text == "RackPinionJoint";
    for (const Node& f : jn.children) {
      const bool known = f.text == "Name" || f.text == "MarkerI" || f.text == "MarkerJ" ||
                         (gear && (f.text == "radiusI" || f.text == "radiusJ")) ||
                         (rack && f.text == "pitchRadius") || (jn.text == "ScrewJoint" && f.text == "pitch");
      if (!known) warnings_.push_back(fmt::format("{}: field '{}' ignored (line {})", where, f.text, f.line));
    }
    // The joints on a body (by index), other than those the file's virtual links add.
    auto joints_on = [&](int body) {
      std::vector<int> on;
      for (size_t k = 0; k < joints_.size(); ++k) {
        if (joints_[k].type == JointType::kFixed) continue;
        if (body_index(joints_[k].body_a) == body || body_index(joints_[k].body_b) == body) {
          on.push_back(static_cast<int>(k));
        }
      }
      return on;
    };
    const std::string& body_i = bodies_[static_cast<size_t>(mi.body)].name;
    const std::string& body_j = bodies_[static_cast<size_t>(mj.body)].name;
    Coupling c;
    c.name = name;
    const Eigen::Matrix4d wi = World(mi), wj = World(mj);
    const Eigen::Vector3d zi = wi.block<3, 1>(0, 2), zj = wj.block<3, 1>(0, 2);
    if (jn.text == "ScrewJoint") {
      // 2π z_IJ − pitch θ_IJ = constant: d = pitch / 2π · θ along and about the joint's
      // axis, whichever way the joint runs (both change sign together).
      int found = -1;
      for (int k : joints_on(mi.body)) {
        const int a = body_index(joints_[static_cast<size_t>(k)].body_a);
        const int b = body_index(joints_[static_cast<size_t>(k)].body_b);
        if (joints_[static_cast<size_t>(k)].type == JointType::kCylindrical &&
            ((a == mi.body && b == mj.body) || (a == mj.body && b == mi.body))) {
          found = k;
        }
      }
      if (found < 0) {
        Fail(where, fmt::format("a ScrewJoint is mapped onto the cylindrical joint between '{}' and "
                                "'{}', and there is none", body_i, body_j), jn.line);
      }
      const double pitch = NumberValue(jn, "pitch", where);
      c.kind = CouplingKind::kScrew;
      c.joint_a = c.joint_b = joints_[static_cast<size_t>(found)].name;
      c.variable_a = 0;
      c.variable_b = 1;
      c.ratio = pitch / (2 * kPi);
      if (!(std::abs(std::abs(world_axis(joints_[static_cast<size_t>(found)]).dot(zi)) - 1) < 1e-9)) {
        Fail(where, "the screw's axis (z of MarkerI) is not the cylindrical joint's axis", jn.line);
      }
    } else {
      // Each marker's body on one revolute (gear, pinion), prismatic (rack) or cylindrical
      // joint to a common body.
      auto single = [&](int body, const std::string& marker, bool angle) {
        const std::vector<int> on = joints_on(body);
        const std::string& bname = bodies_[static_cast<size_t>(body)].name;
        if (on.size() != 1) {
          Fail(where, fmt::format("{}'s body '{}' is on {} joints; a {} is mapped only when each "
                                  "coupled body is on a single revolute, prismatic or cylindrical "
                                  "joint to a common body", marker, bname, on.size(), jn.text), jn.line);
        }
        const Joint& j = joints_[static_cast<size_t>(on[0])];
        const bool fits = angle ? (j.type == JointType::kRevolute || j.type == JointType::kCylindrical)
                                : (j.type == JointType::kPrismatic || j.type == JointType::kCylindrical);
        if (!fits) {
          Fail(where, fmt::format("{}'s body '{}' is on the {} joint '{}', which has no {} to couple",
                                  marker, bname, JointTypeName(j.type), j.name, angle ? "rotation" : "slide"),
               jn.line);
        }
        return on[0];
      };
      const int ki = single(mi.body, "MarkerI", true);
      const int kj = single(mj.body, "MarkerJ", !rack);
      const Joint& ji = joints_[static_cast<size_t>(ki)];
      const Joint& jj = joints_[static_cast<size_t>(kj)];
      const int other_i = body_index(ji.body_a) == mi.body ? body_index(ji.body_b) : body_index(ji.body_a);
      const int other_j = body_index(jj.body_a) == mj.body ? body_index(jj.body_b) : body_index(jj.body_a);
      if (other_i != other_j) {
        Fail(where, fmt::format("the joints '{}' and '{}' of the coupled bodies join them to different "
                                "bodies ('{}', '{}'); a {} is mapped only between joints to a common body",
                                ji.name, jj.name, bodies_[static_cast<size_t>(other_i)].name,
                                bodies_[static_cast<size_t>(other_j)].name, jn.text), jn.line);
      }
      // The turn of marker I's body about z_I per unit of its joint's angle: ±1 by the
      // joint's direction (body_b turns by +θ about z_a) and its axis against z_I.
      auto turn_sign = [&](const Joint& j, int body, const Eigen::Vector3d& z) {
        const double along = world_axis(j).dot(z);
        if (!(std::abs(std::abs(along) - 1) < 1e-9)) {
          Fail(where, fmt::format("the axis of '{}' is not z of the marker on '{}'", j.name,
                                  bodies_[static_cast<size_t>(body)].name), jn.line);
        }
        return (body_index(j.body_b) == body ? 1.0 : -1.0) * (along > 0 ? 1.0 : -1.0);
      };
      const double si = turn_sign(ji, mi.body, zi);
      c.joint_a = ji.name;
      c.variable_a = 0;
      c.joint_b = jj.name;
      if (gear) {
        // orbit_JI + (r_I / r_J) orbit_IJ = constant; each orbit angle falls as its own
        // body turns: φ_J = ∓(r_I / r_J) φ_I (a belt turns both the same way).
        const double ri = NumberValue(jn, "radiusI", where), rj = NumberValue(jn, "radiusJ", where);
        if (!(rj != 0) || !std::isfinite(ri / rj) || ri == 0) {
          Fail(where, fmt::format("radiusI and radiusJ must be non-zero (got {} and {})", ri, rj), jn.line);
        }
        const double sj = turn_sign(jj, mj.body, zj);
        c.kind = jn.text == "BeltJoint" ? CouplingKind::kBelt : CouplingKind::kGear;
        c.variable_b = 0;
        c.ratio = (jn.text == "BeltJoint" ? 1.0 : -1.0) * ri / rj * si * sj;
      } else {
        // x_IJ + r θ_IJ = constant: the rack moves r per radian of the pinion, the way
        // x_I points along its slide.
        // OndselSolver measures x_IJ in the pinion marker's turning frame, which adds
        // y_IJ · θ when the rack's marker is off that x axis; the mapping is the ideal
        // rack d = r θ (README, "Couplings"), the same at the placement.
        const double r = NumberValue(jn, "pitchRadius", where);
        const Eigen::Vector3d xi = wi.block<3, 1>(0, 0);
        const Eigen::Vector3d u = (body_index(jj.body_b) == mj.body ? 1.0 : -1.0) * world_axis(jj);
        if (!(std::abs(u.dot(xi)) > 1e-9)) {
          Fail(where, fmt::format("the rack's slide '{}' is not along x of MarkerI", jj.name), jn.line);
        }
        c.kind = CouplingKind::kRackPinion;
        c.variable_b = jj.type == JointType::kCylindrical ? 1 : 0;
        c.ratio = r * si * (u.dot(xi) > 0 ? 1.0 : -1.0);
        if (!(c.ratio != 0) || !std::isfinite(c.ratio)) {
          Fail(where, fmt::format("pitchRadius {} gives no coupling at the placement", r), jn.line);
        }
      }
    }
    couplings_.push_back(std::move(c));
  }
}

void Mapper::ReadMotions(const Node& motions, double time) {
  for (const Node& mn : motions.children) {
    const std::string name = TextValue(mn, "Name", fmt::format("Motions: {}", mn.text));
    const std::string where = fmt::format("motion '{}'", name);
    const bool rotation = mn.text == "RotationalMotion";
    if (mn.text == "GeneralMotion") {
      ReadGeneralMotion(mn, name, time);
      continue;
    }
    if (!rotation && mn.text != "TranslationalMotion") {
      warnings_.push_back(
          fmt::format("{}: {} is not applied (only rotational and translational "
                      "motions drive a joint)",
                      where, mn.text));
      continue;
    }
    const Node* joint_field = mn.Child("MotionJoint");
    if (!joint_field) {
      warnings_.push_back(where + ": not on a joint (no MotionJoint); not applied");
      continue;
    }
    const std::string joint = JointName(Value(*joint_field, where).text);
    auto it = handles_.find(joint);
    if (it == handles_.end()) {
      if (options_.skip_unsupported_joints) {
        warnings_.push_back(
            fmt::format("{}: MotionJoint: no joint '{}' is mapped; not applied", where, joint));
        continue;
      }
      Fail(where + ": MotionJoint", fmt::format("no joint '{}'", joint), joint_field->line);
    }
    const std::string key = rotation ? "RotationZ" : "TranslationZ";
    const std::string expression = TextValue(mn, key, where);
    if (!options_.apply_motions) {
      warnings_.push_back(
          fmt::format("{}: {} = {} on joint '{}' not applied (apply_motions is off)", where, key,
                      expression, joint));
      continue;
    }
    const JointHandle& h = it->second;
    const int j = rotation ? h.angle_joint : h.slide_joint;
    const int index = rotation ? h.angle_index : h.slide_index;
    if (j < 0) {
      warnings_.push_back(fmt::format("{}: a {} cannot drive joint '{}' ({}); not applied", where,
                                      mn.text, joint, h.type));
      continue;
    }
    std::string why;
    std::optional<double> value = EvaluateExpression(expression, time, &why);
    if (!value) {
      warnings_.push_back(fmt::format("{}: {}: cannot evaluate '{}' at time {:g} ({}); not applied",
                                      where, key, expression, time, why));
      continue;
    }
    if (rotation) value = std::remainder(*value, 2 * kPi);
    const std::pair<int, int> var{j, index};
    if (driven_by_.count(var)) {
      Fail(where,
           fmt::format("joint '{}' is already driven by motion '{}'", joint, driven_by_[var]),
           mn.line);
    }
    driven_by_[var] = name;
    joints_[static_cast<size_t>(j)].variables[static_cast<size_t>(index)].value = *value;
  }
}

// OndselSolver's GeneralMotion prescribes the whole pose of marker J relative to marker
// I: J = I · Trans(rIJI) · R(angIJJ), the rotation a product of turns about the axes
// RotationOrder names (1 = x, 2 = y, 3 = z), first one outermost. At the start time
// that is a fixed joint between I, so displaced, and J.
void Mapper::ReadGeneralMotion(const Node& mn, const std::string& name, double time) {
  const std::string where = fmt::format("motion '{}'", name);
  if (!options_.apply_motions) {
    warnings_.push_back(where + ": GeneralMotion not applied (apply_motions is off)");
    return;
  }
  auto evaluate = [&](const std::string& key) {
    const std::string expression = TextValue(mn, key, where);
    std::string why;
    const std::optional<double> value = EvaluateExpression(expression, time, &why);
    if (!value) {
      Fail(where + ": " + key,
           fmt::format("cannot evaluate '{}' at time {:g} ({})", expression, time, why), mn.line);
    }
    return *value;
  };
  const Eigen::Matrix4d shift = Trans(evaluate("rIJI1"), evaluate("rIJI2"), evaluate("rIJI3"));
  const std::string order_text = mn.Child("RotationOrder") ? TextValue(mn, "RotationOrder", where) : "1 2 3";
  std::istringstream order_in(order_text);
  Eigen::Matrix4d turn = Eigen::Matrix4d::Identity();
  for (int k = 0; k < 3; ++k) {
    int axis = 0;
    if (!(order_in >> axis) || axis < 1 || axis > 3) {
      Fail(where + ": RotationOrder",
           fmt::format("expected three axes 1, 2 or 3, got '{}'", order_text), mn.line);
    }
    const double angle = evaluate(fmt::format("angIJJ{}", k + 1));
    turn = turn * AxisTurn(axis - 1, angle);
  }
  std::string marker_i, marker_j;
  const Marker mi = FindMarker(mn, "MarkerI", where, &marker_i);
  const Marker mj = FindMarker(mn, "MarkerJ", where, &marker_j);
  const Eigen::Matrix4d fi = mi.frame * shift * turn;
  if (mi.body == mj.body) {
    const double error = SameBodyJointError(JointType::kFixed, fi, mj.frame, bound_);
    if (!(error <= 1e-9 * std::max(1.0, bound_))) {
      Fail(where, fmt::format("MarkerI and MarkerJ are both on '{}' and the GeneralMotion does "
                              "not hold between them (off by {:.3g}): the assembly is inconsistent",
                              bodies_[static_cast<size_t>(mi.body)].name, error), mn.line);
    }
    return;
  }
  AddJoint(name, JointType::kFixed, mi.body, fi, mj.body, mj.frame);
  warnings_.push_back(fmt::format("{}: a GeneralMotion, held as a fixed joint at its pose at time {:g}",
                                  where, time));
}

void Mapper::ReadLimits(const Node& limits, double time) {
  for (const Node& ln : limits.children) {
    const std::string name = TextValue(ln, "Name", fmt::format("Limits: {}", ln.text));
    const std::string where = fmt::format("limit '{}'", name);
    const bool rotation = ln.text == "RotationLimit";
    if (!rotation && ln.text != "TranslationLimit") {
      warnings_.push_back(
          fmt::format("{}: {} is not mapped to a joint range; ignored", where, ln.text));
      continue;
    }
    const JointHandle* h = nullptr;
    std::string joint;
    if (const Node* jf = ln.Child("MotionJoint"); jf && !jf->children.empty()) {
      joint = JointName(jf->children.front().text);
      auto it = handles_.find(joint);
      if (it != handles_.end()) h = &it->second;
    } else if (ln.Child("MarkerI") && ln.Child("MarkerJ")) {
      const std::string mi = TextValue(ln, "MarkerI", where), mj = TextValue(ln, "MarkerJ", where);
      for (const auto& [n, handle] : handles_) {
        if (handle.marker_i == mi && handle.marker_j == mj) h = &handle, joint = n;
      }
    }
    if (!h && !joint.empty() && !options_.skip_unsupported_joints) {
      Fail(where + ": MotionJoint", fmt::format("no joint '{}'", joint), ln.line);
    }
    if (!h) {
      warnings_.push_back(fmt::format("{}: on no mapped joint{}; ignored", where,
                                      joint.empty() ? "" : " ('" + joint + "')"));
      continue;
    }
    const int j = rotation ? h->angle_joint : h->slide_joint;
    const int index = rotation ? h->angle_index : h->slide_index;
    if (j < 0) {
      warnings_.push_back(fmt::format("{}: a {} does not apply to joint '{}' ({}); ignored", where,
                                      ln.text, joint, h->type));
      continue;
    }
    const std::string expression = TextValue(ln, "Limit", where);
    std::string why;
    const std::optional<double> value = EvaluateExpression(expression, time, &why);
    if (!value)
      Fail(where + ": Limit", fmt::format("cannot evaluate '{}' ({})", expression, why),
           ln.line);
    const std::string type = TextValue(ln, "Type", where);
    Bounds& b = limits_[{j, index}];
    if (type == "=>" || type == ">=") {
      b.lo = b.lo ? std::max(*b.lo, *value) : *value;
    } else if (type == "=<" || type == "<=") {
      b.hi = b.hi ? std::min(*b.hi, *value) : *value;
    } else {
      Fail(where + ": Type", fmt::format("expected '=>' or '=<', got '{}'", type), ln.line);
    }
  }
}

AsmtFile Mapper::Read(const AsmtSyntax& syntax) {
  const Node& root = syntax.assembly;

  name_ = TextValue(root, "Name", "Assembly");
  const Eigen::Matrix4d assembly_pose = Placement(root, "Assembly", &repairs_);
  const Eigen::Matrix4d to_assembly = Inverse(assembly_pose);
  // Sections OndselSolver always writes; one missing means a truncated file.
  for (const char* key :
       {"Parts", "ConstraintSets", "SimulationParameters", "AnimationParameters"}) {
    if (!root.Child(key)) {
      Fail("Assembly",
           fmt::format("missing {} (the file is truncated or not an assembly file)", key),
           syntax.last_line);
    }
  }
  AddBody(name_, true, Eigen::Matrix4d::Identity());
  ReadMarkers(root, "/" + name_, 0, fmt::format("assembly '{}'", name_));
  for (const char* key : {"RefCurves", "RefSurfaces"}) {
    if (const Node* n = root.Child(key); n && !n->children.empty()) {
      warnings_.push_back(
          fmt::format("assembly '{}': {} ignored (markers are read from RefPoints)", name_, key));
    }
  }
  for (const Node& pn : root.Child("Parts")->children) {
    if (pn.text != "Part") Fail("Parts", fmt::format("unexpected '{}'", pn.text), pn.line);
    const std::string part = TextValue(pn, "Name", "Parts: Part");
    const std::string where = fmt::format("part '{}'", part);
    const int body = AddBody(part, false, to_assembly * Placement(pn, where, &repairs_));
    ReadMarkers(pn, "/" + name_ + "/" + part, body, where);
  }

  const Node& sets = *root.Child("ConstraintSets");
  const Node& joints = Field(sets, "Joints", "ConstraintSets");
  // The assembly's size bounds the sliding variables.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& [full, m] : markers_) {
    const Eigen::Vector3d o = World(m).block<3, 1>(0, 3);
    lo = lo.cwiseMin(o), hi = hi.cwiseMax(o);
  }
  double size = markers_.empty() ? 0.0 : (hi - lo).norm();
  for (const Node& jn : joints.children) {
    for (const char* key : {"distanceIJ", "offset"}) {
      const Node* f = jn.Child(key);
      if (!f || f->children.empty()) continue;
      const std::vector<double> v = Numbers(f->children.front(), "joint: " + std::string(key));
      if (v.size() == 1) size = std::max(size, std::abs(v[0]));
    }
  }
  double time = 0.0;
  if (const Node* sim = root.Child("SimulationParameters"); sim && sim->Child("tstart")) {
    time = NumberValue(*sim, "tstart", "SimulationParameters");
  }
  // So do the shifts general motions prescribe (read in full below).
  if (const Node* motions = sets.Child("Motions")) {
    for (const Node& mn : motions->children) {
      if (mn.text != "GeneralMotion") continue;
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        const Node* f = mn.Child(fmt::format("rIJI{}", k + 1));
        if (!f || f->children.empty()) continue;
        std::string why;
        r[k] = EvaluateExpression(f->children.front().text, time, &why).value_or(0.0);
      }
      if (r.allFinite()) size = std::max(size, r.norm());
    }
  }
  if (!(size > 0)) size = 1.0;
  if (!(options_.length_range_factor > 0) || !std::isfinite(options_.length_range_factor)) {
    Fail("options", "length_range_factor must be a finite number > 0", 0);
  }
  bound_ = options_.length_range_factor * size;

  ReadJoints(joints);
  ReadCouplings(joints);
  if (const Node* motions = sets.Child("Motions")) ReadMotions(*motions, time);
  if (const Node* limits = sets.Child("Limits")) ReadLimits(*limits, time);
  if (const Node* general = sets.Child("GeneralConstraintSets");
      general && !general->children.empty()) {
    Fail("ConstraintSets: GeneralConstraintSets", "general constraint sets are not supported",
         general->line);
  }
  if (const Node* kin = root.Child("KinematicIJs"); kin && !kin->children.empty()) {
    Fail("KinematicIJs", "kinematic IJ items are not supported", kin->line);
  }

  // Ranges: limits where the file gives them; lengths otherwise ±bound (widened to a
  // driven value beyond it).
  for (size_t j = 0; j < joints_.size(); ++j) {
    Joint& joint = joints_[j];
    const std::span<const JointVariableSpec> specs = JointVariables(joint.type);
    for (size_t v = 0; v < specs.size(); ++v) {
      JointVariableSetting& s = joint.variables[v];
      auto it = limits_.find({static_cast<int>(j), static_cast<int>(v)});
      const bool angle = specs[v].kind == VariableKind::kAngle;
      if (it != limits_.end()) {
        const Bounds& b = it->second;
        if (angle) {
          double l = b.lo ? std::remainder(*b.lo, 2 * kPi) : -kPi;
          double u = b.hi ? std::remainder(*b.hi, 2 * kPi) : kPi;
          if (b.lo && !b.hi && l >= kPi) u = l;
          if (u < l) u += 2 * kPi;  // a range across ±π
          s.range = Range{l, u};
        } else {
          double l = b.lo.value_or(-bound_), u = b.hi.value_or(bound_);
          if (!b.hi && u < l) u = l + bound_;
          if (!b.lo && u < l) l = u - bound_;
          s.range = Range{l, u};
        }
      } else if (!angle) {
        double l = -bound_, u = bound_;
        if (s.value) l = std::min(l, *s.value), u = std::max(u, *s.value);
        s.range = Range{l, u};
      }
    }
  }

  if (repairs_.count > 0) {
    warnings_.insert(warnings_.begin(),
                     fmt::format("{} rotation matri{} not orthonormal to {:g} (the worst, {}, by "
                                 "max |RᵀR − I| = {:.2g}): projected onto the nearest rotation",
                                 repairs_.count, repairs_.count > 1 ? "ces were" : "x was",
                                 kSilentRotationDefect, repairs_.worst_at, repairs_.worst));
  }
  AssemblyBuilder builder;
  for (const Body& b : bodies_) builder.AddBody(b);
  for (const Joint& j : joints_) builder.AddJoint(j);
  for (const Coupling& c : couplings_) builder.AddCoupling(c);
  StatusOr<Assembly> assembly = builder.Build();
  if (!assembly.ok()) throw AsmtError(assembly.status().message());
  AsmtFile file;
  file.path = path_;
  file.name = name_;
  file.assembly = std::move(assembly).value();
  file.placements = poses_;
  file.length_bound = bound_;
  file.warnings = std::move(warnings_);
  return file;
}

}  // namespace

AsmtFile MapAsmt(const AsmtSyntax& syntax, const std::string& path, const AsmtReadOptions& options) {
  Mapper mapper(path, options);
  return mapper.Read(syntax);
}

}  // namespace constraint::asmt_internal
