#include "constraint/system/constant_slot.h"

#include <map>
#include <stdexcept>
#include <string>

namespace constraint {

ConstantSlotExpansion::ConstantSlotExpansion(std::vector<LoopFactor> factors, int slot)
    : factors_(std::move(factors)), slot_(slot) {
  if (slot < 0 || slot >= static_cast<int>(factors_.size()) ||
      factors_[static_cast<size_t>(slot)].kind != LoopFactor::Kind::kConstant) {
    throw std::invalid_argument("ConstantSlotExpansion: factor " + std::to_string(slot) + " is not a constant");
  }
  std::array<DualQuaternion<MultiAffinePolynomial>, 8> basis, basis_magnitudes;
  for (int k = 0; k < 8; ++k) {
    DualQuaternion<double> unit{};
    unit.component(k) = 1.0;
    const LoopClosure loop = Loop(unit, {});
    basis[static_cast<size_t>(k)] = loop.Expand();
    basis_magnitudes[static_cast<size_t>(k)] = loop.ExpandMagnitudes();
    gamma_ = loop.ExpansionRounding();
  }
  product_ = Tabulate(basis);
  magnitudes_ = Tabulate(basis_magnitudes);
}

LoopClosure ConstantSlotExpansion::Loop(const DualQuaternion<double>& value,
                                        const DualQuaternion<double>& radius) const {
  std::vector<LoopFactor> factors = factors_;
  factors[static_cast<size_t>(slot_)].constant = value;
  factors[static_cast<size_t>(slot_)].radius = radius;
  return LoopClosure(std::move(factors));
}

DualQuaternion<MultiAffinePolynomial> ConstantSlotExpansion::Expand(const DualQuaternion<double>& value) const {
  std::array<double, 8> w{};
  for (int k = 0; k < 8; ++k) w[static_cast<size_t>(k)] = value.component(k);
  return Combine(product_, w);
}

DualQuaternion<MultiAffinePolynomial> ConstantSlotExpansion::ExpandMagnitudes(
    const DualQuaternion<double>& value, const DualQuaternion<double>& radius) const {
  const DualQuaternion<double> m = ConstantMagnitude(value, radius, gamma_);
  std::array<double, 8> w{};
  for (int k = 0; k < 8; ++k) w[static_cast<size_t>(k)] = m.component(k);
  return Combine(magnitudes_, w);
}

std::array<ConstantSlotExpansion::Combination, 8> ConstantSlotExpansion::Tabulate(
    const std::array<DualQuaternion<MultiAffinePolynomial>, 8>& basis) {
  std::array<Combination, 8> table;
  for (int c = 0; c < 8; ++c) {
    std::map<Monomial, std::array<double, 8>> weights;
    for (int k = 0; k < 8; ++k) {
      for (const auto& t : basis[static_cast<size_t>(k)].component(c).terms()) {
        weights[t.monomial][static_cast<size_t>(k)] = t.coefficient;
      }
    }
    Combination& out = table[static_cast<size_t>(c)];
    for (const auto& [m, w] : weights) {
      out.monomials.push_back(m);
      out.weights.push_back(w);
    }
  }
  return table;
}

DualQuaternion<MultiAffinePolynomial> ConstantSlotExpansion::Combine(const std::array<Combination, 8>& table,
                                                                     const std::array<double, 8>& weights) {
  DualQuaternion<MultiAffinePolynomial> out;
  for (int c = 0; c < 8; ++c) {
    const Combination& comb = table[static_cast<size_t>(c)];
    std::vector<MultiAffinePolynomial::Term> terms;
    terms.reserve(comb.monomials.size());
    for (size_t i = 0; i < comb.monomials.size(); ++i) {
      // A zero weight adds an exact zero (the weights are finite): the same sum, bit for
      // bit, as skipping it, without a branch per weight.
      double sum = 0.0;
      for (size_t k = 0; k < 8; ++k) sum += weights[k] * comb.weights[i][k];
      if (sum != 0.0) terms.push_back({comb.monomials[i], sum});
    }
    // Tabulate's monomials are distinct and in order.
    out.component(c) = MultiAffinePolynomial::FromSortedTerms(std::move(terms));
  }
  return out;
}

}  // namespace constraint
