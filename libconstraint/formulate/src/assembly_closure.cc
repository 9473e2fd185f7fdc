#include "constraint/formulate/assembly_closure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "constraint/graph/tree_poses.h"
#include "constraint/model/rigid_transform.h"

#include "constraint/algebra/dual_quaternion.h"

namespace constraint {
namespace {

constexpr double kHalfSqrt2 = std::numbers::sqrt2 / 2;

DualQuaternion<double> Rotation(double w, double x, double y, double z) {
  return {{w, x, y, z}, {0, 0, 0, 0}};
}

// A constant rotation taking z to `axis` (exact for z itself).
DualQuaternion<double> ZTo(Axis axis) {
  switch (axis) {
    case Axis::kX: return Rotation(kHalfSqrt2, 0, kHalfSqrt2, 0);   // Ry(π/2)
    case Axis::kY: return Rotation(kHalfSqrt2, -kHalfSqrt2, 0, 0);  // Rx(−π/2)
    case Axis::kZ: break;
  }
  return Rotation(1, 0, 0, 0);
}

const DualQuaternion<double> kFlipZ = Rotation(0, 1, 0, 0);  // Rx(π): z → −z, exactly

// Appends factors, multiplying consecutive constants together.
class FactorList {
 public:
  // `radius` bounds the rounding of `g` (AppendConstant).
  void Constant(const DualQuaternion<double>& g, const DualQuaternion<double>& radius = {}) {
    AppendConstant(&factors_, g, radius);
  }
  void Motion(LoopFactor::Kind kind, int variable) { factors_.push_back({kind, {}, variable}); }
  std::vector<LoopFactor> Take() { return std::move(factors_); }

 private:
  std::vector<LoopFactor> factors_;
};

// Where a free variable is posed: 0 if its range holds it (an angle modulo 2π), else
// the nearest end of the range.
double RestValue(const Range& range, VariableKind kind) {
  if (kind == VariableKind::kLength) return std::clamp(0.0, range.lo, range.hi);
  const double turn = 2 * std::numbers::pi;
  if (std::floor(range.hi / turn) * turn >= range.lo) return 0.0;  // some 2πk in range
  auto distance = [&](double x) { return std::abs(std::remainder(x, turn)); };
  return distance(range.lo) <= distance(range.hi) ? range.lo : range.hi;
}

std::vector<JointVariableInfo> ClassifyVariables(const Assembly& assembly, const LoopSet& loops,
                                                 std::vector<int>* first_variable) {
  std::vector<JointVariableInfo> result;
  int unknowns = 0;
  for (size_t j = 0; j < assembly.joints().size(); ++j) {
    const Joint& joint = assembly.joints()[j];
    first_variable->push_back(static_cast<int>(result.size()));
    const auto specs = JointVariables(joint.type);
    for (size_t v = 0; v < specs.size(); ++v) {
      JointVariableInfo info;
      info.name = JointVariableName(joint, v);
      info.joint = static_cast<int>(j);
      info.index = static_cast<int>(v);
      info.kind = specs[v].kind;
      const JointVariableSetting s = joint.setting(v);
      if (s.value) {
        info.role = VariableRole::kDriven;
        info.value = *s.value;
      } else if (loops.in_loop[j]) {
        info.role = VariableRole::kUnknown;
      } else {
        info.role = VariableRole::kFree;
        info.value = s.range ? RestValue(*s.range, info.kind) : 0.0;
      }
      result.push_back(std::move(info));
    }
  }
  // A variable on no loop that a coupling ties to an unknown is an unknown too: through
  // the coupling it closes the loop (a gear train from a crank to a rocker), so it is
  // searched with the coupling equations rather than set after.
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t c = 0; c < assembly.couplings().size(); ++c) {
      const Coupling& k = assembly.couplings()[c];
      JointVariableInfo& a = result[static_cast<size_t>((*first_variable)[static_cast<size_t>(
                                                             assembly.CouplingJointA(static_cast<int>(c)))] +
                                                         k.variable_a)];
      JointVariableInfo& b = result[static_cast<size_t>((*first_variable)[static_cast<size_t>(
                                                             assembly.CouplingJointB(static_cast<int>(c)))] +
                                                         k.variable_b)];
      for (auto [from, to] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
        if (from->role == VariableRole::kUnknown && to->role == VariableRole::kFree) {
          to->role = VariableRole::kUnknown;
          to->value = 0.0;
          changed = true;
        }
      }
    }
  }
  for (JointVariableInfo& info : result) {  // numbered in joint order
    if (info.role == VariableRole::kUnknown) info.unknown = unknowns++;
  }
  if (unknowns > kMaxVariables) {
    throw std::invalid_argument(
        fmt::format("the loops have {} unknown joint variables; at most {} are supported",
                    unknowns, kMaxVariables));
  }
  return result;
}

