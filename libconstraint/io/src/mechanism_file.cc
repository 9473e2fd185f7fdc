#include "constraint/io/mechanism_file.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "constraint/algebra/nearest_rotation.h"
#include "json_coupling_fields.h"
#include "json_fields.h"
#include "json_joint_fields.h"

namespace constraint {
namespace {

using nlohmann::json;
using namespace json_fields;

constexpr double kMaxTargetRepair = 1e-2;

Eigen::Matrix4d ReadTarget(const json& j, const std::string& where,
                           std::vector<std::string>* warnings) {
  if (!j.is_array() || j.size() != 4) Fail(where, "expected \"identity\" or a 4×4 array of numbers");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const std::string row = fmt::format("{}[{}]", where, r);
    if (!j[r].is_array() || j[r].size() != 4) Fail(row, "expected a row of 4 numbers");
    for (int c = 0; c < 4; ++c) m(r, c) = Number(j[r][c], fmt::format("{}[{}]", row, c));
  }
  if (std::abs(m(3, 0)) + std::abs(m(3, 1)) + std::abs(m(3, 2)) + std::abs(m(3, 3) - 1) > 1e-12) {
    Fail(where + "[3]", "the last row of a homogeneous transform must be [0, 0, 0, 1]");
  }
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
  if (!(rotation.determinant() > 0.5)) {
    Fail(where, "the rotation block is not close to a rotation (determinant must be near +1)");
  }
  double change = 0.0;
  const Eigen::Matrix4d projected = NearestRigidTransform(m, &change);
  // Rounding (targets given to a few decimals) moves entries by ~1e-4; a larger change
  // means a different transform (a scale, a typo), which must not be "repaired" silently.
  if (!(change <= kMaxTargetRepair)) {
    Fail(where, fmt::format("the rotation block is not close to a rotation (the nearest "
                            "rotation differs by {:.2e} in an entry; at most {:g} is repaired)",
                            change, kMaxTargetRepair));
  }
  if (change > 1e-12) {
    warnings->push_back(fmt::format(
        "{}: the rotation block is not orthonormal; projected onto the nearest rotation "
        "(largest entry change {:.2e})",
        where, change));
  }
  return projected;
}

DhLink ReadLink(const json& j, const std::string& where) {
  if (!j.is_object()) Fail(where, "expected an object");
  CheckKeys(j, where, {"joint", "theta", "d", "alpha", "a", "range", "d_range", "name"});
  if (!j.contains("joint")) Fail(where + ".joint", "missing (\"R\", \"P\" or \"C\")");
  const std::string type = String(j["joint"], where + ".joint");
  DhLink link;
  if (type == "R") {
    link.joint = DhJoint::kRevolute;
  } else if (type == "P") {
    link.joint = DhJoint::kPrismatic;
  } else if (type == "C") {
    link.joint = DhJoint::kCylindrical;
  } else {
    Fail(where + ".joint", "unknown joint type \"" + type + "\" (expected \"R\", \"P\" or \"C\")");
  }
  for (const char* key : {"alpha", "a"}) {
    if (!j.contains(key)) Fail(where + "." + key, "missing");
  }
  link.alpha = Number(j["alpha"], where + ".alpha");
  link.a = Number(j["a"], where + ".a");
  // A field that is the link's own variable has no constant value; accepting it would
  // silently drop what the user meant (an offset, say).
  if (link.theta_varies() && j.contains("theta")) {
    Fail(where + ".theta", "θ is the variable of a \"" + type + "\" link and takes no value "
                           "(limit it with \"range\")");
  }
  if (link.d_varies() && j.contains("d")) {
    Fail(where + ".d", "d is the variable of a \"" + type + "\" link and takes no value (bound it "
                       "with \"" + (link.joint == DhJoint::kPrismatic ? "range" : "d_range") + "\")");
  }
  link.theta = NumberOr(j, "theta", where, 0.0);
  link.d = NumberOr(j, "d", where, 0.0);
  if (link.joint == DhJoint::kRevolute && !j.contains("d")) Fail(where + ".d", "missing");
  if (j.contains("range")) {
    const Range r = ReadRange(j["range"], where + ".range");
    (link.joint == DhJoint::kPrismatic ? link.d_range : link.theta_range) = r;
  }
  if (j.contains("d_range")) {
    if (link.joint != DhJoint::kCylindrical) {
      Fail(where + ".d_range", "only a \"C\" link has a separate d range (use \"range\")");
    }
    link.d_range = ReadRange(j["d_range"], where + ".d_range");
  }
  if (link.d_varies() && !link.d_range) {
    Fail(where + (link.joint == DhJoint::kPrismatic ? ".range" : ".d_range"),
         "missing: a sliding joint needs bounds for d (the search needs a bounded domain)");
  }
  return link;
}

// The bodies' optional placements ("pose": a 4×4 transform, body to world); every body
// at identity when some have one and others not.
std::vector<Eigen::Matrix4d> ReadPlacement(const json& bodies, const std::string& path,
                                           std::vector<std::string>* warnings) {
  std::vector<Eigen::Matrix4d> placement;
  bool any = false;
  for (size_t i = 0; i < bodies.size(); ++i) {
    if (!bodies[i].contains("pose")) {
      placement.push_back(Eigen::Matrix4d::Identity());
      continue;
    }
    any = true;
    placement.push_back(ReadTarget(bodies[i]["pose"], fmt::format("{}: bodies[{}].pose", path, i), warnings));
  }
  if (!any) placement.clear();
  return placement;
}

// A compound joint (README, "Assembly form", compound joints) as the model's chain of
// lower pairs: its joints and couplings go to `builder`, its virtual bodies to
// `virtual_bodies`, and their poses to `virtual_poses` (where the placement puts them).
void ReadCompoundJoint(const json& j, const std::string& where, const std::string& path,
                       const std::string& type_name, const std::vector<std::string>& body_names,
                       const std::vector<Eigen::Matrix4d>& placement, CompoundJoint c,
                       AssemblyBuilder* builder, std::vector<Body>* virtual_bodies,
                       std::vector<Eigen::Matrix4d>* virtual_poses) {
  std::vector<std::string> keys = {"name", "type", "body_a", "frame_a", "body_b", "frame_b", "range",
                                   "description"};
  const std::string parameter = CompoundParameterKey(type_name);
  if (!parameter.empty()) keys.push_back(parameter);
  if (type_name == "distance") keys.push_back("between");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(keys.begin(), keys.end(), it.key()) != keys.end()) continue;
    std::string list;
    for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
    Fail(Member(where, it.key()), "unknown field (expected one of: " + list + ")");
  }
  ReadCompoundFields(j, where, type_name, &c);
  auto pose_of = [&](const std::string& body) {
    for (size_t b = 0; b < body_names.size() && b < placement.size(); ++b) {
      if (body_names[b] == body) return placement[b];
    }
    return Eigen::Matrix4d(Eigen::Matrix4d::Identity());
  };
  StatusOr<CompoundExpansion> e = ExpandCompoundJoint(c, pose_of(c.body_a), pose_of(c.body_b));
  if (!e.ok()) throw FieldError{path + ": " + e.status().message()};
  for (const Joint& joint : e->joints) {
    const auto specs = JointVariables(joint.type);
    for (size_t v = 0; v < specs.size(); ++v) {
      if (specs[v].kind == VariableKind::kLength && !joint.setting(v).range) {
        Fail(where + ".range", fmt::format("missing: a {} joint slides ({} of its chain), and a "
                                           "sliding variable needs bounds [lo, hi] (the search "
                                           "needs a bounded domain)",
                                           type_name, joint.name));
      }
    }
    builder->AddJoint(joint);
  }
  for (const Coupling& k : e->couplings) builder->AddCoupling(k);  // its chain's own relations
  virtual_bodies->insert(virtual_bodies->end(), e->bodies.begin(), e->bodies.end());
  virtual_poses->insert(virtual_poses->end(), e->poses.begin(), e->poses.end());
}

