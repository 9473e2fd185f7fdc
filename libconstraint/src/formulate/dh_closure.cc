#include "constraint/formulate/dh_closure.h"

#include <numbers>
#include <stdexcept>

namespace constraint {

LoopClosure DhLoopClosure(const DhChain& chain) {
  std::vector<LoopFactor> factors;
  // Consecutive constants are multiplied together, so the loop has few factors.
  auto push_constant = [&](const DualQuaternion<double>& g) {
    if (!factors.empty() && factors.back().kind == LoopFactor::Kind::kConstant) {
      factors.back().constant = factors.back().constant * g;
    } else {
      factors.push_back({LoopFactor::Kind::kConstant, g, -1});
    }
  };
  int next = 0;
  for (const DhLink& link : chain.links) {
    if (link.theta_varies()) {
      factors.push_back({LoopFactor::Kind::kRotationZ, {}, next++});
    } else {
      push_constant(ConstantRotationZ(link.theta));
    }
    if (link.d_varies()) {
      factors.push_back({LoopFactor::Kind::kTranslationZ, {}, next++});
    } else if (link.d != 0.0) {
      push_constant(ConstantTranslation(0, 0, link.d));
    }
    push_constant(ConstantRotationX(link.alpha) * ConstantTranslation(link.a, 0, 0));
  }
  if (chain.target) push_constant(DualQuaternionFromTransform(*chain.target).Conjugate());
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
