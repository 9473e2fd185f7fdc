#ifndef CONSTRAINT_FORMULATE_VARIABLE_H_
#define CONSTRAINT_FORMULATE_VARIABLE_H_

#include <string>

#include "constraint/model/range.h"

namespace constraint {

/// Whether a joint variable is an angle θ (searched as t = tan(θ/2) in two charts) or
/// a length d (searched as itself).
enum class VariableKind { kAngle, kLength };

/// A joint variable of an equation system, with the range the search covers
/// (radians for angles, a sub-range of one turn; length units for lengths).
struct Variable {
  std::string name;
  VariableKind kind = VariableKind::kAngle;
  Range range;
};

}  // namespace constraint

#endif  // CONSTRAINT_FORMULATE_VARIABLE_H_