Assembly ReadAssembly(const json& root, const std::string& path,
                      std::vector<Eigen::Matrix4d>* placement) {
  AssemblyBuilder builder;
  std::map<std::string, JointType, std::less<>> joint_types;
  if (!root.contains("bodies")) Fail(path + ": bodies", "missing");
  if (!root.contains("joints")) Fail(path + ": joints", "missing");
  const json& bodies = root["bodies"];
  const json& joints = root["joints"];
  if (!bodies.is_array()) Fail(path + ": bodies", "expected an array");
  if (!joints.is_array()) Fail(path + ": joints", "expected an array");
  if (bodies.empty()) Fail(path + ": bodies", "the assembly has no bodies");
  auto name_of = [&](const json& item, const std::string& where) {
    if (!item.contains("name")) Fail(where + ".name", "missing");
    const std::string name = String(item["name"], where + ".name");
    if (name.empty()) Fail(where + ".name", "empty");
    return name;
  };
  std::vector<std::string> body_names;
  for (size_t i = 0; i < bodies.size(); ++i) {
    const std::string where = fmt::format("{}: bodies[{}]", path, i);
    const json& b = bodies[i];
    if (!b.is_object()) Fail(where, "expected an object");
    CheckKeys(b, where, {"name", "fixed", "description", "pose"});
    Body body{name_of(b, where), false};
    body.fixed = BoolOr(b, "fixed", where, false);
    body_names.push_back(body.name);
    builder.AddBody(std::move(body));
  }
  std::vector<Body> virtual_bodies;
  std::vector<Eigen::Matrix4d> virtual_poses;
  for (size_t i = 0; i < joints.size(); ++i) {
    std::string where = fmt::format("{}: joints[{}]", path, i);
    const json& j = joints[i];
    if (!j.is_object()) Fail(where, "expected an object");
    Joint joint;
    joint.name = name_of(j, where);
    where += " (" + joint.name + ")";
    if (!j.contains("type")) Fail(where + ".type", "missing");
    const std::string type_name = String(j["type"], where + ".type");
    const std::optional<JointType> type = ParseJointType(type_name);
    if (!type && !IsCompoundTypeName(type_name)) {
      std::string compounds;
      for (std::string_view n : CompoundJointTypeNames()) compounds += std::string(n) + ", ";
      Fail(where + ".type", "unknown joint type \"" + type_name +
                                "\" (expected revolute, prismatic, cylindrical, spherical, "
                                "universal, planar, fixed, or a compound: " + compounds + "distance)");
    }
    for (const char* key : {"body_a", "body_b"}) {
      if (!j.contains(key)) Fail(where + "." + key, "missing");
      if (!j[key].is_string()) Fail(where + "." + key, "expected a body name, got " + TypeName(j[key]));
    }
    joint.body_a = j["body_a"].get<std::string>();
    joint.body_b = j["body_b"].get<std::string>();
    if (!type) {
      CompoundJoint c;
      c.name = joint.name;
      c.body_a = joint.body_a;
      c.body_b = joint.body_b;
      if (j.contains("frame_a")) c.frame_a = ReadFrame(j["frame_a"], where + ".frame_a");
      if (j.contains("frame_b")) c.frame_b = ReadFrame(j["frame_b"], where + ".frame_b");
      ReadCompoundJoint(j, where, path, type_name, body_names, *placement, std::move(c), &builder,
                        &virtual_bodies, &virtual_poses);
      continue;
    }
    CheckKeys(j, where, {"name", "type", "body_a", "frame_a", "body_b", "frame_b", "range",
                         "value", "description"});
    joint.type = *type;
    if (j.contains("frame_a")) joint.frame_a = ReadFrame(j["frame_a"], where + ".frame_a");
    if (j.contains("frame_b")) joint.frame_b = ReadFrame(j["frame_b"], where + ".frame_b");
    ReadJointSettings(j, where, joint.type, &joint.variables);
    joint_types[joint.name] = joint.type;
    builder.AddJoint(std::move(joint));
  }
  // The compounds' virtual bodies come after the file's, with their poses when the file
  // has a placement.
  for (const Body& b : virtual_bodies) builder.AddBody(b);
  if (!placement->empty()) placement->insert(placement->end(), virtual_poses.begin(), virtual_poses.end());
  if (root.contains("couplings")) {
    for (Coupling& c : ReadCouplings(root["couplings"], path + ": couplings", joint_types)) {
      builder.AddCoupling(std::move(c));
    }
  }
  StatusOr<Assembly> assembly = builder.Build();
  if (!assembly.ok()) throw FieldError{path + ": " + assembly.status().message()};
  return std::move(assembly).value();
}

