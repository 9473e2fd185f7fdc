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

AssemblyBuilder& AssemblyBuilder::AddCoupling(Coupling coupling) {
  couplings_.push_back(std::move(coupling));
  return *this;
}

std::string_view CouplingKindName(CouplingKind kind) {
  switch (kind) {
    case CouplingKind::kGear: return "gear";
    case CouplingKind::kBelt: return "belt";
    case CouplingKind::kRackPinion: return "rack_pinion";
    case CouplingKind::kScrew: return "screw";
  }
  return "unknown";
}

std::optional<CouplingKind> ParseCouplingKind(std::string_view name) {
  for (CouplingKind k : {CouplingKind::kGear, CouplingKind::kBelt, CouplingKind::kRackPinion,
                         CouplingKind::kScrew}) {
    if (CouplingKindName(k) == name) return k;
  }
  return std::nullopt;
}

double CouplingDriverValue(const Joint& joint, int index, double value) {
  const JointVariableSpec& spec = JointVariables(joint.type)[static_cast<size_t>(index)];
  if (spec.kind != VariableKind::kAngle) return value;
  constexpr double kTurn = 2 * std::numbers::pi;
  const Range range = joint.setting(static_cast<size_t>(index)).range.value_or(
      DefaultJointRange(joint.type, static_cast<size_t>(index)));
  double v = value - kTurn * std::floor((value - range.lo) / kTurn);
  if (v >= range.lo + kTurn) v -= kTurn;  // rounding of the floor
  if (v < range.lo) v += kTurn;
  // A value at the range's hi end of a full turn stays there rather than wrap to lo.
  if (range.width() >= kTurn && std::abs(value - range.hi) <= 1e-12 * (1 + std::abs(value))) {
    return value;
  }
  return v;
}

namespace {

double CouplingValue(const Assembly& assembly, int c, const std::vector<double>& values,
                     const std::vector<int>& first, bool side_a) {
  const Coupling& k = assembly.couplings()[static_cast<size_t>(c)];
  const int j = side_a ? assembly.CouplingJointA(c) : assembly.CouplingJointB(c);
  const int v = side_a ? k.variable_a : k.variable_b;
  const double q = values[static_cast<size_t>(first[static_cast<size_t>(j)] + v)];
  return side_a ? CouplingDriverValue(assembly.joints()[static_cast<size_t>(j)], v, q) : q;
}

bool CoupledAngle(const Assembly& assembly, int c) {
  const Coupling& k = assembly.couplings()[static_cast<size_t>(c)];
  const Joint& b = assembly.joints()[static_cast<size_t>(assembly.CouplingJointB(c))];
  return JointVariables(b.type)[static_cast<size_t>(k.variable_b)].kind == VariableKind::kAngle;
}

}  // namespace

Assembly WithCouplingOffsets(Assembly assembly, const std::vector<double>& joint_values,
                             const std::vector<int>& first_variable) {
  for (size_t c = 0; c < assembly.couplings_.size(); ++c) {
    Coupling& k = assembly.couplings_[c];
    if (k.offset) continue;
    const int ci = static_cast<int>(c);
    const double qa = CouplingValue(assembly, ci, joint_values, first_variable, true);
    const double qb = CouplingValue(assembly, ci, joint_values, first_variable, false);
    k.offset = qb - k.ratio * qa;
  }
  return assembly;
}

Assembly SubstituteDrivenCouplings(Assembly assembly) {
  std::vector<bool> done(assembly.couplings_.size(), false);
  auto within = [](const Joint& joint, int index, double value) {
    const JointVariableSpec& spec = JointVariables(joint.type)[static_cast<size_t>(index)];
    const std::optional<Range> range = joint.setting(static_cast<size_t>(index)).range;
    if (!range) return true;
    return spec.kind == VariableKind::kAngle ? AngleInRange(value, *range) : range->Contains(value);
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t c = 0; c < done.size(); ++c) {
      const Coupling& k = assembly.couplings_[c];
      if (done[c] || !k.offset) continue;
      Joint& ja = assembly.joints_[static_cast<size_t>(assembly.coupling_a_[c])];
      Joint& jb = assembly.joints_[static_cast<size_t>(assembly.coupling_b_[c])];
      const std::optional<double> va = ja.setting(static_cast<size_t>(k.variable_a)).value;
      const std::optional<double> vb = jb.setting(static_cast<size_t>(k.variable_b)).value;
      const bool b_angle =
          JointVariables(jb.type)[static_cast<size_t>(k.variable_b)].kind == VariableKind::kAngle;
      if (va && !vb) {
        double qb = k.ratio * CouplingDriverValue(ja, k.variable_a, *va) + *k.offset;
        if (b_angle) qb = CouplingDriverValue(jb, k.variable_b, qb);
        if (!within(jb, k.variable_b, qb)) continue;
        jb.variables[static_cast<size_t>(k.variable_b)].value = qb;
      } else if (vb && !va && !b_angle) {
        const double qa = (*vb - *k.offset) / k.ratio;
        if (!within(ja, k.variable_a, qa)) continue;
        ja.variables[static_cast<size_t>(k.variable_a)].value = qa;
      } else {
        continue;
      }
      done[c] = true;
      changed = true;
    }
  }
  std::vector<Coupling> kept;
  std::vector<int> kept_a, kept_b;
  for (size_t c = 0; c < done.size(); ++c) {
    if (done[c]) continue;
    kept.push_back(assembly.couplings_[c]);
    kept_a.push_back(assembly.coupling_a_[c]);
    kept_b.push_back(assembly.coupling_b_[c]);
  }
  assembly.couplings_ = std::move(kept);
  assembly.coupling_a_ = std::move(kept_a);
  assembly.coupling_b_ = std::move(kept_b);
  return assembly;
}

