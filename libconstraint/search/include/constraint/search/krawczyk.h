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

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_KRAWCZYK_H_
