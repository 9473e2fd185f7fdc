#ifndef CONSTRAINT_LP_LP_PRUNER_H_
#define CONSTRAINT_LP_LP_PRUNER_H_

#include <string>

#include "constraint/search/pruner_registry.h"
#include "constraint/search/pruner.h"

namespace constraint {

/// The thesis's box reduction by linear programming (§3.2.1, Eqs. 3.21–3.22), on
/// CoinOR Clp. One pass: every corner table is brought to the box, one linear program
/// joins the convex-hull relaxations of all equations (per equation j, convex weights
/// λ_{j,c} of its 2^{n_j} corners reproduce the variables, and Σ_c λ_{j,c} f_{j,c}
/// lies in the rounding-error band [−e_j, e_j]), and each variable is minimised and
/// maximised over it (2n warm-started solves). An infeasible program empties the box.
///
/// Contract (Pruner): never removes a root. Every new bound is a rigorous bound on
/// the program's optimum computed from Clp's dual solution (so Clp's tolerances cost
/// only tightness, not soundness), widened by kRelativeMargin; emptiness is declared
/// only from a Farkas certificate checked with rounding accounted for.
///
/// Stateless; copyable; one instance may serve several threads (each call owns its
/// Clp model). In a build without Clp (LpPrunerAvailable() false) Prune throws
/// std::logic_error.
class LpPruner final : public Pruner {
 public:
  /// Every new bound b is moved outward by kRelativeMargin · (1 + |b| + box width),
  /// never beyond the old bound: a defence in depth above the rigorous dual bound,
  /// at Clp's default primal/dual feasibility tolerance (1e-7).
  static constexpr double kRelativeMargin = 1e-7;

  std::string name() const override { return "lp"; }

 private:
  PruneOutcome DoPrune(BoxView box) const override;
};

/// True if this build has the Clp backend.
bool LpPrunerAvailable();

/// Registers "lp": available with Clp, otherwise unavailable with the reason.
void RegisterLpPruner(PrunerRegistry* registry);

}  // namespace constraint

#endif  // CONSTRAINT_LP_LP_PRUNER_H_
