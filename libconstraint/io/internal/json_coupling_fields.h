// A coupling's fields (README, "Couplings"), shared by the mechanism file's assembly form
// (io) and the STEP joints file (plugins/step). Private, as json_fields.h.
#ifndef CONSTRAINT_IO_INTERNAL_JSON_COUPLING_FIELDS_H_
#define CONSTRAINT_IO_INTERNAL_JSON_COUPLING_FIELDS_H_

#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "constraint/model/coupling.h"
#include "constraint/model/joint.h"
#include "json_fields.h"

namespace constraint::json_fields {

// The joints a file names, by name, with their types: what a coupling's variables are
// looked up in.
using JointTypes = std::map<std::string, JointType, std::less<>>;

// "couplings": [{"name", "kind", "joint_a", "variable_a", "joint_b", "variable_b", "ratio",
// "offset"}]; variables by suffix ("theta", "d"), by default the first angle of joint_a
// and the first variable of joint_b of the kind the coupling takes. A joint the file does
// not name is left for AssemblyBuilder::Build to name ("coupling 'g': joint_b: no joint
// named 'x'"). `where` names the array ("f.json: couplings").
inline std::vector<Coupling> ReadCouplings(const Json& couplings, const std::string& where_array,
                                           const JointTypes& joint_types) {
  if (!couplings.is_array()) Fail(where_array, "expected an array");
  std::vector<Coupling> out;
  for (size_t i = 0; i < couplings.size(); ++i) {
    std::string where = fmt::format("{}[{}]", where_array, i);
    const Json& c = couplings[i];
    if (!c.is_object()) Fail(where, "expected an object");
    CheckKeys(c, where, {"name", "kind", "joint_a", "variable_a", "joint_b", "variable_b", "ratio",
                         "offset", "description"});
    Coupling coupling;
    coupling.name = String(Required(c, "name", where), where + ".name");
    where += " (" + coupling.name + ")";
    const std::string kind = String(Required(c, "kind", where), where + ".kind");
    const std::optional<CouplingKind> k = ParseCouplingKind(kind);
    if (!k) Fail(where + ".kind", "unknown coupling kind \"" + kind + "\" (expected gear, belt, rack_pinion or screw)");
    coupling.kind = *k;
    coupling.joint_a = String(Required(c, "joint_a", where), where + ".joint_a");
    coupling.joint_b = String(Required(c, "joint_b", where), where + ".joint_b");
    const bool rotary_b = *k == CouplingKind::kGear || *k == CouplingKind::kBelt;
    auto variable = [&](const char* key, const std::string& joint, VariableKind want) {
      auto type = joint_types.find(joint);
      if (type == joint_types.end()) return 0;  // the builder names the unknown joint
      const std::span<const JointVariableSpec> specs = JointVariables(type->second);
      if (!c.contains(key)) {
        for (size_t v = 0; v < specs.size(); ++v) {
          if (specs[v].kind == want) return static_cast<int>(v);
        }
        return 0;  // the builder says the joint has no such variable
      }
      const std::string suffix = String(c[key], where + "." + key);
      for (size_t v = 0; v < specs.size(); ++v) {
        if (specs[v].suffix == suffix) return static_cast<int>(v);
      }
      Fail(where + "." + key, fmt::format("the {} joint '{}' has no variable \"{}\"",
                                          JointTypeName(type->second), joint, suffix));
    };
    coupling.variable_a = variable("variable_a", coupling.joint_a, VariableKind::kAngle);
    coupling.variable_b = variable("variable_b", coupling.joint_b,
                                   rotary_b ? VariableKind::kAngle : VariableKind::kLength);
    coupling.ratio = Number(Required(c, "ratio", where), where + ".ratio");
    if (c.contains("offset")) coupling.offset = Number(c["offset"], where + ".offset");
    out.push_back(std::move(coupling));
  }
  return out;
}

}  // namespace constraint::json_fields

#endif  // CONSTRAINT_IO_INTERNAL_JSON_COUPLING_FIELDS_H_
