#ifndef CONSTRAINT_ANALYZE_BOX_CLUSTERS_H_
#define CONSTRAINT_ANALYZE_BOX_CLUSTERS_H_

#include <vector>

#include "constraint/solve/box.h"

namespace constraint {

/// The connected components of the "touches or overlaps" relation among `boxes`
/// (sides enlarged by `tolerance`), as lists of indices in increasing order. Boxes
/// in different charts never touch (their coordinates are not comparable). Uses
/// CGAL's box intersection (O(b log^d b + k) for b boxes and k touching pairs) up to
/// 16 variables, a sweep beyond.
std::vector<std::vector<int>> TouchingClusters(const std::vector<Box>& boxes, double tolerance);

/// The same for boxes in joint space whose coordinates in `periodic` are angles
/// (period 2π, boxes within (-π, π] or straddling π): a box that reaches π also
/// touches the boxes that reach -π, so a closed curve through ±π is one cluster.
std::vector<std::vector<int>> TouchingClustersOnCircle(const std::vector<Box>& boxes,
                                                       Monomial periodic, double tolerance);

}  // namespace constraint

#endif  // CONSTRAINT_ANALYZE_BOX_CLUSTERS_H_
