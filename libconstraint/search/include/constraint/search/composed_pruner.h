#ifndef CONSTRAINT_SEARCH_COMPOSED_PRUNER_H_
#define CONSTRAINT_SEARCH_COMPOSED_PRUNER_H_

#include <memory>
#include <string>
#include <vector>

#include "constraint/search/contractor.h"
#include "constraint/search/pruner.h"

namespace constraint {

/// A pruner followed by contractors, repeated to a fixpoint (docs/ARCHITECTURE.md,
/// "Where to add things"): each pass runs the pruner, then each contractor whose
/// variables changed since it last ran, by the pruner or another contractor (told which
/// did; its own narrowing does not call it again), and stops when the contractors narrow
/// nothing or after `max_rounds` passes. Owns its parts; const and thread-safe when they are.
/// Keeps every root its parts keep, so a root of all their constraints.
class ComposedPruner final : public Pruner {
 public:
  /// @throws std::invalid_argument if `base` or a contractor is null, or max_rounds < 1.
  ComposedPruner(std::unique_ptr<Pruner> base, std::vector<std::unique_ptr<Contractor>> contractors,
                 int max_rounds = 4);
  std::string name() const override;
  const Pruner& base() const { return *base_; }
  const std::vector<std::unique_ptr<Contractor>>& contractors() const { return contractors_; }

 private:
  PruneOutcome DoPrune(BoxView box) const override;

  std::unique_ptr<Pruner> base_;
  std::vector<std::unique_ptr<Contractor>> contractors_;
  int max_rounds_;
};

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_COMPOSED_PRUNER_H_
