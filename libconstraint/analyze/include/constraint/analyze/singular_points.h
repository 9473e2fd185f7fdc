#ifndef CONSTRAINT_ANALYZE_SINGULAR_POINTS_H_
#define CONSTRAINT_ANALYZE_SINGULAR_POINTS_H_

#include <vector>

#include "constraint/analyze/solution_set.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// A point of a motion set where the Jacobian's rank drops below its generic value
/// n − dimension: a node where branches cross, or a transition between components
/// (thesis §4.4, Table 4.26).
struct SingularPoint {
  std::vector<double> values;  ///< Joint values (angles in (-π, π]).
  double residual = 0.0;       ///< max |f_j| at the point (chart coordinates).
  /// σ_r / σ_1 of the Jacobian, r = n − dimension: 0 at an exact rank drop.
  double singular_value_ratio = 0.0;
  int rank = 0;                ///< Numerical rank of the Jacobian there.
};

/// Locates and refines the singular points of a solution set of dimension ≥ 1.
/// Candidates are the solution boxes whose centre has the smallest σ_r/σ_1 (one per
/// neighbourhood); each is refined by Gauss–Newton on F(x) = 0, J(x) V = 0, VᵀV = I
/// with V spanning dimension + 1 null directions, and kept when the rank drop is
/// numerically exact. Returns the distinct points found, sorted. With `threads` > 1 the
/// centres are ranked in parallel (oneTBB; the same result).
std::vector<SingularPoint> FindSingularPoints(const EquationSystem& system,
                                              const SearchResult& search, int dimension,
                                              int threads = 1);

}  // namespace constraint

#endif  // CONSTRAINT_ANALYZE_SINGULAR_POINTS_H_
