#ifndef CONSTRAINT_SYSTEM_CONSTANT_SLOT_H_
#define CONSTRAINT_SYSTEM_CONSTANT_SLOT_H_

#include <array>
#include <vector>

#include "constraint/algebra/dual_quaternion.h"
#include "constraint/algebra/multi_affine_polynomial.h"
#include "constraint/system/loop_closure.h"

namespace constraint {

/// A loop product as a function of one of its constant factors, the slot (a robot's
/// target): the product is linear in the slot's eight components, so the loop is
/// expanded once with each basis element there, and a value costs one 8-term
/// combination per coefficient instead of an expansion (docs/ARCHITECTURE.md, "IK:
/// refilling the target").
///
/// Rounding: a basis element's components are 0 and 1, so its products are exact and
/// each basis expansion rounds as the loop without the slot does; the combination adds
/// one product and at most seven sums per coefficient, fewer than the 17 roundings
/// LoopClosure::ExpansionRounding allows the slot as a factor of its own. So Expand()
/// lies within ExpansionRounding() · ExpandMagnitudes() of the exact product, as
/// Loop(value, radius).Expand() does. Copyable value type.
class ConstantSlotExpansion {
 public:
  ConstantSlotExpansion() = default;
  /// `factors[slot]` is the slot (its constant there is ignored).
  /// @throws std::invalid_argument if it is not a constant, or as LoopClosure.
  ConstantSlotExpansion(std::vector<LoopFactor> factors, int slot);

  /// The loop with `value` (within `radius` of the exact one) in the slot.
  LoopClosure Loop(const DualQuaternion<double>& value, const DualQuaternion<double>& radius) const;
  /// Loop(value, ·).Expand(), from the basis expansions.
  DualQuaternion<MultiAffinePolynomial> Expand(const DualQuaternion<double>& value) const;
  /// Loop(value, radius).ExpandMagnitudes(), from the basis expansions.
  DualQuaternion<MultiAffinePolynomial> ExpandMagnitudes(const DualQuaternion<double>& value,
                                                         const DualQuaternion<double>& radius) const;
  /// Loop(·, ·).ExpansionRounding(): the bound of Expand() in units of its magnitudes.
  double ExpansionRounding() const { return gamma_; }
  int slot() const { return slot_; }

 private:
  // One component of the product: its monomials and, per monomial, the coefficient of
  // each basis element's expansion.
  struct Combination {
    std::vector<Monomial> monomials;
    std::vector<std::array<double, 8>> weights;
  };
  static std::array<Combination, 8> Tabulate(const std::array<DualQuaternion<MultiAffinePolynomial>, 8>& basis);
  static DualQuaternion<MultiAffinePolynomial> Combine(const std::array<Combination, 8>& table,
                                                       const std::array<double, 8>& weights);

  std::vector<LoopFactor> factors_;
  int slot_ = -1;
  double gamma_ = 0.0;
  std::array<Combination, 8> product_{}, magnitudes_{};
};

}  // namespace constraint

#endif  // CONSTRAINT_SYSTEM_CONSTANT_SLOT_H_
