#ifndef CONSTRAINT_GRAPH_TREE_POSES_H_
#define CONSTRAINT_GRAPH_TREE_POSES_H_

#include <span>
#include <vector>

#include <Eigen/Core>

#include "constraint/graph/loop_set.h"
#include "constraint/model/assembly.h"

namespace constraint {

/// Where each joint's variables start in a joint-order vector of values (all variables
/// of joint 0, then joint 1, …); `total` receives their number.
std::vector<int> FirstJointVariables(const Assembly& assembly, int* total);

/// Every body's pose at joint-order values `values`: the product of the joint
/// transforms along its tree path (LoopSet::paths) with plain 4×4 matrices, from the
/// ground (identity) or, for a part with no fixed body, from `placement`'s pose of the
/// part's root, so that a floating part stays where the host put it.
/// @pre placement.size() == assembly.bodies().size().
std::vector<Eigen::Matrix4d> TreePoses(const Assembly& assembly, const LoopSet& loops,
                                       std::span<const double> values,
                                       std::span<const Eigen::Matrix4d> placement);

/// Largest entry of Π(step transforms) − I over loops `which` of `loops`.
double LoopResidual(const Assembly& assembly, const LoopSet& loops, std::span<const int> which,
                    std::span<const double> values);

}  // namespace constraint

#endif  // CONSTRAINT_GRAPH_TREE_POSES_H_
