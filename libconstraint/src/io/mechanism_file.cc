#include "constraint/io/mechanism_file.h"


#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include "constraint/io/one_line_error.h"
#include "constraint/algebra/nearest_rotation.h"

namespace constraint {
namespace {

using nlohmann::json;

// A parse failure carrying its one-line message; caught at the file boundary.
struct ParseError {
  std::string message;
};

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw ParseError{where + ": " + what};
}

std::string TypeName(const json& j) { return j.is_null() ? "null" : j.type_name(); }

void CheckKeys(const json& object, const std::string& where, const std::set<std::string>& known) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (!known.count(it.key())) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      const std::string field = where.back() == ':' ? where + " " + it.key() : where + "." + it.key();
      Fail(field, "unknown field (expected one of: " + list + ")");
    }
  }
}

double Number(const json& j, const std::string& where) {
  if (!j.is_number()) Fail(where, "expected a number, got " + TypeName(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) Fail(where, "expected a finite number");
  return x;
}

double NumberOr(const json& object, const char* key, const std::string& where, double fallback) {
  return object.contains(key) ? Number(object[key], where + "." + key) : fallback;
}

Range ReadRange(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2) Fail(where, "expected [lo, hi]");
  const Range r{Number(j[0], where + "[0]"), Number(j[1], where + "[1]")};
  if (r.lo > r.hi) Fail(where, fmt::format("lo > hi ({} > {})", r.lo, r.hi));
  // The search splits the domain by its widths and volumes, which would overflow.
  if (!std::isfinite(r.hi - r.lo)) {
    Fail(where, fmt::format("the width hi - lo of [{}, {}] overflows a double; give a "
                            "narrower range", r.lo, r.hi));
  }
  return r;
}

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
  if (!j["joint"].is_string()) Fail(where + ".joint", "expected a string, got " + TypeName(j["joint"]));
  const std::string type = j["joint"].get<std::string>();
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

Eigen::Vector3d ReadVector(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) Fail(where, "expected [x, y, z]");
  return {Number(j[0], where + "[0]"), Number(j[1], where + "[1]"), Number(j[2], where + "[2]")};
}

constraint::Frame ReadFrame(const json& j, const std::string& where) {
  if (!j.is_object()) Fail(where, "expected an object with \"origin\", \"z\" and \"x\"");
  CheckKeys(j, where, {"origin", "z", "x"});
  constraint::Frame f;
  if (j.contains("origin")) f.origin = ReadVector(j["origin"], where + ".origin");
  if (j.contains("z")) f.z = ReadVector(j["z"], where + ".z");
  if (j.contains("x")) {
    f.x = ReadVector(j["x"], where + ".x");
  } else if (j.contains("z") && f.z.allFinite() && f.z.norm() > 0) {
    f.x = PerpendicularTo(f.z);  // a revolute's zero angle is well defined without an "x"
  }
  if (auto defect = FrameDefect(f)) throw ParseError{where + "." + *defect};
  return f;
}

// "range": [lo, hi] for a joint of one variable, or {"theta": [lo, hi], …} by variable;
// "value" likewise (a number, or an object by variable).
void ReadSettings(const json& j, const std::string& where, Joint* joint) {
  const auto specs = JointVariables(joint->type);
  joint->variables.assign(specs.size(), {});
  auto index_of = [&](const std::string& key, const std::string& field) -> size_t {
    for (size_t v = 0; v < specs.size(); ++v) {
      if (specs[v].suffix == key) return v;
    }
    std::string list;
    for (const auto& s : specs) list += (list.empty() ? "" : ", ") + std::string(s.suffix);
    Fail(field + "." + key, fmt::format("a {} joint has no variable '{}' (it has: {})",
                                        JointTypeName(joint->type), key,
                                        list.empty() ? "none" : list));
  };
  for (const char* key : {"range", "value"}) {
    if (!j.contains(key)) continue;
    const json& field = j[key];
    const std::string fw = where + "." + key;
    if (specs.empty()) Fail(fw, "a fixed joint has no variables");
    const bool is_range = std::string(key) == "range";
    auto set = [&](size_t v, const json& item, const std::string& iw) {
      if (is_range) {
        joint->variables[v].range = ReadRange(item, iw);
      } else {
        joint->variables[v].value = Number(item, iw);
      }
    };
    if (field.is_object()) {
      for (auto it = field.begin(); it != field.end(); ++it) {
        set(index_of(it.key(), fw), it.value(), fw + "." + it.key());
      }
    } else if (specs.size() == 1) {
      set(0, field, fw);
    } else {
      Fail(fw, fmt::format("a {} joint has {} variables: give an object by variable name",
                           JointTypeName(joint->type), specs.size()));
    }
  }
}