// The frame a step starts from, F_a forward or F_b back, with its radius.
DualQuaternion<double> LeadingFrame(const Assembly& assembly, const JointStep& step,
                                    DualQuaternion<double>* radius) {
  const Joint& joint = assembly.joints()[step.joint];
  return DualQuaternionFromTransform((step.forward ? joint.frame_a : joint.frame_b).Transform(), radius);
}

// One joint step as loop factors: F_a · M(q) · F_b⁻¹ forward, F_b · M(q)⁻¹ · F_a⁻¹ back;
// without its leading frame when `lead` is false (the loop's first step, conjugated).
void AppendStep(const Assembly& assembly, const std::vector<JointVariableInfo>& variables,
                int first, const JointStep& step, FactorList* out, bool lead = true) {
  const Joint& joint = assembly.joints()[step.joint];
  const auto specs = JointVariables(joint.type);
  // A frame's rotation is the one its computed quaternion defines; the translation's
  // product with it carries a radius.
  DualQuaternion<double> ra, rb;
  const DualQuaternion<double> fa = DualQuaternionFromTransform(joint.frame_a.Transform(), &ra);
  const DualQuaternion<double> fb = DualQuaternionFromTransform(joint.frame_b.Transform(), &rb);
  if (lead) out->Constant(step.forward ? fa : fb, step.forward ? ra : rb);
  for (size_t n = 0; n < specs.size(); ++n) {
    const size_t v = step.forward ? n : specs.size() - 1 - n;
    const JointVariableInfo& info = variables[first + v];
    const JointVariableSpec& spec = specs[v];
    const DualQuaternion<double> to_axis =
        step.forward ? ZTo(spec.axis) : ZTo(spec.axis) * kFlipZ;
    if (info.role == VariableRole::kUnknown) {
      out->Constant(to_axis);
      out->Motion(spec.kind == VariableKind::kAngle ? LoopFactor::Kind::kRotationZ
                                                    : LoopFactor::Kind::kTranslationZ,
                  info.unknown);
      out->Constant(to_axis.Conjugate());
    } else {
      // Driven (a loop joint cannot be free): the elementary motion as a constant.
      const double q = step.forward ? info.value : -info.value;
      out->Constant(ZTo(spec.axis));
      if (spec.kind == VariableKind::kAngle) {
        const DualQuaternion<double> rz = ConstantRotationZ(q);
        out->Constant(rz, RoundingRadius(rz, 2));
      } else {
        out->Constant(ConstantTranslation(0, 0, q));  // q/2: exact
      }
      out->Constant(ZTo(spec.axis).Conjugate());
    }
  }
  out->Constant((step.forward ? fb : fa).Conjugate(), step.forward ? rb : ra);
}

// Couplings without an offset take it from the current values (driven ones, 0 else; a
// caller with a placement resolves them from it first), and driven sides are
// substituted away (ARCHITECTURE "Couplings").
Assembly PrepareCouplings(Assembly assembly) {
  if (assembly.couplings().empty()) return assembly;
  int total = 0;
  const std::vector<int> first = FirstJointVariables(assembly, &total);
  std::vector<double> values(static_cast<size_t>(total), 0.0);
  for (size_t j = 0; j < assembly.joints().size(); ++j) {
    const Joint& joint = assembly.joints()[j];
    for (size_t v = 0; v < JointVariables(joint.type).size(); ++v) {
      values[static_cast<size_t>(first[j]) + v] = joint.setting(v).value.value_or(0.0);
    }
  }
  return SubstituteDrivenCouplings(WithCouplingOffsets(std::move(assembly), values, first));
}

