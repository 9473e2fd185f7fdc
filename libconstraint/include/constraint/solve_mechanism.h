#ifndef CONSTRAINT_SOLVE_MECHANISM_H_
#define CONSTRAINT_SOLVE_MECHANISM_H_

#include "constraint/io/mechanism_file.h"
#include "constraint/io/result_file.h"
#include "constraint/status.h"

namespace constraint {

/// Which pruners a solve uses. Borrowed, not owned; null means the default.
struct SolveStrategy {
  const Pruner* pruner = nullptr;  ///< The search's pruner (trapezoid when null).
  /// Optional second pass over the solution boxes only (thesis §4.2.2: the LP method
  /// after the trapezoid method removes most of the clustering at a fraction of the
  /// cost of an LP-only search).
  const Pruner* filter = nullptr;
};

/// The whole pipeline for a mechanism: formulate its closure equations, search under
/// `options` (and filter) as `strategy` says, then cluster, refine and certify.
/// Returns an error (not an exception) for a mechanism that cannot be formulated.
StatusOr<SolveReport> SolveMechanism(const MechanismFile& mechanism, const SolverOptions& options,
                                     const SolveStrategy& strategy = {});

/// The same for an assembly built in code (AssemblyBuilder): the report's `assembly`
/// holds every configuration's joint values and body poses, and the mobility.
StatusOr<SolveReport> SolveAssembly(const Assembly& assembly, const SolverOptions& options,
                                    const AssemblyFormulationOptions& formulation = {},
                                    const SolveStrategy& strategy = {});

}  // namespace constraint

#endif  // CONSTRAINT_SOLVE_MECHANISM_H_