Assembly ReadAssembly(const json& root, const std::string& path) {
  AssemblyBuilder builder;
  if (!root.contains("bodies")) Fail(path + ": bodies", "missing");
  if (!root.contains("joints")) Fail(path + ": joints", "missing");
  const json& bodies = root["bodies"];
  const json& joints = root["joints"];
  if (!bodies.is_array()) Fail(path + ": bodies", "expected an array");
  if (!joints.is_array()) Fail(path + ": joints", "expected an array");
  if (bodies.empty()) Fail(path + ": bodies", "the assembly has no bodies");
  auto name_of = [&](const json& item, const std::string& where) {
    if (!item.contains("name")) Fail(where + ".name", "missing");
    if (!item["name"].is_string()) Fail(where + ".name", "expected a string, got " + TypeName(item["name"]));
    const std::string name = item["name"].get<std::string>();
    if (name.empty()) Fail(where + ".name", "empty");
    return name;
  };
  for (size_t i = 0; i < bodies.size(); ++i) {
    const std::string where = fmt::format("{}: bodies[{}]", path, i);
    const json& b = bodies[i];
    if (!b.is_object()) Fail(where, "expected an object");
    CheckKeys(b, where, {"name", "fixed", "description"});
    Body body{name_of(b, where), false};
    if (b.contains("fixed")) {
      if (!b["fixed"].is_boolean()) Fail(where + ".fixed", "expected true or false");
      body.fixed = b["fixed"].get<bool>();
    }
    builder.AddBody(std::move(body));
  }
  for (size_t i = 0; i < joints.size(); ++i) {
    std::string where = fmt::format("{}: joints[{}]", path, i);
    const json& j = joints[i];
    if (!j.is_object()) Fail(where, "expected an object");
    Joint joint;
    joint.name = name_of(j, where);
    where += " (" + joint.name + ")";
    CheckKeys(j, where, {"name", "type", "body_a", "frame_a", "body_b", "frame_b", "range",
                         "value", "description"});
    if (!j.contains("type")) Fail(where + ".type", "missing");
    if (!j["type"].is_string()) Fail(where + ".type", "expected a string, got " + TypeName(j["type"]));
    const std::optional<JointType> type = ParseJointType(j["type"].get<std::string>());
    if (!type) {
      Fail(where + ".type", "unknown joint type \"" + j["type"].get<std::string>() +
                                "\" (expected revolute, prismatic, cylindrical, spherical, "
                                "universal, planar or fixed)");
    }
    joint.type = *type;
    for (const char* key : {"body_a", "body_b"}) {
      if (!j.contains(key)) Fail(where + "." + key, "missing");
      if (!j[key].is_string()) Fail(where + "." + key, "expected a body name, got " + TypeName(j[key]));
    }
    joint.body_a = j["body_a"].get<std::string>();
    joint.body_b = j["body_b"].get<std::string>();
    if (j.contains("frame_a")) joint.frame_a = ReadFrame(j["frame_a"], where + ".frame_a");
    if (j.contains("frame_b")) joint.frame_b = ReadFrame(j["frame_b"], where + ".frame_b");
    ReadSettings(j, where, &joint);
    builder.AddJoint(std::move(joint));
  }
  StatusOr<Assembly> assembly = builder.Build();
  if (!assembly.ok()) throw ParseError{path + ": " + assembly.status().message()};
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
  std::string what = e.what();
  if (auto p = what.find("] "); what.rfind("[json.exception.", 0) == 0 && p != std::string::npos) {
    what = what.substr(p + 2);
  }
  if (e.id == 406) what += " (not a finite number)";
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

void ReadChain(const json& chain, const std::string& path, MechanismFile* out) {
  MechanismFile& file = *out;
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

MechanismFile Parse(const json& root, const std::string& path) {
  MechanismFile file;
  file.path = path;
  if (!root.is_object()) Fail(path, "expected a JSON object at the top level");
  CheckKeys(root, path + ":", {"format", "name", "description", "source", "dh_chain", "bodies",
                               "joints", "options", "expected"});
  if (!root.contains("format")) Fail(path + ": format", std::string("missing (expected \"") + kMechanismFormat + "\")");
  if (root["format"] != kMechanismFormat) {
    Fail(path + ": format", std::string("unsupported (expected \"") + kMechanismFormat + "\")");
  }
  if (root.contains("name")) {
    if (!root["name"].is_string()) Fail(path + ": name", "expected a string");
    file.name = root["name"].get<std::string>();
  }
  const bool assembly = root.contains("bodies") || root.contains("joints");
  if (assembly && root.contains("dh_chain")) {
    Fail(path + ": dh_chain", "a file holds a DH chain or an assembly (bodies and joints), not both");
  }
  if (!assembly && !root.contains("dh_chain")) {
    Fail(path, "missing \"dh_chain\" or \"bodies\" and \"joints\" (the mechanism)");
  }
  if (assembly) {
    file.assembly = ReadAssembly(root, path);
  } else {
    ReadChain(root["dh_chain"], path, &file);
  }
  if (root.contains("options")) {
    const json& o = root["options"];
    const std::string ow = path + ": options";
    if (!o.is_object()) Fail(ow, "expected an object");
    CheckKeys(o, ow, {"sigma", "rho", "redundant_equation", "redundant_loops",
                      "cyclic_permutations", "eliminate", "strategy", "max_boxes",
                      "max_memory_bytes", "time_limit_s"});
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
      if (!o["redundant_equation"].is_boolean()) Fail(ow + ".redundant_equation", "expected true or false");
      file.formulation.redundant_equation = o["redundant_equation"].get<bool>();
      file.assembly_formulation.redundant_equation = file.formulation.redundant_equation;
    }
    if (o.contains("redundant_loops")) {
      if (!o["redundant_loops"].is_boolean()) Fail(ow + ".redundant_loops", "expected true or false");
      file.assembly_formulation.redundant_loops = o["redundant_loops"].get<bool>();
    }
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

StatusOr<MechanismFile> ParseMechanism(const std::string& text, const std::string& path) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    // Syntax errors, and numbers that overflow a double (out_of_range.406 for 1e999).
    return OneLineError(JsonErrorMessage(text, path, e));
  }
  try {
    return Parse(root, path);
  } catch (const ParseError& e) {
    return OneLineError(e.message);
  } catch (const std::exception& e) {
    return OneLineError(path + ": " + e.what());
  }
}

StatusOr<MechanismFile> ReadMechanismFile(const std::string& path) {
  errno = 0;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Status::Error(path + ": cannot read: is a directory, not a mechanism file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    return Status::Error(path + ": cannot open the file for reading" +
                         (error != 0 ? std::string(" (") + std::strerror(error) + ")" : ""));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read error");
  return ParseMechanism(text.str(), path);
}

}  // namespace constraint
