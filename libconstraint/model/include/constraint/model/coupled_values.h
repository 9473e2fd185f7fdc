#ifndef CONSTRAINT_MODEL_COUPLED_VALUES_H_
#define CONSTRAINT_MODEL_COUPLED_VALUES_H_

#include <optional>
#include <vector>

#include "constraint/model/assembly.h"

namespace constraint {

/// The joint values of `assembly` (joint order) where its couplings hold by substitution.
struct CoupledValues {
  std::vector<double> values;
  std::vector<bool> follows;  ///< Per variable: set by a coupling (else driven or held).
};

/// The values of joints on no loop that couplings join, found with no search (README,
/// "Couplings"): driven variables at their values; a coupled q_b that is not driven
/// follows q_a (an angle moved by whole turns into its range, as
/// SubstituteDrivenCouplings does); a q_a that is not driven follows a driven q_b, as the
/// solution nearest its value in `near` within q_a's turn (an angle q_b has one per
/// 2π/|ratio| of q_a); every other variable held at `near`. Chains of couplings are
/// followed. Couplings without an offset take 0 (resolve them first:
/// WithCouplingOffsets). @returns none when a followed value leaves its range, or two
/// driven sides disagree.
std::optional<CoupledValues> FollowCouplings(const Assembly& assembly, const std::vector<double>& near);

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_COUPLED_VALUES_H_
