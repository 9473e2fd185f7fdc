// The LP pruner in a build without CoinOR Clp: registered as unavailable, with the reason.
#include <stdexcept>

#include "constraint/lp/lp_pruner.h"

namespace constraint {
namespace {

constexpr const char* kUnavailableReason =
    "built without CoinOR Clp (CONSTRAINT_WITH_CLP=OFF or Clp not found)";

}  // namespace

PruneOutcome LpPruner::DoPrune(BoxView) const {
  throw std::logic_error(std::string("LpPruner: ") + kUnavailableReason);
}

bool LpPrunerAvailable() { return false; }

void RegisterLpPruner(PrunerRegistry* registry) {
  registry->Register("lp", nullptr, /*available=*/false, kUnavailableReason);
}

}  // namespace constraint
