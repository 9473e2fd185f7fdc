#include "constraint/solve/equation_system.h"

#include <bit>
#include <cmath>
#include <stdexcept>

namespace constraint {
namespace {

MultiAffinePolynomial FlipCharts(MultiAffinePolynomial p, Monomial far_charts) {
  for (Monomial m = far_charts & p.variables(); m != 0; m &= m - 1) {
    p = p.FlipChart(std::countr_zero(m));
  }
  return p;
}

}  // namespace

EquationSystem::EquationSystem(std::vector<Variable> variables, std::vector<LoopClosure> loops,
                               std::vector<Equation> equations)
    : variables_(std::move(variables)), loops_(std::move(loops)), equations_(std::move(equations)) {
  if (variables_.size() > static_cast<size_t>(kMaxVariables)) {
    throw std::invalid_argument("EquationSystem: at most 64 variables are supported");
  }
  const Monomial known = variables_.size() == 64 ? ~Monomial{0}
                                                 : (Monomial{1} << variables_.size()) - 1;
  for (size_t j = 0; j < equations_.size(); ++j) {
    const Equation& e = equations_[j];
    if (e.polynomial.variables() & ~known) {
      throw std::invalid_argument("EquationSystem: equation " + std::to_string(j) +
                                  " uses a variable the system does not have");
    }
    if (e.loop < 0 || e.loop >= static_cast<int>(loops_.size())) {
      throw std::invalid_argument("EquationSystem: equation " + std::to_string(j) +
                                  " names a loop the system does not have");
    }
    if (!e.redundant) primary_.push_back(static_cast<int>(j));
  }
  for (size_t i = 0; i < variables_.size(); ++i) {
    if (variables_[i].kind == VariableKind::kAngle) angles_ |= Monomial{1} << i;
  }
}

std::vector<std::string> EquationSystem::VariableNames() const {
  std::vector<std::string> names;
  for (const Variable& v : variables_) names.push_back(v.name);
  return names;
}

MultiAffinePolynomial EquationSystem::ChartPolynomial(int index, Monomial far_charts) const {
  return FlipCharts(equations_.at(index).polynomial, far_charts & angles_);
}

MultiAffinePolynomial EquationSystem::ChartMagnitudes(int index, Monomial far_charts) const {
  return FlipCharts(equations_.at(index).magnitudes, far_charts & angles_).Abs();
}

EquationSystem BuildClosureSystem(std::vector<Variable> variables, std::vector<LoopClosure> loops,
                                  bool with_redundant_equation, int independent_loops) {
  std::vector<Equation> equations;
  if (independent_loops < 0) independent_loops = static_cast<int>(loops.size());
  for (size_t l = 0; l < loops.size(); ++l) {
    const bool implied = static_cast<int>(l) >= independent_loops;
    const DualQuaternion<MultiAffinePolynomial> product = loops[l].Expand();
    const DualQuaternion<MultiAffinePolynomial> magnitudes = loops[l].ExpandMagnitudes();
    double scale = 0.0;
    for (int c = 0; c < 8; ++c) scale = std::max(scale, magnitudes.component(c).MaxAbsCoefficient());
    auto add = [&](int component, bool redundant) {
      const MultiAffinePolynomial& p = product.component(component);
      // A component whose coefficients are all rounding noise of the expansion
      // (below its own error bound) vanishes identically.
      if (p.MaxAbsCoefficient() <= 1e-13 * scale) return;
      equations.push_back({p, magnitudes.component(component), static_cast<int>(l), component,
                           redundant});
    };
    for (int c : kPrimaryComponents) add(c, implied);
    if (with_redundant_equation) add(kRedundantComponent, true);
  }
  return EquationSystem(std::move(variables), std::move(loops), std::move(equations));
}

}  // namespace constraint