// Follows the parser through the document so that a syntax error (or a number that
// overflows a double, such as 1e999) can name the field it occurred in. Only used after
// json::parse has failed; builds nothing.
class PathTracker {
 public:
  bool null() { return Value(); }
  bool boolean(bool) { return Value(); }
  bool number_integer(json::number_integer_t) { return Value(); }
  bool number_unsigned(json::number_unsigned_t) { return Value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return Value(); }
  bool string(json::string_t&) { return Value(); }
  bool binary(json::binary_t&) { return Value(); }
  bool start_object(std::size_t) {
    Value();
    frames_.push_back(Frame{});
    return true;
  }
  bool key(json::string_t& k) {
    frames_.back().key = k;
    return true;
  }
  bool end_object() { return Pop(); }
  bool start_array(std::size_t) {
    Value();
    Frame frame;
    frame.array = true;
    frames_.push_back(frame);
    return true;
  }
  bool end_array() { return Pop(); }
  bool parse_error(std::size_t, const std::string&, const json::exception&) {
    failed_ = true;
    return false;
  }

  /// The field being read when the parser failed ("dh_chain.links[1].alpha"); empty
  /// at the top level.
  std::string Where() const {
    std::string where;
    for (size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      // An enclosing array's current element has begun; the innermost one's has not.
      const bool innermost = i + 1 == frames_.size();
      if (f.array) {
        where += fmt::format("[{}]", innermost ? f.count : f.count - 1);
      } else if (!f.key.empty()) {
        where += (where.empty() ? "" : ".") + f.key;
      }
    }
    return where;
  }
  bool failed() const { return failed_; }