double CouplingResidual(const Assembly& assembly, int c, const std::vector<double>& joint_values,
                        const std::vector<int>& first_variable) {
  const Coupling& k = assembly.couplings()[static_cast<size_t>(c)];
  const double qa = CouplingValue(assembly, c, joint_values, first_variable, true);
  const double qb = CouplingValue(assembly, c, joint_values, first_variable, false);
  const double r = qb - k.ratio * qa - k.offset.value_or(0.0);
  return CoupledAngle(assembly, c) ? std::remainder(r, 2 * std::numbers::pi) : r;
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
  std::map<std::string, int, std::less<>> couplings;
  for (size_t i = 0; i < couplings_.size(); ++i) {
    const Coupling& k = couplings_[i];
    if (k.name.empty()) return Status::Error(fmt::format("coupling {}: name: empty", i + 1));
    const std::string where = fmt::format("coupling '{}'", k.name);
    auto fail = [&](const std::string& field, const std::string& what) {
      return Status::Error(where + ": " + field + ": " + what);
    };
    if (!couplings.emplace(k.name, static_cast<int>(i)).second) {
      return fail("name", "a second coupling has this name");
    }
    const std::optional<int> a = Find(joints, k.joint_a), b = Find(joints, k.joint_b);
    if (!a) return fail("joint_a", fmt::format("no joint named '{}'", k.joint_a));
    if (!b) return fail("joint_b", fmt::format("no joint named '{}'", k.joint_b));
    const bool rotary_b = k.kind == CouplingKind::kGear || k.kind == CouplingKind::kBelt;
    auto check = [&](const std::string& field, int joint, int index, VariableKind want) -> Status {
      const Joint& j = assembly.joints_[static_cast<size_t>(joint)];
      const std::span<const JointVariableSpec> specs = JointVariables(j.type);
      if (index < 0 || index >= static_cast<int>(specs.size())) {
        return fail(field, fmt::format("{} is not a variable of the {} joint '{}' ({} variables)",
                                       index, JointTypeName(j.type), j.name, specs.size()));
      }
      if (specs[static_cast<size_t>(index)].kind != want) {
        return fail(field, fmt::format("a {} coupling needs {} here, and '{}' is {}",
                                       CouplingKindName(k.kind),
                                       want == VariableKind::kAngle ? "an angle" : "a length",
                                       JointVariableName(j, static_cast<size_t>(index)),
                                       want == VariableKind::kAngle ? "a length" : "an angle"));
      }
      return Status::Ok();
    };
    if (Status s = check("variable_a", *a, k.variable_a, VariableKind::kAngle); !s.ok()) return s;
    if (Status s = check("variable_b", *b, k.variable_b,
                         rotary_b ? VariableKind::kAngle : VariableKind::kLength);
        !s.ok()) {
      return s;
    }
    if (*a == *b && k.variable_a == k.variable_b) {
      return fail("variable_b", "the coupling joins a variable to itself");
    }
    if (!std::isfinite(k.ratio) || k.ratio == 0.0) {
      return fail("ratio", fmt::format("expected a finite non-zero number, got {}", k.ratio));
    }
    if (k.offset && !std::isfinite(*k.offset)) return fail("offset", "expected a finite number");
    assembly.couplings_.push_back(k);
    assembly.coupling_a_.push_back(*a);
    assembly.coupling_b_.push_back(*b);
  }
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