// Joint-order values with each coupling that has a free side (on no loop) applied to it:
// a free q_b follows q_a, else a free q_a follows q_b.
void ApplyFreeCouplings(const Assembly& assembly, const std::vector<JointVariableInfo>& variables,
                        const std::vector<int>& first, std::vector<double>* values) {
  for (size_t c = 0; c < assembly.couplings().size(); ++c) {
    const Coupling& k = assembly.couplings()[c];
    const int ja = assembly.CouplingJointA(static_cast<int>(c)), jb = assembly.CouplingJointB(static_cast<int>(c));
    const size_t ia = static_cast<size_t>(first[static_cast<size_t>(ja)] + k.variable_a);
    const size_t ib = static_cast<size_t>(first[static_cast<size_t>(jb)] + k.variable_b);
    const double offset = k.offset.value_or(0.0);
    if (variables[ib].role == VariableRole::kFree) {
      double qb = k.ratio * CouplingDriverValue(assembly.joints()[static_cast<size_t>(ja)], k.variable_a, (*values)[ia]) + offset;
      if (variables[ib].kind == VariableKind::kAngle) {
        qb = CouplingDriverValue(assembly.joints()[static_cast<size_t>(jb)], k.variable_b, qb);
      }
      (*values)[ib] = qb;
    } else if (variables[ia].role == VariableRole::kFree) {
      (*values)[ia] = ((*values)[ib] - offset) / k.ratio;
    }
  }
}

// The couplings between two variables of which neither is free, as equations of the
// system (a driven side a constant).
std::vector<CouplingEquation> CouplingEquations(const Assembly& assembly,
                                                const std::vector<JointVariableInfo>& variables,
                                                const std::vector<int>& first) {
  std::vector<CouplingEquation> equations;
  for (size_t c = 0; c < assembly.couplings().size(); ++c) {
    const Coupling& k = assembly.couplings()[c];
    const Joint& ja = assembly.joints()[static_cast<size_t>(assembly.CouplingJointA(static_cast<int>(c)))];
    const JointVariableInfo& a =
        variables[static_cast<size_t>(first[static_cast<size_t>(assembly.CouplingJointA(static_cast<int>(c)))] + k.variable_a)];
    const JointVariableInfo& b =
        variables[static_cast<size_t>(first[static_cast<size_t>(assembly.CouplingJointB(static_cast<int>(c)))] + k.variable_b)];
    if (a.role == VariableRole::kFree || b.role == VariableRole::kFree) continue;
    if (a.role != VariableRole::kUnknown && b.role != VariableRole::kUnknown) continue;
    CouplingEquation e;
    e.a = a.role == VariableRole::kUnknown ? a.unknown : -1;
    e.b = b.role == VariableRole::kUnknown ? b.unknown : -1;
    e.a_value = CouplingDriverValue(ja, k.variable_a, a.value);
    e.b_value = b.value;
    e.b_is_angle = b.kind == VariableKind::kAngle;
    e.ratio = k.ratio;
    e.offset = k.offset.value_or(0.0);
    e.a_turn_start = ja.setting(static_cast<size_t>(k.variable_a))
                         .range.value_or(DefaultJointRange(ja.type, static_cast<size_t>(k.variable_a)))
                         .lo;
    equations.push_back(e);
  }
  return equations;
}

EquationSystem BuildSystem(const Assembly& assembly, const LoopSet& loops,
                           const std::vector<JointVariableInfo>& variables,
                           const std::vector<int>& first_variable,
                           const AssemblyFormulationOptions& options) {
  std::vector<Variable> unknowns;
  for (const JointVariableInfo& info : variables) {
    if (info.role != VariableRole::kUnknown) continue;
    const JointVariableSetting s = assembly.joints()[info.joint].setting(info.index);
    const JointVariableSpec& spec = JointVariables(assembly.joints()[info.joint].type)[info.index];
    unknowns.push_back({info.name, spec.kind,
                        s.range.value_or(DefaultJointRange(assembly.joints()[info.joint].type,
                                                           info.index))});
  }
  // The loops in LoopSet order (independent, then redundant), so that system loop l is
  // loop l of the LoopSet; then the cyclic permutations of each.
  std::vector<LoopClosure> closures, permuted;
  for (size_t l = 0; l < loops.loops.size(); ++l) {
    // The loop conjugated by its first frame F₀: F₀·X = I exactly when X·F₀ = I, so the
    // product starts with the first joint's motion and the constants no longer carry
    // where the loop sits in the world (a linkage far from the origin gets the equations
    // it would have at the origin, with coefficients of its own size).
    FactorList factors;
    const std::vector<JointStep>& steps = loops.loops[l].steps;
    for (size_t k = 0; k < steps.size(); ++k) {
      AppendStep(assembly, variables, first_variable[steps[k].joint], steps[k], &factors, k > 0);
    }
    DualQuaternion<double> lead_radius;
    const DualQuaternion<double> lead = LeadingFrame(assembly, steps.front(), &lead_radius);
    factors.Constant(lead, lead_radius);
    LoopClosure closure(factors.Take());
    for (LoopClosure& p : CyclicPermutationsOf(closure, options.cyclic_permutations)) {
      permuted.push_back(std::move(p));
    }
    closures.push_back(std::move(closure));
  }
  for (LoopClosure& p : permuted) closures.push_back(std::move(p));
  EquationSystem system = BuildClosureSystem(std::move(unknowns), std::move(closures),
                                             options.redundant_equation, loops.independent);
  std::vector<CouplingEquation> couplings = CouplingEquations(assembly, variables, first_variable);
  if (couplings.empty()) return system;
  return WithCouplings(std::move(system), std::move(couplings));
}

}  // namespace

