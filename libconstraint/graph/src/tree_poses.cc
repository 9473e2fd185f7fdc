#include "constraint/graph/tree_poses.h"

#include <algorithm>

#include "constraint/model/rigid_transform.h"

namespace constraint {
namespace {

// X_a⁻¹X_b of a step's joint at joint-order values, inverted for a backward step.
Eigen::Matrix4d StepTransform(const Assembly& assembly, const std::vector<int>& first,
                              const JointStep& step, std::span<const double> values) {
  const Joint& joint = assembly.joints()[static_cast<size_t>(step.joint)];
  const size_t n = JointVariables(joint.type).size();
  const Eigen::Matrix4d t =
      JointTransform(joint, values.subspan(static_cast<size_t>(first[static_cast<size_t>(step.joint)]), n));
  return step.forward ? t : RigidInverse(t);
}

}  // namespace

std::vector<int> FirstJointVariables(const Assembly& assembly, int* total) {
  std::vector<int> first;
  first.reserve(assembly.joints().size());
  int at = 0;
  for (const Joint& j : assembly.joints()) {
    first.push_back(at);
    at += static_cast<int>(JointVariables(j.type).size());
  }
  if (total) *total = at;
  return first;
}

std::vector<Eigen::Matrix4d> TreePoses(const Assembly& assembly, const LoopSet& loops,
                                       std::span<const double> values,
                                       std::span<const Eigen::Matrix4d> placement) {
  const std::vector<int> first = FirstJointVariables(assembly, nullptr);
  std::vector<Eigen::Matrix4d> poses(loops.tree_order.size(), Eigen::Matrix4d::Identity());
  for (int b : loops.tree_order) {
    const JointStep& step = loops.tree_step[static_cast<size_t>(b)];
    if (step.joint >= 0) {
      poses[static_cast<size_t>(b)] =
          poses[static_cast<size_t>(loops.parent[static_cast<size_t>(b)])] * StepTransform(assembly, first, step, values);
    } else if (loops.floating[static_cast<size_t>(b)]) {
      poses[static_cast<size_t>(b)] = placement[static_cast<size_t>(loops.root[static_cast<size_t>(b)])];
    }
  }
  return poses;
}

double LoopResidual(const Assembly& assembly, const LoopSet& loops, std::span<const int> which,
                    std::span<const double> values) {
  const std::vector<int> first = FirstJointVariables(assembly, nullptr);
  double residual = 0.0;
  for (int l : which) {
    Eigen::Matrix4d product = Eigen::Matrix4d::Identity();
    for (const JointStep& s : loops.loops[static_cast<size_t>(l)].steps) {
      product = product * StepTransform(assembly, first, s, values);
    }
    residual = std::max(residual, (product - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff());
  }
  return residual;
}

}  // namespace constraint
