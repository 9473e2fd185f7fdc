// The joints side file of a STEP assembly (constraint-step-joints/1).

#include "constraint/step/joint_file.h"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "constraint/io/one_line_error.h"

namespace constraint::step {

namespace {

using nlohmann::json;

struct ParseError {
  std::string message;
};

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw ParseError{where + ": " + what};
}

std::string TypeName(const json& j) { return j.type_name(); }

void CheckKeys(const json& j, const std::string& where, std::initializer_list<const char*> keys) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) {
      std::string list;
      for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      // At the top level `where` is "path:", then the key follows as a field.
      Fail(where.back() == ':' ? where + " " + it.key() : where + "." + it.key(),
           "unknown field (accepted: " + list + ")");
    }
  }
}

double Number(const json& j, const std::string& where) {
  if (!j.is_number()) Fail(where, "expected a number, got " + TypeName(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(where, "not a finite number");
  return v;
}

Eigen::Vector3d Vector(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) Fail(where, "expected an array of 3 numbers");
  return {Number(j[0], where + "[0]"), Number(j[1], where + "[1]"), Number(j[2], where + "[2]")};
}

Range ReadRange(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2) Fail(where, "expected [lo, hi]");
  Range r{Number(j[0], where + "[0]"), Number(j[1], where + "[1]")};
  if (r.lo > r.hi) Fail(where, "lo > hi");
  return r;
}

// x defaults to the axis least aligned with z, made orthogonal to it.
Eigen::Vector3d PerpendicularTo(const Eigen::Vector3d& z) {
  Eigen::Index i;
  z.cwiseAbs().minCoeff(&i);
  Eigen::Vector3d x = Eigen::Vector3d::Unit(i);
  return x - x.dot(z) / z.squaredNorm() * z;
}

Frame ReadFrame(const json& j, const std::string& where) {
  if (!j.is_object()) Fail(where, "expected an object {origin, z, x}");
  CheckKeys(j, where, {"origin", "z", "x"});
  Frame f;
  if (j.contains("origin")) f.origin = Vector(j["origin"], where + ".origin");
  if (j.contains("z")) f.z = Vector(j["z"], where + ".z");
  if (j.contains("x")) {
    f.x = Vector(j["x"], where + ".x");
  } else if (j.contains("z") && f.z.allFinite() && f.z.norm() > 0) {
    f.x = PerpendicularTo(f.z);
  }
  if (auto defect = FrameDefect(f)) throw ParseError{where + "." + *defect};
  return f;
}

int ReadPart(const json& j, const std::string& where, const StepAssembly& step) {
  if (!j.is_string()) Fail(where, "expected a part name or path, got " + TypeName(j));
  StatusOr<int> part = step.FindPart(j.get<std::string>());
  if (!part.ok()) Fail(where, part.status().message());
  return *part;
}

JointEnd ReadEnd(const json& j, const std::string& where, const StepAssembly& step) {
  JointEnd end;
  if (j.is_string()) {
    end.part = ReadPart(j, where, step);
    return end;
  }
  if (!j.is_object()) Fail(where, "expected a part name or {part, face | frame}, got " + TypeName(j));
  CheckKeys(j, where, {"part", "face", "frame"});
  if (!j.contains("part")) Fail(where + ".part", "missing");
  end.part = ReadPart(j["part"], where + ".part", step);
  if (j.contains("face") && j.contains("frame")) Fail(where, "give a face or a frame, not both");
  if (j.contains("face")) {
    const json& face = j["face"];
    // Not cast before the check: 2^32 + 3 would become face 3.
    if (!face.is_number_integer() || face.get<long long>() < 1 ||
        face.get<long long>() > std::numeric_limits<int>::max()) {
      Fail(where + ".face", "expected a face number ≥ 1");
    }
    end.face = static_cast<int>(face.get<long long>());
  }
  if (j.contains("frame")) end.frame = ReadFrame(j["frame"], where + ".frame");
  return end;
}

