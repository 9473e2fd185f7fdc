#include "constraint/formulate/dh_closure.h"

#include <numbers>
#include <stdexcept>

namespace constraint {

LoopClosure DhLoopClosure(const DhChain& chain) {
  // Consecutive constants are multiplied together (AppendConstant), so the loop has few
  // factors; each carries the bound on its rounding, so that certification proves a
  // root of the chain exactly as its numbers are given.
  std::vector<LoopFactor> factors;
  int next = 0;
  for (const DhLink& link : chain.links) {
    if (link.theta_varies()) {
      factors.push_back({LoopFactor::Kind::kRotationZ, {}, next++});
    } else {
      const DualQuaternion<double> rz = ConstantRotationZ(link.theta);
      AppendConstant(&factors, rz, RoundingRadius(rz, 2));
    }
    if (link.d_varies()) {
      factors.push_back({LoopFactor::Kind::kTranslationZ, {}, next++});
    } else if (link.d != 0.0) {
      AppendConstant(&factors, ConstantTranslation(0, 0, link.d));  // d/2: exact
    }
    const DualQuaternion<double> rx = ConstantRotationX(link.alpha);
    AppendConstant(&factors, rx, RoundingRadius(rx, 2));
    if (link.a != 0.0) AppendConstant(&factors, ConstantTranslation(link.a, 0, 0));
  }
  if (chain.target) {
    DualQuaternion<double> radius;
    const DualQuaternion<double> target = DualQuaternionFromTransform(*chain.target, &radius);
    AppendConstant(&factors, target.Conjugate(), radius);  // conjugation is exact
  }
  return LoopClosure(std::move(factors));
}

std::vector<Variable> DhVariables(const DhChain& chain) {
  std::vector<Variable> variables;
  const std::vector<std::string> names = chain.VariableNames();
  size_t next = 0;
  for (size_t i = 0; i < chain.links.size(); ++i) {
    const DhLink& link = chain.links[i];
    if (link.theta_varies()) {
      variables.push_back({names[next++], VariableKind::kAngle,
                           link.theta_range.value_or(Range{-std::numbers::pi, std::numbers::pi})});
    }
    if (link.d_varies()) {
      if (!link.d_range) {
        throw std::invalid_argument("link " + std::to_string(i + 1) +
                                    ": a prismatic or cylindrical joint needs a range for d "
                                    "(the search needs a bounded domain)");
      }
      variables.push_back({names[next++], VariableKind::kLength, *link.d_range});
    }
  }
  return variables;
}

EquationSystem BuildDhSystem(const DhChain& chain, const DhFormulationOptions& options) {
  if (chain.links.empty()) throw std::invalid_argument("the DH chain has no links");
  std::vector<Variable> variables = DhVariables(chain);
  if (variables.size() > static_cast<size_t>(kMaxVariables)) {
    throw std::invalid_argument("the DH chain has more than 64 variables");
  }
  std::vector<LoopClosure> loops{DhLoopClosure(chain)};
  for (LoopClosure& p : CyclicPermutationsOf(loops.front(), options.cyclic_permutations)) {
    loops.push_back(std::move(p));
  }
  return BuildClosureSystem(std::move(variables), std::move(loops), options.redundant_equation,
                            /*independent_loops=*/1);
}

}  // namespace constraint
