#include "constraint/model/assembly.h"

#include <cmath>
#include <map>
#include <numbers>

#include <fmt/format.h>

namespace constraint {
namespace {

std::optional<int> Find(const std::map<std::string, int, std::less<>>& index,
                        std::string_view name) {
  auto it = index.find(name);
  if (it == index.end()) return std::nullopt;
  return it->second;
}

// Whether angle `value` lies in `range` modulo one turn (a range of a turn or more holds
// every angle), with a little slack for rounding at its ends.
bool AngleInRange(double value, const Range& range) {
  constexpr double kTurn = 2 * std::numbers::pi;
  if (range.width() >= kTurn) return true;
  const double slack = 1e-12 * (1 + std::abs(value) + std::abs(range.lo) + std::abs(range.hi));
  double past = std::fmod(value - range.lo, kTurn);  // how far past lo, in [0, 2π)
  if (past < 0) past += kTurn;
  return past <= range.width() + slack || kTurn - past <= slack;
}

// A driven value of variable v of `joint`: finite and within the variable's range.
Status CheckDrivenValue(const Joint& joint, size_t v, double value) {
  const std::span<const JointVariableSpec> specs = JointVariables(joint.type);
  const std::string field = specs.size() == 1 ? std::string("value")
                                              : fmt::format("value.{}", specs[v].suffix);
  auto fail = [&](const std::string& what) {
    return Status::Error(fmt::format("joint '{}': {}: {}", joint.name, field, what));
  };
  const std::optional<Range>& range = joint.setting(v).range;
  if (!std::isfinite(value)) return fail("expected a finite number");
  if (range && specs[v].kind == VariableKind::kLength && !range->Contains(value)) {
    return fail(fmt::format("{} is outside the range [{}, {}]", value, range->lo, range->hi));
  }
  if (range && specs[v].kind == VariableKind::kAngle && !AngleInRange(value, *range)) {
    return fail(fmt::format("{} is outside the range [{}, {}] (modulo one turn)", value,
                            range->lo, range->hi));
  }
  return Status::Ok();
}

}  // namespace

std::optional<int> Assembly::FindBody(std::string_view name) const {
  for (size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::optional<int> Assembly::FindJoint(std::string_view name) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return std::nullopt;
}

AssemblyBuilder& AssemblyBuilder::AddBody(Body body) {
  bodies_.push_back(std::move(body));
  return *this;
}

AssemblyBuilder& AssemblyBuilder::AddJoint(Joint joint) {
  joints_.push_back(std::move(joint));
  return *this;
}

StatusOr<Assembly> AssemblyBuilder::Build() const {
  Assembly assembly;
  std::map<std::string, int, std::less<>> bodies, joints;
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const Body& b = bodies_[i];
    if (b.name.empty()) return Status::Error(fmt::format("body {}: name: empty", i + 1));
    if (!bodies.emplace(b.name, static_cast<int>(i)).second) {
      return Status::Error(fmt::format("body '{}': name: a second body has this name", b.name));
    }
  }
  if (bodies_.empty()) return Status::Error("bodies: the assembly has no bodies");
  for (size_t i = 0; i < joints_.size(); ++i) {
    Joint j = joints_[i];
    if (j.name.empty()) return Status::Error(fmt::format("joint {}: name: empty", i + 1));
    const std::string where = fmt::format("joint '{}'", j.name);
    auto fail = [&](const std::string& field, const std::string& what) {
      return Status::Error(where + ": " + field + ": " + what);
    };
    if (!joints.emplace(j.name, static_cast<int>(i)).second) {
      return fail("name", "a second joint has this name");
    }
    const std::optional<int> a = Find(bodies, j.body_a), b = Find(bodies, j.body_b);
    if (!a) return fail("body_a", fmt::format("no body named '{}'", j.body_a));
    if (!b) return fail("body_b", fmt::format("no body named '{}'", j.body_b));
    if (*a == *b) return fail("body_b", fmt::format("the joint joins body '{}' to itself", j.body_a));
    if (auto defect = FrameDefect(j.frame_a)) return Status::Error(where + ": frame_a." + *defect);
    if (auto defect = FrameDefect(j.frame_b)) return Status::Error(where + ": frame_b." + *defect);
    j.frame_a = Normalized(j.frame_a);
    j.frame_b = Normalized(j.frame_b);
    const std::span<const JointVariableSpec> specs = JointVariables(j.type);
    if (!j.variables.empty() && j.variables.size() != specs.size()) {
      return fail("variables", fmt::format("{} settings for a {} joint with {} variables",
                                           j.variables.size(), JointTypeName(j.type), specs.size()));
    }
    j.variables.resize(specs.size());
    for (size_t v = 0; v < specs.size(); ++v) {
      const JointVariableSetting& s = j.variables[v];
      const std::string field = specs.size() == 1 ? std::string("range")
                                                  : fmt::format("range.{}", specs[v].suffix);
      if (s.range) {
        if (!std::isfinite(s.range->lo) || !std::isfinite(s.range->hi)) {
          return fail(field, "expected finite numbers");
        }
        if (s.range->lo > s.range->hi) {
          return fail(field, fmt::format("lo > hi ({} > {})", s.range->lo, s.range->hi));
        }
      }
      if (s.value) {
        if (Status ok = CheckDrivenValue(j, v, *s.value); !ok.ok()) return ok;
      }
      if (specs[v].kind == VariableKind::kLength && !s.range && !s.value) {
        return fail(field, fmt::format("missing: the {} variable '{}' needs bounds (the search "
                                       "needs a bounded domain) or a value",
                                       JointTypeName(j.type), specs[v].suffix));
      }
    }
    assembly.body_a_.push_back(*a);
    assembly.body_b_.push_back(*b);
    assembly.joints_.push_back(std::move(j));
  }
  assembly.bodies_ = bodies_;
  return assembly;
}

Status Assembly::Drive(int joint, size_t variable, double value) {
  if (joint < 0 || static_cast<size_t>(joint) >= joints_.size()) {
    return Status::Error(fmt::format("joint {}: no such joint", joint));
  }
  Joint& j = joints_[static_cast<size_t>(joint)];
  if (variable >= j.variables.size()) {
    return Status::Error(fmt::format("joint '{}': no variable {}", j.name, variable));
  }
  if (Status ok = CheckDrivenValue(j, variable, value); !ok.ok()) return ok;
  j.variables[variable].value = value;
  return Status::Ok();
}

std::string JointVariableName(const Joint& joint, size_t index) {
  return fmt::format("{}.{}", joint.name, JointVariables(joint.type)[index].suffix);
}

}  // namespace constraint