// "range"/"value": a number or [lo, hi] for one variable, or an object by variable.
void ReadSettings(const json& j, const std::string& where, StepJoint* joint) {
  const auto specs = JointVariables(joint->type);
  joint->variables.assign(specs.size(), {});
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
        size_t v = 0;
        while (v < specs.size() && specs[v].suffix != it.key()) ++v;
        if (v == specs.size()) {
          std::string list;
          for (const auto& s : specs) list += (list.empty() ? "" : ", ") + std::string(s.suffix);
          Fail(fw + "." + it.key(), fmt::format("a {} joint has no variable '{}' (it has: {})",
                                                JointTypeName(joint->type), it.key(), list));
        }
        set(v, it.value(), fw + "." + it.key());
      }
    } else if (specs.size() == 1) {
      set(0, field, fw);
    } else {
      Fail(fw, fmt::format("a {} joint has {} variables: give an object by variable name",
                           JointTypeName(joint->type), specs.size()));
    }
  }
}

JointFile Parse(const json& root, const std::string& path, const StepAssembly& step) {
  if (!root.is_object()) Fail(path, "expected a JSON object");
  CheckKeys(root, path + ":", {"format", "name", "description", "fixed", "joints"});
  if (!root.contains("format")) Fail(path + ": format", std::string("missing (\"") + kJointFileFormat + "\")");
  if (root["format"] != kJointFileFormat) {
    Fail(path + ": format", std::string("expected \"") + kJointFileFormat + "\", got " + root["format"].dump());
  }
  JointFile file;
  if (root.contains("fixed")) {
    const json& fixed = root["fixed"];
    if (!fixed.is_array()) Fail(path + ": fixed", "expected an array of part names");
    for (size_t i = 0; i < fixed.size(); ++i) {
      file.fixed_parts.push_back(ReadPart(fixed[i], fmt::format("{}: fixed[{}]", path, i), step));
    }
  }
  if (!root.contains("joints")) Fail(path + ": joints", "missing");
  const json& joints = root["joints"];
  if (!joints.is_array()) Fail(path + ": joints", "expected an array");
  for (size_t i = 0; i < joints.size(); ++i) {
    const json& j = joints[i];
    std::string where = fmt::format("{}: joints[{}]", path, i);
    if (!j.is_object()) Fail(where, "expected an object");
    if (j.contains("name") && j["name"].is_string()) where += " (" + j["name"].get<std::string>() + ")";
    CheckKeys(j, where, {"name", "type", "a", "b", "range", "value", "description"});
    StepJoint joint;
    if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty()) {
      Fail(where + ".name", "missing (a non-empty string)");
    }
    joint.name = j["name"].get<std::string>();
    if (!j.contains("type") || !j["type"].is_string()) Fail(where + ".type", "missing (a string)");
    const auto type = ParseJointType(j["type"].get<std::string>());
    if (!type) {
      Fail(where + ".type", "unknown joint type '" + j["type"].get<std::string>() +
                                "' (revolute, prismatic, cylindrical, spherical, universal, "
                                "planar, fixed)");
    }
    joint.type = *type;
    for (const char* side : {"a", "b"}) {
      if (!j.contains(side)) Fail(where + "." + side, "missing");
    }
    joint.a = ReadEnd(j["a"], where + ".a", step);
    joint.b = ReadEnd(j["b"], where + ".b", step);
    ReadSettings(j, where, &joint);
    file.joints.push_back(std::move(joint));
  }
  return file;
}

}  // namespace

StatusOr<JointFile> ParseJointFile(const std::string& text, const std::string& path,
                                   const StepAssembly& step) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    // Syntax errors, and numbers that overflow a double (out_of_range.406 for 1e999),
    // without the library's "[json.exception.parse_error.101] " tag.
    std::string what = e.what();
    if (auto p = what.find("] "); what.rfind("[json.exception.", 0) == 0 && p != std::string::npos) {
      what = what.substr(p + 2);
    }
    if (e.id == 406) what += " (not a finite number)";
    return OneLineError(path + ": not valid JSON: " + what);
  }
  try {
    return Parse(root, path, step);
  } catch (const ParseError& e) {
    return OneLineError(e.message);
  } catch (const json::exception& e) {
    return OneLineError(path + ": " + e.what());
  }
}

StatusOr<StepMechanism> ReadJointFile(const std::string& path, const StepAssembly& step) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  std::stringstream text;
  text << in.rdbuf();
  StatusOr<JointFile> file = ParseJointFile(text.str(), path, step);
  if (!file.ok()) return file.status();
  StatusOr<StepMechanism> mechanism = MakeStepMechanism(step, file->joints, file->fixed_parts);
  if (!mechanism.ok()) return OneLineError(path + ": " + mechanism.status().message());
  return mechanism;
}

}  // namespace constraint::step
