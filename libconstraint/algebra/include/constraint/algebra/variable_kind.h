#ifndef CONSTRAINT_ALGEBRA_VARIABLE_KIND_H_
#define CONSTRAINT_ALGEBRA_VARIABLE_KIND_H_

namespace constraint {

/// Whether a joint variable is an angle θ (searched as t = tan(θ/2) in two charts) or
/// a length d (searched as itself).
enum class VariableKind { kAngle, kLength };

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_VARIABLE_KIND_H_
