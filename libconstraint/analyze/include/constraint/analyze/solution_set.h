#ifndef CONSTRAINT_ANALYZE_SOLUTION_SET_H_
#define CONSTRAINT_ANALYZE_SOLUTION_SET_H_

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "constraint/search/branch_and_prune.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// A box in joint space: angles in radians (an angle interval may run past π, and is
/// then read modulo 2π), lengths in length units.
struct JointBox {
  std::vector<double> lo;
  std::vector<double> hi;
  bool verified = false;   ///< Thesis sense: Miranda's test or Newton converging inside.
  bool certified = false;  ///< Proven: Miranda's test with rounding accounted for.
  int component = -1;      ///< Index into SolutionSet::components.
};

/// A connected part of the solution set: boxes that touch, across charts and around
/// ±π (thesis §3.2.2's clustering effect shows as many boxes per isolated solution).
struct Component {
  /// n − rank of the Jacobian where Newton converged in the component (median); -1
  /// when Newton converged in none of its boxes.
  int dimension = -1;
  int boxes = 0;
  int verified = 0;   ///< Thesis sense (Miranda or Newton inside the box).
  int certified = 0;  ///< Miranda's test proven on the box.
  JointBox bounds;    ///< The bounding box of its boxes (angles may run past π).
};

/// One isolated solution: Newton's refinement of a cluster of solution boxes.
struct Solution {
  std::vector<double> values;  ///< Joint values: angles in (-π, π], lengths.
  bool certified = false;      ///< A root is proven to exist in `certified_box`.
  JointBox certified_box;      ///< Meaningful only when certified.
  double residual = 0.0;       ///< Closure residual of `values` from the caller's check.
  double equation_residual = 0.0;  ///< max |f_j| at the refined point.
  int boxes = 0;               ///< Solution boxes whose refinement gave this solution.
};

/// The solution set of a search, as a kinematician reads it.
struct SolutionSet {
  /// Estimated dimension: n − rank of the Jacobian at the refined points (median over
  /// all of them); -1 if the set is empty.
  int dimension = -1;
  /// Isolated solutions, sorted: the refined points of every component of dimension 0,
  /// also beside a motion set (each component is judged by its own dimension).
  std::vector<Solution> solutions;
  std::vector<JointBox> boxes;      ///< Every solution box, in joint space.
  std::vector<Component> components;
  int clusters = 0;                 ///< components.size().
  /// Clusters in which Newton found no root: boxes that may hold a root too
  /// ill-conditioned to refine, or none (the method is conservative).
  int unresolved_clusters = 0;
  int certified() const;
};

struct AnalysisOptions {
  /// Closure residual of joint values, computed independently of the equations
  /// (e.g. ClosureResidual on 4×4 matrices). Optional; with threads > 1 it is called
  /// from several threads at once.
  std::function<double(std::span<const double>)> closure_residual;
  /// Two refined solutions closer than this (per joint, angles modulo 2π) are one.
  double duplicate_tolerance = 1e-7;
  /// Worker threads for the clustering and the certificates (oneTBB), as the search's.
  int threads = 1;
};

/// Joint values (radians in (−π, π], file length units) of search coordinates x: an
/// angle's chart coordinate, a length's coordinate in units of Variable::scale.
std::vector<double> JointValues(const EquationSystem& system, Monomial far_charts,
                                std::span<const double> x);
/// The inverse of JointValues: the search coordinates of joint values, each angle in
/// the chart that holds it within [-1, 1] (the far chart's bit set in `far_charts`).
std::vector<double> SearchCoordinates(const EquationSystem& system,
                                      std::span<const double> values, Monomial* far_charts);
/// A box of search coordinates in joint space (angles unwrapped within the box).
JointBox ToJointBox(const EquationSystem& system, const Box& box);

/// Clusters the solution boxes, refines each cluster by Newton, merges the same
/// solution found in two charts, certifies each solution (CertifyRoot) and
/// estimates the dimension.
SolutionSet AnalyzeSolutions(const EquationSystem& system, const SearchResult& search,
                             const AnalysisOptions& options = {});

}  // namespace constraint

#endif  // CONSTRAINT_ANALYZE_SOLUTION_SET_H_
