#ifndef CONSTRAINT_SYSTEM_LOOP_CLOSURE_H_
#define CONSTRAINT_SYSTEM_LOOP_CLOSURE_H_

#include <array>
#include <span>
#include <vector>

#include "constraint/algebra/dual_quaternion.h"
#include "constraint/algebra/multi_affine_polynomial.h"

namespace constraint {

/// One factor of a loop product: a constant displacement, or a joint motion about or
/// along the local z axis driven by one variable.
struct LoopFactor {
  enum class Kind {
    kConstant,      ///< `constant` (any rigid transform, not necessarily unit).
    kRotationZ,     ///< r_z(t) = 1 + t k (Eq. 2.2); in the far chart (1 + t k) k.
    kTranslationZ,  ///< t_z(d) = 1 + ε (d/2) k (Eq. 2.4).
  };
  Kind kind = Kind::kConstant;
  DualQuaternion<double> constant{};
  int variable = -1;
  /// For a constant: a bound on |constant − exact| per component, where the exact
  /// constant is the one the mechanism's numbers define (cos and sin of a stored
  /// angle, products of such constants); zero when `constant` is exact. Interval
  /// evaluation (certification) and the magnitude bounds (pruning) enclose it.
  DualQuaternion<double> radius{};
};

/// A bound on the rounding of a constant computed within `ulps` units in the last
/// place per component (e.g. 2 for cos and sin, which glibc rounds within 1 ulp).
DualQuaternion<double> RoundingRadius(const DualQuaternion<double>& g, double ulps);

/// The constant `g` (within `radius` of the exact one) as a factor: multiplied into the
/// last factor when that is a constant (in interval arithmetic, so that the product's
/// radius encloses the exact product), appended otherwise.
void AppendConstant(std::vector<LoopFactor>* factors, const DualQuaternion<double>& g,
                    const DualQuaternion<double>& radius = {});

/// A closed kinematic loop as a product of dual-quaternion factors (Eq. 2.11) that
/// equals a real scalar exactly when the loop closes: its components i, j, k, εi, εj,
/// εk (and ε, the redundant one of §5.1) vanish. Each variable occurs in at most one
/// factor, so every component is multi-affine. Copyable value type.
class LoopClosure {
 public:
  LoopClosure() = default;
  /// @throws std::invalid_argument if a variable occurs in two factors.
  explicit LoopClosure(std::vector<LoopFactor> factors);

  const std::vector<LoopFactor>& factors() const { return factors_; }
  /// The variables that occur in the loop.
  Monomial variables() const { return variables_; }

  /// The product at the point x (x[i] is variable i, in chart coordinates), with the
  /// angle variables in `far_charts` in the far chart. T is double or Interval; with
  /// Interval, the result encloses the exact product, each constant taken within its
  /// radius.
  template <typename T>
  DualQuaternion<T> Evaluate(std::span<const T> x, Monomial far_charts) const;

  /// The product at x (as Evaluate, in double; `value` may be null) and its derivative
  /// by each loop variable: `gradient` gets one entry per variable of x, zero for those
  /// the loop does not contain. Prefix and suffix products: about three products per
  /// factor.
  void EvaluateWithGradient(std::span<const double> x, Monomial far_charts, DualQuaternion<double>* value,
                            std::vector<DualQuaternion<double>>* gradient) const;

  /// The product at every corner of the box [lo, hi] (indexed as x in Evaluate): entry
  /// c is the corner whose a-th loop variable, in increasing index order, is at hi iff
  /// bit a of c is set. Each half of the variables' corners is evaluated once (its
  /// constants multiplied out), so this costs about one product per corner instead of
  /// one per factor per corner.
  template <typename T>
  std::vector<DualQuaternion<T>> EvaluateCorners(std::span<const T> lo, std::span<const T> hi,
                                                 Monomial far_charts) const;

  /// A product in double and a bound on its error, per component.
  struct BoundedProduct {
    DualQuaternion<double> value;
    DualQuaternion<double> error;
  };
  /// EvaluateCorners in double, each corner with a bound on its error: the exact
  /// product at that corner, with every constant anywhere within its radius, lies within
  /// `error` of `value` in each component. The bound is the same for the four components
  /// of each part (real, dual): a bound on the 2-norm of that part's error, carried
  /// through the products with bounds on the parts' norms (ARCHITECTURE.md, "Rounding").
  /// About a tenth of the interval evaluation's cost; the bounds are about as wide as
  /// intervals' radii (a component much smaller than its part's others gets a wider one).
  std::vector<BoundedProduct> EvaluateCornersBounded(std::span<const double> lo, std::span<const double> hi,
                                                     Monomial far_charts) const;
  /// The same at the point x: Evaluate in double, with the bound on its error.
  BoundedProduct EvaluateBounded(std::span<const double> x, Monomial far_charts) const;