 private:
  struct Frame {
    bool array = false;
    std::size_t count = 0;  // Elements begun (arrays).
    std::string key;        // Current key (objects).
  };
  bool Value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
    return true;
  }
  bool Pop() {
    frames_.pop_back();
    return true;
  }
  std::vector<Frame> frames_;
  bool failed_ = false;
};

// One line: "f.json: dh_chain.links[1].alpha: malformed JSON: …".
std::string JsonErrorMessage(const std::string& text, const std::string& path,
                             const json::exception& e) {
  const std::string what = JsonErrorText(e);
  PathTracker tracker;
  std::string where;
  try {
    json::sax_parse(text, &tracker);
    where = tracker.Where();
  } catch (const std::exception&) {
    // The error is reported without a field.
  }
  return path + ": " + (where.empty() ? "" : where + ": ") + "malformed JSON: " + what;
}

void ReadChain(const json& chain, const std::string& path, Problem* out) {
  Problem& file = *out;
  const std::string where = path + ": dh_chain";
  if (!chain.is_object()) Fail(where, "expected an object");
  CheckKeys(chain, where, {"links", "target"});
  if (!chain.contains("links")) Fail(where + ".links", "missing");
  if (!chain["links"].is_array()) Fail(where + ".links", "expected an array");
  if (chain["links"].empty()) Fail(where + ".links", "the chain is empty");
  for (size_t i = 0; i < chain["links"].size(); ++i) {
    file.chain.links.push_back(ReadLink(chain["links"][i], fmt::format("{}.links[{}]", where, i)));
  }
  if (!chain.contains("target")) Fail(where + ".target", "missing (a 4×4 matrix or \"identity\")");
  if (chain["target"].is_string()) {
    if (chain["target"] != "identity") {
      Fail(where + ".target", "expected \"identity\" or a 4×4 array of numbers");
    }
  } else {
    file.chain.target = ReadTarget(chain["target"], where + ".target", &file.warnings);
  }
  if (file.chain.VariableNames().size() > 64) Fail(where + ".links", "more than 64 joint variables");
}

