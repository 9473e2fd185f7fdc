#include "constraint/system/equation_system.h"

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace constraint {

EquationSystem::EquationSystem(std::vector<Variable> variables, std::vector<LoopClosure> loops,
                               std::vector<Equation> equations, double length_unit)
    : variables_(std::move(variables)),
      loops_(std::move(loops)),
      equations_(std::move(equations)),
      length_unit_(length_unit) {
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
  const Equation& e = equations_.at(index);
  // Every far-chart angle of the equation's loop flips, including those the polynomial
  // does not contain: the loop product carries the factor cos(θ/2) of each of its
  // angles, so an f₀ free of t is −t'·f₀ in the far chart (zero at θ = π), not f₀.
  return e.polynomial.FlipCharts(far_charts & angles_ & loops_[e.loop].variables());
}

MultiAffinePolynomial EquationSystem::ChartMagnitudes(int index, Monomial far_charts) const {
  const Equation& e = equations_.at(index);
  return e.magnitudes.FlipCharts(far_charts & angles_ & loops_[e.loop].variables()).Abs();
}

double LengthUnit(const std::vector<LoopClosure>& loops) {
  double longest = 0.0;
  for (const LoopClosure& loop : loops) {
    for (const LoopFactor& f : loop.factors()) {
      if (f.kind != LoopFactor::Kind::kConstant) continue;
      // The dual part of a rigid motion is t·q/2: its norm is half the translation's
      // (times the norm of q, which merged constants keep near 1).
      const Quaternion<double>& d = f.constant.dual;
      const Quaternion<double>& r = f.constant.real;
      const Quaternion<double>& dr = f.radius.dual;
      const double rotation = std::sqrt(r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z);
      if (!(rotation > 0)) continue;
      // A translation within its rounding radius is no length at all (frames that cancel,
      // as two coaxial joints between the same bodies): it must not set the unit.
      const double norm = std::sqrt(d.w * d.w + d.x * d.x + d.y * d.y + d.z * d.z);
      if (norm <= 4 * (std::abs(dr.w) + std::abs(dr.x) + std::abs(dr.y) + std::abs(dr.z))) continue;
      longest = std::max(longest, 2 * norm / rotation);
    }
  }
  if (!(longest > 0) || !std::isfinite(longest)) return 1.0;
  return std::exp2(std::round(std::log2(longest)));
}

void AppendClosureEquations(int loop, const DualQuaternion<MultiAffinePolynomial>& product,
                            const DualQuaternion<MultiAffinePolynomial>& magnitudes, double gamma, bool implied,
                            bool with_redundant_equation, std::vector<Equation>* equations) {
  auto add = [&](int component, bool redundant) {
    const MultiAffinePolynomial& p = product.component(component);
    // Only a component that is zero within its own rounding bound may vanish
    // identically; one that is merely small beside the others is an equation.
    if (VanishesWithinRounding(p, magnitudes.component(component), gamma)) return;
    equations->push_back({p, magnitudes.component(component), loop, component, redundant});
  };
  for (int c : kPrimaryComponents) add(c, implied);
  if (with_redundant_equation) add(kRedundantComponent, true);
}

LoopClosure InLengthUnit(const LoopClosure& loop, double length_unit) {
  std::vector<LoopFactor> factors = loop.factors();
  for (LoopFactor& f : factors) {
    if (f.kind != LoopFactor::Kind::kConstant) continue;
    for (Quaternion<double>* d : {&f.constant.dual, &f.radius.dual}) {
      *d = {d->w / length_unit, d->x / length_unit, d->y / length_unit, d->z / length_unit};
    }
  }
  return LoopClosure(std::move(factors));
}

EquationSystem BuildClosureSystem(std::vector<Variable> variables, std::vector<LoopClosure> loops,
                                  bool with_redundant_equation, int independent_loops) {
  // Before anything is expanded: a loop's equations have 2^n terms, and corner tables
  // hold at most 2^20 values (the pipeline's own limit, kMaxLoopVariables, is lower).
  for (size_t l = 0; l < loops.size(); ++l) {
    const int n = std::popcount(loops[l].variables());
    if (n > kMaxClosureVariables) {
      throw std::invalid_argument("loop " + std::to_string(l + 1) + " has " + std::to_string(n) +
                                  " variables; a closure system supports at most " +
                                  std::to_string(kMaxClosureVariables) + " per loop");
    }
  }
  // Lengths in units of the characteristic length: a mechanism in micrometres or in
  // kilometres gives the same equations, ranks, planner choices and σ as in metres.
  // A power of two scales every translation and length variable exactly.
  const double length = LengthUnit(loops);
  if (length != 1.0) {
    for (LoopClosure& loop : loops) loop = InLengthUnit(loop, length);
    for (Variable& v : variables) {
      if (v.kind == VariableKind::kLength) v.scale = length;
    }
  }
  std::vector<Equation> equations;
  if (independent_loops < 0) independent_loops = static_cast<int>(loops.size());
  for (size_t l = 0; l < loops.size(); ++l) {
    const bool implied = static_cast<int>(l) >= independent_loops;
    AppendClosureEquations(static_cast<int>(l), loops[l].Expand(), loops[l].ExpandMagnitudes(),
                           loops[l].ExpansionRounding(), implied, with_redundant_equation, &equations);
  }
  return EquationSystem(std::move(variables), std::move(loops), std::move(equations), length);
}

EquationSystem WithCouplings(EquationSystem system, std::vector<CouplingEquation> couplings) {
  const int n = system.num_variables();
  for (size_t c = 0; c < couplings.size(); ++c) {
    const CouplingEquation& e = couplings[c];
    const std::string where = "WithCouplings: coupling " + std::to_string(c) + ": ";
    if (e.a >= n || e.b >= n || (e.a < 0 && e.b < 0)) {
      throw std::invalid_argument(where + "a variable the system does not have, or no variable");
    }
    if (e.a >= 0 && system.variables()[static_cast<size_t>(e.a)].kind != VariableKind::kAngle) {
      throw std::invalid_argument(where + "its driving side must be an angle");
    }
    if (e.b >= 0 && (system.variables()[static_cast<size_t>(e.b)].kind == VariableKind::kAngle) != e.b_is_angle) {
      throw std::invalid_argument(where + "b_is_angle disagrees with the variable's kind");
    }
    if (!std::isfinite(e.ratio) || e.ratio == 0.0 || !std::isfinite(e.offset)) {
      throw std::invalid_argument(where + "ratio must be finite and non-zero, offset finite");
    }
  }
  system.couplings_ = std::move(couplings);
  return system;
}

}  // namespace constraint