AssemblyFormulation::AssemblyFormulation(Assembly assembly,
                                         const AssemblyFormulationOptions& options)
    : assembly_(PrepareCouplings(std::move(assembly))),
      graph_(assembly_),
      loops_(FindLoops(assembly_, graph_, {.redundant_loops = options.redundant_loops})),
      variables_(ClassifyVariables(assembly_, loops_, &first_variable_)),
      system_(BuildSystem(assembly_, loops_, variables_, first_variable_, options)) {
  // A free variable that a coupling ties to a constant one rests where the coupling says.
  std::vector<double> values;
  for (const JointVariableInfo& info : variables_) values.push_back(info.value);
  ApplyFreeCouplings(assembly_, variables_, first_variable_, &values);
  for (size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].role == VariableRole::kFree) variables_[i].value = values[i];
  }
}

std::vector<double> AssemblyFormulation::JointValues(std::span<const double> unknowns) const {
  if (unknowns.size() != static_cast<size_t>(system_.num_variables())) {
    throw std::invalid_argument("AssemblyFormulation: wrong number of unknowns");
  }
  std::vector<double> values;
  for (const JointVariableInfo& info : variables_) {
    values.push_back(info.role == VariableRole::kUnknown ? unknowns[info.unknown] : info.value);
  }
  ApplyFreeCouplings(assembly_, variables_, first_variable_, &values);
  return values;
}

Eigen::Matrix4d AssemblyFormulation::StepTransform(const JointStep& step,
                                                   std::span<const double> all) const {
  const Joint& joint = assembly_.joints()[step.joint];
  const Eigen::Matrix4d m = JointTransform(
      joint, all.subspan(first_variable_[step.joint], JointVariables(joint.type).size()));
  return step.forward ? m : RigidInverse(m);
}

std::vector<Eigen::Matrix4d> AssemblyFormulation::BodyPoses(std::span<const double> unknowns) const {
  return PosesAtJointValues(JointValues(unknowns));
}

std::vector<Eigen::Matrix4d> AssemblyFormulation::PosesAtJointValues(
    std::span<const double> all) const {
  if (all.size() != variables_.size()) {
    throw std::invalid_argument("AssemblyFormulation: wrong number of joint values");
  }
  std::vector<Eigen::Matrix4d> poses(loops_.tree_order.size(), Eigen::Matrix4d::Identity());
  for (int b : loops_.tree_order) {
    const JointStep& step = loops_.tree_step[static_cast<size_t>(b)];
    if (step.joint < 0) continue;  // a root: the identity
    poses[static_cast<size_t>(b)] = poses[static_cast<size_t>(loops_.parent[static_cast<size_t>(b)])] * StepTransform(step, all);
  }
  return poses;
}

double AssemblyFormulation::ClosureResidual(std::span<const double> unknowns) const {
  const std::vector<double> all = JointValues(unknowns);
  double residual = 0.0;
  for (int l = 0; l < loops_.independent; ++l) {
    Eigen::Matrix4d product = Eigen::Matrix4d::Identity();
    for (const JointStep& step : loops_.loops[l].steps) product = product * StepTransform(step, all);
    residual = std::max(residual, (product - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff());
  }
  return residual;
}

}  // namespace constraint