Problem Parse(const json& root, const std::string& path) {
  Problem file;
  file.path = path;
  if (!root.is_object()) Fail(path, "expected a JSON object at the top level");
  CheckKeys(root, path + ":", {"format", "name", "description", "source", "dh_chain", "bodies",
                               "joints", "couplings", "options", "expected"});
  if (!root.contains("format")) Fail(path + ": format", std::string("missing (expected \"") + kMechanismFormat + "\")");
  if (root["format"] != kMechanismFormat) {
    Fail(path + ": format", std::string("unsupported (expected \"") + kMechanismFormat + "\")");
  }
  if (root.contains("name")) file.name = String(root["name"], path + ": name");
  const bool assembly = root.contains("bodies") || root.contains("joints");
  if (assembly && root.contains("dh_chain")) {
    Fail(path + ": dh_chain", "a file holds a DH chain or an assembly (bodies and joints), not both");
  }
  if (!assembly && !root.contains("dh_chain")) {
    Fail(path, "missing \"dh_chain\" or \"bodies\" and \"joints\" (the mechanism)");
  }
  if (assembly) {
    if (root.contains("bodies") && root["bodies"].is_array()) {
      file.placement = ReadPlacement(root["bodies"], path, &file.warnings);
    }
    file.assembly = ReadAssembly(root, path, &file.placement);
  } else {
    ReadChain(root["dh_chain"], path, &file);
  }
  if (root.contains("options")) {
    const json& o = root["options"];
    const std::string ow = path + ": options";
    if (!o.is_object()) Fail(ow, "expected an object");
    CheckKeys(o, ow, {"sigma", "rho", "redundant_equation", "redundant_loops",
                      "cyclic_permutations", "eliminate", "strategy", "max_boxes",
                      "max_memory_bytes", "time_limit_s", "motion_set"});
    if (o.contains("motion_set")) {
      if (!o["motion_set"].is_boolean()) Fail(ow + ".motion_set", "expected true or false");
      file.motion_set = o["motion_set"].get<bool>();
    }
    if (o.contains("strategy")) {
      const json& st = o["strategy"];
      if (!st.is_string() || (st.get<std::string>() != "auto" && st.get<std::string>() != "plain")) {
        Fail(ow + ".strategy", "expected \"auto\" or \"plain\"");
      }
      file.strategy = st.get<std::string>();
    }
    if (o.contains("eliminate")) {
      const json& e = o["eliminate"];
      if (!e.is_array()) Fail(ow + ".eliminate", "expected an array of variable names");
      for (size_t i = 0; i < e.size(); ++i) {
        if (!e[i].is_string()) Fail(fmt::format("{}.eliminate[{}]", ow, i), "expected a variable name");
        file.eliminate.push_back(e[i].get<std::string>());
      }
    }
    file.solver.sigma = NumberOr(o, "sigma", ow, file.solver.sigma);
    if (!(file.solver.sigma > 0)) {
      Fail(ow + ".sigma", fmt::format("must be > 0, got {}", file.solver.sigma));
    }
    file.solver.rho = NumberOr(o, "rho", ow, file.solver.rho);
    if (!(file.solver.rho > 0 && file.solver.rho < 1)) {
      Fail(ow + ".rho", fmt::format("must be in (0, 1), got {}", file.solver.rho));
    }
    // 2^62: far beyond any search, and exactly convertible to int64.
    auto count = [&](const char* key) {
      const double b = Number(o[key], ow + "." + key);
      if (b < 0 || b != std::floor(b) || b > 4.611686018427387904e18) {
        Fail(ow + "." + key, "expected a whole number >= 0 (at most 2^62)");
      }
      return static_cast<std::int64_t>(b);
    };
    if (o.contains("max_boxes")) file.solver.max_boxes = count("max_boxes");
    if (o.contains("max_memory_bytes")) file.solver.max_memory_bytes = count("max_memory_bytes");
    file.solver.time_limit_s = NumberOr(o, "time_limit_s", ow, file.solver.time_limit_s);
    if (!(file.solver.time_limit_s >= 0)) {
      Fail(ow + ".time_limit_s", fmt::format("expected a number of seconds >= 0 (0: no limit), got {}",
                                             file.solver.time_limit_s));
    }
    if (o.contains("redundant_equation")) {
      file.formulation.redundant_equation = Bool(o["redundant_equation"], ow + ".redundant_equation");
      file.assembly_formulation.redundant_equation = file.formulation.redundant_equation;
    }
    file.assembly_formulation.redundant_loops =
        BoolOr(o, "redundant_loops", ow, file.assembly_formulation.redundant_loops);
    if (o.contains("cyclic_permutations")) {
      const json& c = o["cyclic_permutations"];
      const auto mode = c.is_string() ? ParseCyclicPermutations(c.get<std::string>()) : std::nullopt;
      if (!mode) Fail(ow + ".cyclic_permutations", "expected \"none\", \"variables\" or \"all\"");
      file.assembly_formulation.cyclic_permutations = *mode;
      file.formulation.cyclic_permutations = *mode;
    }
    std::string why;
    if (!file.solver.IsValid(&why)) Fail(ow, why);
  }
  return file;
}

}  // namespace

StatusOr<Problem> ParseMechanism(const std::string& text, const std::string& path) {
  return ParseJson(text, path, [&](const json& root) { return Parse(root, path); },
                   [&](const json::exception& e) { return JsonErrorMessage(text, path, e); });
}

StatusOr<Problem> ReadMechanismFile(const std::string& path) {
  StatusOr<std::string> text = ReadTextFile(path, "the mechanism file");
  if (!text.ok()) return text.status();
  return ParseMechanism(*text, path);
}

}  // namespace constraint
