#include "constraint/io/mechanism_file.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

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
  return r;
}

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

MechanismFile Parse(const json& root, const std::string& path) {
  MechanismFile file;
  file.path = path;
  if (!root.is_object()) Fail(path, "expected a JSON object at the top level");
  CheckKeys(root, path + ":", {"format", "name", "description", "source", "dh_chain", "options",
                         "expected"});
  if (!root.contains("format")) Fail(path + ": format", std::string("missing (expected \"") + kMechanismFormat + "\")");
  if (root["format"] != kMechanismFormat) {
    Fail(path + ": format", std::string("unsupported (expected \"") + kMechanismFormat + "\")");
  }
  if (root.contains("name")) {
    if (!root["name"].is_string()) Fail(path + ": name", "expected a string");
    file.name = root["name"].get<std::string>();
  }
  if (!root.contains("dh_chain")) {
    Fail(path + ": dh_chain", "missing (this version reads DH chains; assemblies are not yet "
                              "supported)");
  }
  const json& chain = root["dh_chain"];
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
  if (root.contains("options")) {
    const json& o = root["options"];
    const std::string ow = path + ": options";
    if (!o.is_object()) Fail(ow, "expected an object");
    CheckKeys(o, ow, {"sigma", "rho", "redundant_equation", "max_boxes"});
    file.solver.sigma = NumberOr(o, "sigma", ow, file.solver.sigma);
    file.solver.rho = NumberOr(o, "rho", ow, file.solver.rho);
    if (o.contains("max_boxes")) {
      const double b = Number(o["max_boxes"], ow + ".max_boxes");
      if (b < 0 || b != std::floor(b)) Fail(ow + ".max_boxes", "expected a whole number >= 0");
      file.solver.max_boxes = static_cast<std::int64_t>(b);
    }
    if (o.contains("redundant_equation")) {
      if (!o["redundant_equation"].is_boolean()) Fail(ow + ".redundant_equation", "expected true or false");
      file.formulation.redundant_equation = o["redundant_equation"].get<bool>();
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
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    if (auto p = what.find("parse error"); p != std::string::npos) what = what.substr(p);
    return Status::Error(path + ": malformed JSON: " + what);
  }
  try {
    return Parse(root, path);
  } catch (const ParseError& e) {
    return Status::Error(e.message);
  } catch (const std::exception& e) {
    return Status::Error(path + ": " + e.what());
  }
}

StatusOr<MechanismFile> ReadMechanismFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read error");
  return ParseMechanism(text.str(), path);
}

}  // namespace constraint
