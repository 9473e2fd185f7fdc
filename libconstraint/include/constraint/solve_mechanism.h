#ifndef CONSTRAINT_SOLVE_MECHANISM_H_
#define CONSTRAINT_SOLVE_MECHANISM_H_

#include "constraint/io/mechanism_file.h"
#include "constraint/io/result_file.h"
#include "constraint/status.h"

namespace constraint {

/// The whole pipeline for a mechanism: formulate its closure equations, search with
/// the trapezoid method under `options`, then cluster, refine and certify. Returns an
/// error (not an exception) for a mechanism that cannot be formulated.
StatusOr<SolveReport> SolveMechanism(const MechanismFile& mechanism, const SolverOptions& options);

}  // namespace constraint

#endif  // CONSTRAINT_SOLVE_MECHANISM_H_
