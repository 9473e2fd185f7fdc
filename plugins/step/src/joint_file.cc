// The joints side file of a STEP assembly (constraint-step-joints/1).

#include "constraint/step/joint_file.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "constraint/io/one_line_error.h"
#include "json_coupling_fields.h"
#include "json_fields.h"
#include "json_joint_fields.h"

namespace constraint::step {

namespace {

using nlohmann::json;
using namespace json_fields;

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

std::string CompoundNames() {
  std::string names;
  for (std::string_view n : CompoundJointTypeNames()) names += std::string(n) + ", ";
  return names + "distance";
}

JointFile Parse(const json& root, const std::string& path, const StepAssembly& step) {
  if (!root.is_object()) Fail(path, "expected a JSON object");
  CheckKeys(root, path + ":", {"format", "name", "description", "fixed", "joints", "couplings"});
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
  JointTypes joint_types;  // the lower pairs, which couplings may name
  for (size_t i = 0; i < joints.size(); ++i) {
    const json& j = joints[i];
    std::string where = fmt::format("{}: joints[{}]", path, i);
    if (!j.is_object()) Fail(where, "expected an object");
    if (j.contains("name") && j["name"].is_string()) where += " (" + j["name"].get<std::string>() + ")";
    const bool compound = j.contains("type") && j["type"].is_string() &&
                          IsCompoundTypeName(j["type"].get<std::string>());
    if (compound) {
      // A compound joint (README, "Assembly form", compound joints): its number,
      // "between" for a distance, and "range" for its slides; no "value".
      const std::string type_name = j["type"].get<std::string>();
      std::vector<std::string> keys = {"name", "type", "a", "b", "range", "description"};
      if (const std::string key = CompoundParameterKey(type_name); !key.empty()) keys.push_back(key);
      if (type_name == "distance") keys.push_back("between");
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (std::find(keys.begin(), keys.end(), it.key()) != keys.end()) continue;
        std::string list;
        for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
        Fail(Member(where, it.key()), "unknown field (expected one of: " + list + ")");
      }
    } else {
      CheckKeys(j, where, {"name", "type", "a", "b", "range", "value", "description"});
    }
    StepJoint joint;
    if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty()) {
      Fail(where + ".name", "missing (a non-empty string)");
    }
    joint.name = j["name"].get<std::string>();
    if (!j.contains("type") || !j["type"].is_string()) Fail(where + ".type", "missing (a string)");
    const auto type = ParseJointType(j["type"].get<std::string>());
    if (compound) {
      CompoundJoint c;
      ReadCompoundFields(j, where, j["type"].get<std::string>(), &c);
      joint.compound = c;
    } else if (!type) {
      Fail(where + ".type", "unknown joint type '" + j["type"].get<std::string>() +
                                "' (revolute, prismatic, cylindrical, spherical, universal, "
                                "planar, fixed, or a compound joint: " + CompoundNames() + ")");
    }
    if (type) joint.type = *type;
    for (const char* side : {"a", "b"}) {
      if (!j.contains(side)) Fail(where + "." + side, "missing");
    }
    joint.a = ReadEnd(j["a"], where + ".a", step);
    joint.b = ReadEnd(j["b"], where + ".b", step);
    if (!compound) ReadJointSettings(j, where, joint.type, &joint.variables);
    if (!compound) joint_types[joint.name] = joint.type;
    file.joints.push_back(std::move(joint));
  }
  // As in the assembly form (one parser for both).
  if (root.contains("couplings")) file.couplings = ReadCouplings(root["couplings"], path + ": couplings", joint_types);
  return file;
}

}  // namespace

StatusOr<JointFile> ParseJointFile(const std::string& text, const std::string& path,
                                   const StepAssembly& step) {
  return ParseJson(text, path, [&](const json& root) { return Parse(root, path, step); });
}

StatusOr<StepMechanism> ReadJointFile(const std::string& path, const StepAssembly& step) {
  StatusOr<std::string> text = ReadTextFile(path, "the joints file");
  if (!text.ok()) return text.status();
  StatusOr<JointFile> file = ParseJointFile(*text, path, step);
  if (!file.ok()) return file.status();
  StatusOr<StepMechanism> mechanism = MakeStepMechanism(step, file->joints, file->fixed_parts, file->couplings);
  if (!mechanism.ok()) return OneLineError(path + ": " + mechanism.status().message());
  return mechanism;
}

}  // namespace constraint::step
