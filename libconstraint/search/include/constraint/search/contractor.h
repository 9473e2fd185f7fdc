#ifndef CONSTRAINT_SEARCH_CONTRACTOR_H_
#define CONSTRAINT_SEARCH_CONTRACTOR_H_

#include <string>

#include "constraint/search/corner_tables.h"
#include "constraint/search/pruner.h"

namespace constraint {

/// A narrowing of a box's bounds by one constraint (the Ctc of Ibex), told which variables
/// changed since it last saw the box so that it can skip the work when none of its own
/// did. Composed with a Pruner by ComposedPruner. Stateless and const, so one contractor
/// may serve several threads. It changes only the bounds, never the corner tables (the
/// pruners bring those to the bounds themselves).
///
/// Contract: Contract never removes a point of the box that satisfies its constraint,
/// rounding errors included; the new bounds lie within the old ones.
class Contractor {
 public:
  virtual ~Contractor() = default;
  /// Narrows `box`; `changed` is the mask of variables narrowed since this contractor
  /// last saw the box (every variable when unknown). Does nothing when `changed` misses
  /// variables(). @pre lo ≤ hi on every axis.
  PruneOutcome Contract(BoxView box, Monomial changed) const;
  /// The variables it reads and narrows.
  virtual Monomial variables() const = 0;
  virtual std::string name() const = 0;

 private:
  virtual PruneOutcome DoContract(BoxView box, Monomial changed) const = 0;
};

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_CONTRACTOR_H_
