#include "constraint/formulate/targeted_dh_system.h"

#include <bit>
#include <stdexcept>
#include <string>

namespace constraint {

StatusOr<TargetedDhSystem> TargetedDhSystem::Create(const DhChain& arm, const DhFormulationOptions& options) {
  if (options.cyclic_permutations != CyclicPermutations::kNone) {
    return Status::Error("formulation: a target is refilled only without cyclic permutations");
  }
  DhChain chain = arm;
  chain.target.reset();
  TargetedDhSystem out;
  try {
    if (chain.links.empty()) throw std::invalid_argument("the DH chain has no links");
    out.variables_ = DhVariables(chain);
  } catch (const std::invalid_argument& e) {
    return Status::Error(e.what());
  }
  if (out.variables_.size() > static_cast<size_t>(kMaxClosureVariables)) {
    return Status::Error("the DH chain has " + std::to_string(out.variables_.size()) +
                         " variables; a closure system supports at most " + std::to_string(kMaxClosureVariables));
  }
  const LoopClosure product = DhLoopClosure(chain);
  out.length_unit_ = LengthUnit({product});
  for (Variable& v : out.variables_) {
    if (v.kind == VariableKind::kLength) v.scale = out.length_unit_;
  }
  std::vector<LoopFactor> factors = InLengthUnit(product, out.length_unit_).factors();
  factors.push_back({LoopFactor::Kind::kConstant, DualQuaternion<double>{}, -1});
  const int slot = static_cast<int>(factors.size()) - 1;
  out.expansion_ = ConstantSlotExpansion(std::move(factors), slot);
  out.redundant_equation_ = options.redundant_equation;
  return out;
}

TargetSlot TargetedDhSystem::SlotOf(const Eigen::Matrix4d& target) const {
  DualQuaternion<double> radius;
  const DualQuaternion<double> g = DualQuaternionFromTransform(target, &radius);
  TargetSlot slot{g.Conjugate(), radius};  // conjugation is exact
  // A power of two: exact.
  for (Quaternion<double>* d : {&slot.value.dual, &slot.radius.dual}) {
    *d = {d->w / length_unit_, d->x / length_unit_, d->y / length_unit_, d->z / length_unit_};
  }
  return slot;
}

EquationSystem TargetedDhSystem::At(const TargetSlot& slot) const {
  std::vector<Equation> equations;
  AppendClosureEquations(kLoop, expansion_.Expand(slot.value), expansion_.ExpandMagnitudes(slot.value, slot.radius),
                         expansion_.ExpansionRounding(), /*implied=*/false, redundant_equation_, &equations);
  return EquationSystem(variables_, {expansion_.Loop(slot.value, slot.radius)}, std::move(equations), length_unit_);
}

}  // namespace constraint
