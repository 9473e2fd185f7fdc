#ifndef CONSTRAINT_FORMULATE_CYCLIC_PERMUTATION_H_
#define CONSTRAINT_FORMULATE_CYCLIC_PERMUTATION_H_

#include <string_view>
#include <optional>
#include <vector>

#include "constraint/system/loop_closure.h"

namespace constraint {

/// Which cyclic permutations of a loop product t₁…tₙ = c to add as redundant loops
/// (thesis §5.2). Each is the same condition with a different system of equations.
enum class CyclicPermutations {
  kNone,
  kVariables,  ///< Start the product at each variable factor: the order of variables changes.
  kAll,        ///< Start at every factor, constants too (these only change a preconditioner).
};

std::string_view CyclicPermutationsName(CyclicPermutations mode);  ///< "none", "variables", "all"
std::optional<CyclicPermutations> ParseCyclicPermutations(std::string_view name);

/// The permutations of `loop` that `mode` asks for, without the loop itself.
std::vector<LoopClosure> CyclicPermutationsOf(const LoopClosure& loop, CyclicPermutations mode);

}  // namespace constraint

#endif  // CONSTRAINT_FORMULATE_CYCLIC_PERMUTATION_H_
