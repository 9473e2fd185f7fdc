#ifndef CONSTRAINT_ANALYZE_BOX_CLUSTERS_H_
#define CONSTRAINT_ANALYZE_BOX_CLUSTERS_H_

#include <vector>

#include "constraint/system/box.h"

namespace constraint {

/// The connected components of the "touches or overlaps" relation among `boxes`
/// (sides enlarged by `tolerance`), as lists of indices in increasing order. Boxes
/// in different charts never touch (their coordinates are not comparable). Uses
/// CGAL's box intersection (O(b log^d b + k) for b boxes and k touching pairs) up to
/// 16 variables, a sweep beyond. With `threads` > 1 the charts' boxes are joined in
/// parallel (on oneTBB; boxes of different charts never meet, so the result is the same).
std::vector<std::vector<int>> TouchingClusters(const std::vector<Box>& boxes, double tolerance,
                                               int threads = 1);

/// The same for boxes of a search in chart coordinates, joined also across charts:
/// for an angle in `angles`, the face t = ±1 of one chart is the face t = ∓1 of the
/// other (θ = ±π/2), so a curve that leaves a chart stays one cluster. (Within the far
/// chart θ = π is interior, so no wrap-around is needed.)
std::vector<std::vector<int>> TouchingClustersAcrossCharts(const std::vector<Box>& boxes,
                                                           Monomial angles, double tolerance,
                                                           int threads = 1);

}  // namespace constraint

#endif  // CONSTRAINT_ANALYZE_BOX_CLUSTERS_H_
