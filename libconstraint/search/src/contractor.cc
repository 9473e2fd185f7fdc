#include "constraint/search/contractor.h"

#include <stdexcept>
#include <string>

namespace constraint {

PruneOutcome Contractor::Contract(BoxView box, Monomial changed) const {
  for (int i = 0; i < box.num_variables(); ++i) {
    if (!(box.lo()[i] <= box.hi()[i])) {
      throw std::invalid_argument("Contractor::Contract: box with lo > hi (or NaN) on axis " +
                                  std::to_string(i));
    }
  }
  if ((changed & variables()) == 0) return PruneOutcome::kReduced;
  return DoContract(box, changed);
}

}  // namespace constraint
