#ifndef CONSTRAINT_SEARCH_TRAPEZOID_PRUNER_H_
#define CONSTRAINT_SEARCH_TRAPEZOID_PRUNER_H_

#include "constraint/search/corner_tables.h"
#include "constraint/search/pruner.h"

namespace constraint {

/// Narrows [*lo, *hi] to the x where the trapezoid of `faces` (lower edge from
/// (lo, lo_min) to (hi, hi_min), upper edge from (lo, lo_max) to (hi, hi_max)) meets
/// the band |f| ≤ error (thesis §3.2.2). New bounds are rounded outward and never
/// leave the old interval. Returns false if nothing is left.
bool ClipTrapezoid(const FaceBounds& faces, double error, double* lo, double* hi);

/// The trapezoid method's box reduction (Algorithm 3.2, lines 5–10): per equation,
/// bring its corner table to the current box, then clip each of its variables by the
/// projection of the corner values onto the x_i–f plane.
class TrapezoidPruner final : public Pruner {
 public:
  std::string name() const override { return "trapezoid"; }

 private:
  PruneOutcome DoPrune(BoxView box) const override;
};

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_TRAPEZOID_PRUNER_H_
