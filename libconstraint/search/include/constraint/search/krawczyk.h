#ifndef CONSTRAINT_SEARCH_KRAWCZYK_H_
#define CONSTRAINT_SEARCH_KRAWCZYK_H_

#include "constraint/system/box.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// The Krawczyk test on the square system of the primary equations and the couplings
/// (docs/ARCHITECTURE.md, "Couplings"): true only if `box` (chart coordinates, with its
/// charts) provably holds exactly one root of them. K(X) = x̃ − A F(x̃) + (I − A J(X))(X − x̃)
/// with x̃ the centre, J(X) an interval enclosure of the Jacobian over X and A ≈ mid J(X)⁻¹;
/// K(X) inside the interior of X proves it. Each loop equation is affine in each variable,
/// so its partial derivative over X is the hull of its difference quotients between
/// opposite corners, enclosed by the loop products in interval arithmetic (each constant
/// within its radius); a coupling's g = θ_b − ratio·θ_a − offset has dθ/dt = 2/(1+t²).
/// False (nothing claimed) when the system is not square, an equation is a combination
/// left by elimination, a side has zero width, or a driving angle's turn splits the box.
bool KrawczykProves(const EquationSystem& system, const Box& box);

/// Krawczyk's operator in midpoint-radius form, with every rounding of double accounted
/// for (docs/ARCHITECTURE.md, "Rounding"). Given m equations F in n variables at x̃:
/// `f` (m values, each within `f_err` of the exact one), `jac` and `jac_rad` (m × n, row
/// major: every derivative over the box X within jac_rad of jac), any Y (n × m, column
/// major, as Eigen stores it) and `radius` (n: |x − x̃| ≤ radius over X). Then row i of
/// K(X) = x̃ − Y F(x̃) + (I − Y J(X))(X − x̃) lies within reach[i] of x̃_i − shift[i], with
/// shift = Y f in double. Both KrawczykContractor and the certificate (CertifyRoot) take
/// their steps from it.
void KrawczykRows(int m, int n, const double* y, const double* f, const double* f_err, const double* jac,
                  const double* jac_rad, const double* radius, double* shift, double* reach);

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_KRAWCZYK_H_
