// The joint fields that the mechanism file's assembly form (io) and the STEP joints file
// (plugins/step) share: vectors, ranges, frames, and a joint's "range" and "value".
// Private, as json_fields.h.
#ifndef CONSTRAINT_IO_INTERNAL_JSON_JOINT_FIELDS_H_
#define CONSTRAINT_IO_INTERNAL_JSON_JOINT_FIELDS_H_

#include <cmath>
#include <numbers>
#include <string_view>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "constraint/algebra/range.h"
#include "constraint/model/compound_joint.h"
#include "constraint/model/frame.h"
#include "constraint/model/joint.h"
#include "json_fields.h"

namespace constraint::json_fields {

inline Eigen::Vector3d Vector3(const Json& j, const std::string& where) {
  const std::vector<double> v = Numbers(j, 3, where);
  return {v[0], v[1], v[2]};
}

// [lo, hi] with lo ≤ hi and a finite width (the search splits the domain by its widths
// and volumes, which would overflow).
inline Range ReadRange(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2) Fail(where, "expected [lo, hi]");
  const Range r{Number(j[0], where + "[0]"), Number(j[1], where + "[1]")};
  if (r.lo > r.hi) Fail(where, fmt::format("lo > hi ({} > {})", r.lo, r.hi));
  if (!std::isfinite(r.hi - r.lo)) {
    Fail(where, fmt::format("the width hi - lo of [{}, {}] overflows a double; give a "
                            "narrower range", r.lo, r.hi));
  }
  return r;
}

// {"origin", "z", "x"}, each optional (README, "Assembly form"); x defaults to the axis
// least aligned with z, made orthogonal to it, so that a revolute's zero angle is well
// defined without one.
inline Frame ReadFrame(const Json& j, const std::string& where) {
  if (!j.is_object()) Fail(where, "expected an object with \"origin\", \"z\" and \"x\"");
  CheckKeys(j, where, {"origin", "z", "x"});
  Frame f;
  if (j.contains("origin")) f.origin = Vector3(j["origin"], where + ".origin");
  if (j.contains("z")) f.z = Vector3(j["z"], where + ".z");
  if (j.contains("x")) {
    f.x = Vector3(j["x"], where + ".x");
  } else if (j.contains("z") && f.z.allFinite() && f.z.norm() > 0) {
    f.x = PerpendicularTo(f.z);
  }
  if (auto defect = FrameDefect(f)) throw FieldError{where + "." + *defect};
  return f;
}

// A joint's "range" ([lo, hi] for a joint of one variable, or {"theta": [lo, hi], …} by
// variable) and "value" (a number, or an object by variable) into one setting per
// variable of `type`.
inline void ReadJointSettings(const Json& j, const std::string& where, JointType type,
                              std::vector<JointVariableSetting>* variables) {
  const auto specs = JointVariables(type);
  variables->assign(specs.size(), {});
  auto index_of = [&](const std::string& key, const std::string& field) -> size_t {
    for (size_t v = 0; v < specs.size(); ++v) {
      if (specs[v].suffix == key) return v;
    }
    std::string list;
    for (const auto& s : specs) list += (list.empty() ? "" : ", ") + std::string(s.suffix);
    Fail(field + "." + key, fmt::format("a {} joint has no variable '{}' (it has: {})",
                                        JointTypeName(type), key, list.empty() ? "none" : list));
  };
  for (const char* key : {"range", "value"}) {
    if (!j.contains(key)) continue;
    const Json& field = j[key];
    const std::string fw = where + "." + key;
    if (specs.empty()) Fail(fw, "a fixed joint has no variables");
    const bool is_range = std::string(key) == "range";
    auto set = [&](size_t v, const Json& item, const std::string& iw) {
      if (is_range) {
        (*variables)[v].range = ReadRange(item, iw);
      } else {
        (*variables)[v].value = Number(item, iw);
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
                           JointTypeName(type), specs.size()));
    }
  }
}

// "distance" and its "between" (README, "Assembly form", compound joints): the compound
// joint a distance between two kinds of geometry is, and whether its number is the
// compound's distance or its offset.
struct DistanceKind {
  std::string_view between;
  CompoundJointType type;
  bool offset;
};
inline constexpr DistanceKind kDistanceKinds[] = {
    {"point-point", CompoundJointType::kSphSph, false},
    {"point-line", CompoundJointType::kCylSph, false},
    {"line-line", CompoundJointType::kRevCyl, false},
    {"point-plane", CompoundJointType::kPointInPlane, true},
    {"line-plane", CompoundJointType::kLineInPlane, true},
    {"plane-plane", CompoundJointType::kPlanarOffset, true},
};

inline bool IsCompoundTypeName(const std::string& name) {
  return name == "distance" || ParseCompoundJointType(name).has_value();
}

// The number parameter's key of a compound type name ("distance", "offset", "angle").
inline std::string CompoundParameterKey(const std::string& type_name) {
  if (type_name == "distance") return "distance";
  switch (CompoundJointParameter(*ParseCompoundJointType(type_name))) {
    case CompoundParameter::kDistance: return "distance";
    case CompoundParameter::kOffset: return "offset";
    case CompoundParameter::kAngle: return "angle";
    case CompoundParameter::kNone: break;
  }
  return "";
}

// A compound joint's own fields (its type, its number, "between" for "distance", and
// "range": the bounds of every sliding variable of its chain) into `c`; the caller reads
// the bodies and frames. @pre IsCompoundTypeName(type_name).
inline void ReadCompoundFields(const Json& j, const std::string& where, const std::string& type_name,
                               CompoundJoint* c) {
  const std::string key = CompoundParameterKey(type_name);
  if (type_name == "distance") {
    std::string list;
    for (const DistanceKind& k : kDistanceKinds) list += (list.empty() ? "" : ", ") + std::string(k.between);
    if (!j.contains("between")) Fail(where + ".between", "missing (one of " + list + ")");
    const std::string between = String(j["between"], where + ".between");
    const DistanceKind* kind = nullptr;
    for (const DistanceKind& k : kDistanceKinds) {
      if (k.between == between) kind = &k;
    }
    if (!kind) Fail(where + ".between", "unknown \"" + between + "\" (expected one of " + list + ")");
    c->type = kind->type;
    if (!j.contains("distance")) Fail(where + ".distance", "missing (a length ≥ 0)");
    const double d = Number(j["distance"], where + ".distance");
    if (!(d >= 0)) Fail(where + ".distance", fmt::format("must be ≥ 0, got {}", d));
    (kind->offset ? c->offset : c->distance) = d;
  } else {
    c->type = *ParseCompoundJointType(type_name);
    if (key == "distance" || key == "angle") {
      if (!j.contains(key)) {
        Fail(where + "." + key, key == "angle" ? "missing (radians, in [0, π])" : "missing (a length ≥ 0)");
      }
      const double v = Number(j[key], where + "." + key);
      if (key == "distance") {
        if (!(v >= 0)) Fail(where + ".distance", fmt::format("must be ≥ 0, got {}", v));
        c->distance = v;
      } else {
        if (!(v >= 0 && v <= std::numbers::pi)) {
          Fail(where + ".angle",
               fmt::format("must be in [0, π] radians (the angle between the z axes), got {}", v));
        }
        c->angle = v;
      }
    } else if (key == "offset") {
      c->offset = NumberOr(j, "offset", where, 0.0);
    }
  }
  if (j.contains("range")) c->length_range = ReadRange(j["range"], where + ".range");
}

}  // namespace constraint::json_fields

#endif  // CONSTRAINT_IO_INTERNAL_JSON_JOINT_FIELDS_H_
