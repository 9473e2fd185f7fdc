#ifndef CONSTRAINT_PIPELINE_SOLVE_BY_PARTS_H_
#define CONSTRAINT_PIPELINE_SOLVE_BY_PARTS_H_

#include "constraint/pipeline/problem.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "constraint/pipeline/solve_report.h"
#include "constraint/status.h"

namespace constraint {

/// The CAD question for an assembly (README, "The CAD path"): every mode at the
/// placement, part by part. The assembly is split into independent parts
/// (SplitIntoParts); a joint on no loop keeps the value the placement shows (or its
/// driven value) with no search. For each loop part, the placement's joint values are
/// projected onto its closure (Newton, minimum-norm steps); where the part still moves,
/// the variables a column-pivoted QR of the Jacobian there leaves undetermined are held
/// at their projected values, and every mode of what is left is found and certified by
/// the search. No product of the parts' modes is formed: `solutions[0]` is each part at
/// its nearest mode, and the dimension is the sum over the parts.
///
/// Bodies of a part with no fixed body (floating) keep the placement of their part's
/// root. Without a placement every body is taken at identity.
/// @pre problem.is_assembly().
StatusOr<SolveReport> SolveAssemblyByParts(const Problem& problem, const SolverOptions& options,
                                           const SolveStrategy& strategy = {});

}  // namespace constraint

#endif  // CONSTRAINT_PIPELINE_SOLVE_BY_PARTS_H_
