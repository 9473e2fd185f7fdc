#ifndef CONSTRAINT_SYSTEM_VARIABLE_H_
#define CONSTRAINT_SYSTEM_VARIABLE_H_

#include <string>

#include "constraint/algebra/range.h"
#include "constraint/algebra/variable_kind.h"

namespace constraint {

/// A joint variable of an equation system, with the range the search covers
/// (radians for angles, a sub-range of one turn; length units for lengths).
struct Variable {
  std::string name;
  VariableKind kind = VariableKind::kAngle;
  Range range;
  /// For a length: the unit of its search coordinate, joint value = scale × coordinate
  /// (the system's LengthUnit, a power of two so that the conversion is exact;
  /// see BuildClosureSystem). Angles are searched in their charts instead.
  double scale = 1.0;
};

}  // namespace constraint

#endif  // CONSTRAINT_SYSTEM_VARIABLE_H_
