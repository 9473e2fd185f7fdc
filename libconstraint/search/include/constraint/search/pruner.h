#ifndef CONSTRAINT_SEARCH_PRUNER_H_
#define CONSTRAINT_SEARCH_PRUNER_H_

#include <string>

#include "constraint/search/corner_tables.h"

namespace constraint {

enum class PruneOutcome {
  kEmpty,    ///< The box contains no root.
  kReduced,  ///< The box was shrunk (possibly not at all); every root in it remains.
};

/// A box-reduction step of branch and prune (the contractor of Ibex). Implementations
/// are stateless and const, so one pruner may serve several threads.
///
/// Contract: Prune never removes a root of the system's equations from the box,
/// rounding errors included (it may leave boxes without roots).
class Pruner {
 public:
  virtual ~Pruner() = default;
  /// One reduction pass over `box`. @pre lo ≤ hi on every axis.
  PruneOutcome Prune(BoxView box) const;
  virtual std::string name() const = 0;

 private:
  virtual PruneOutcome DoPrune(BoxView box) const = 0;
};

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_PRUNER_H_
