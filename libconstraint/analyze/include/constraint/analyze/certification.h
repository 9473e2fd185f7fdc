#ifndef CONSTRAINT_ANALYZE_CERTIFICATION_H_
#define CONSTRAINT_ANALYZE_CERTIFICATION_H_

#include <vector>

#include "constraint/system/box.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// The outcome of trying to prove that a root exists near a point.
struct Certificate {
  bool proven = false;
  Box box;  ///< When proven: a box (chart coordinates) that contains a root.
  /// Krawczyk's test proved it: the box holds exactly one root. Miranda's test, tried
  /// where Krawczyk's fails (near-singular roots), proves that one exists.
  bool unique = false;
};

/// Tries to prove that the primary equations have a root near x (chart coordinates,
/// angles in `far_charts` in the far chart), on boxes of growing radius around x, with
/// A ≈ J(x)⁻¹ as preconditioner. Per box, first Krawczyk's test: x − A F(x) +
/// (I − A J)(box − x) inside the box, with F(x) and J(x) the loop products and their
/// derivatives in double with bounds on their errors (LoopClosure::EvaluateGradientBounded)
/// and J widened by the second derivatives' bounds over the box
/// (LoopClosure::SecondDerivativeBounds). Where it fails, Miranda's test (§3.3.1) for
/// G = A F: G is multi-affine, so its extremes on each face are at the face's corners;
/// the corner values are the loop products in double with rigorous bounds on their error
/// (LoopClosure::EvaluateCornersBounded), and the sums of G carry a dot-product bound.
/// Every bound holds with each constant anywhere within its radius, so a success is a
/// proof for the system whose constants are the loop factors within their radii.
/// Only square systems (as many primary equations as variables) can be certified. With
/// couplings the square system counts them too, and the proof is KrawczykProves's.
Certificate CertifyRoot(const EquationSystem& system, Monomial far_charts,
                        const std::vector<double>& x);

}  // namespace constraint

#endif  // CONSTRAINT_ANALYZE_CERTIFICATION_H_