  /// EvaluateWithGradient with bounds: `value` (if not null) as EvaluateBounded, and each
  /// derivative of `gradient` (one entry per variable of x, exact zero for those the loop
  /// does not contain) within its `error` of the exact derivative at x, with every
  /// constant anywhere within its radius. Prefix and suffix products, as there.
  void EvaluateGradientBounded(std::span<const double> x, Monomial far_charts, BoundedProduct* value,
                               std::vector<BoundedProduct>* gradient) const;
  /// Bounds over the box [lo, hi] (indexed as x in Evaluate) on each second derivative
  /// ∂²P/∂x_i∂x_j: entry i·n + j (n = lo.size()) holds bounds on the 2-norms of its real
  /// and dual parts anywhere in the box, every constant within its radius. The product is
  /// affine in each variable, so the entries with i = j, or with a variable the loop does
  /// not contain, are zero. From the norms of the factors alone (quaternion norms
  /// multiply): a few operations per pair of factors.
  std::vector<std::array<double, 2>> SecondDerivativeBounds(std::span<const double> lo, std::span<const double> hi,
                                                            Monomial far_charts) const;

  /// The product with the variables kept symbolic (near charts).
  DualQuaternion<MultiAffinePolynomial> Expand() const;
  /// The same product with every constant replaced by its absolute value, i.e. a
  /// coefficient-wise bound on the magnitudes summed in Expand(): the basis of the
  /// rounding-error bounds of EquationSystem. Each constant's component is raised by
  /// its radius / ExpansionRounding(), so that ExpansionRounding() times these
  /// magnitudes also bounds the error the constants' radii cause.
  DualQuaternion<MultiAffinePolynomial> ExpandMagnitudes() const;
  /// γ of Expand(): every computed coefficient lies within γ times its magnitude
  /// coefficient (ExpandMagnitudes) of the exact one, with 17 roundings per factor
  /// (sums of ≤ 16 products) and the constants' radii.
  double ExpansionRounding() const;

 private:
  std::vector<LoopFactor> factors_;
  Monomial variables_ = 0;
};

/// A constant (within `radius` of the exact one) as ExpandMagnitudes takes it, for a loop
/// of rounding bound `gamma` (ExpansionRounding): its absolute value, raised by
/// radius / γ so that γ times the magnitudes also bounds the error the radius causes.
DualQuaternion<double> ConstantMagnitude(const DualQuaternion<double>& constant, const DualQuaternion<double>& radius,
                                         double gamma);

/// True if every coefficient of `p` lies within `gamma` times the same coefficient of
/// `magnitudes` (e.g. LoopClosure::ExpansionRounding and ExpandMagnitudes), so that the
/// exact polynomial may be zero.
bool VanishesWithinRounding(const MultiAffinePolynomial& p, const MultiAffinePolynomial& magnitudes,
                            double gamma);

/// Components that form the closure equations of a loop, in DualQuaternion order.
inline constexpr int kPrimaryComponents[6] = {1, 2, 3, 5, 6, 7};
inline constexpr int kRedundantComponent = 4;  // ε: the seventh equation of §5.1

/// Rotation about z by a constant angle: cos(θ/2) + sin(θ/2) k.
DualQuaternion<double> ConstantRotationZ(double theta);
/// Rotation about x by a constant angle: cos(α/2) + sin(α/2) i.
DualQuaternion<double> ConstantRotationX(double alpha);
/// Translation by (x, y, z).
DualQuaternion<double> ConstantTranslation(double x, double y, double z);

extern template DualQuaternion<double> LoopClosure::Evaluate(std::span<const double>,
                                                             Monomial) const;
extern template std::vector<DualQuaternion<double>> LoopClosure::EvaluateCorners(
    std::span<const double>, std::span<const double>, Monomial) const;

}  // namespace constraint

#endif  // CONSTRAINT_SYSTEM_LOOP_CLOSURE_H_
