#include "constraint/graph/assembly_parts.h"

#include <algorithm>
#include <numeric>

namespace constraint {
namespace {

// Whether a joint has a variable that is not driven: the only kind two loops can share.
bool HasUnknown(const Joint& joint) {
  const size_t count = JointVariables(joint.type).size();
  for (size_t v = 0; v < count; ++v) {
    if (!joint.setting(v).value) return true;
  }
  return false;
}

}  // namespace

AssemblyParts SplitIntoParts(const Assembly& assembly, const LoopSet& loops) {
  const int num_joints = static_cast<int>(assembly.joints().size());
  const int n = loops.independent;
  // Union-find over the independent loops, joined through the joints they share.
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int l) {
    while (parent[l] != l) l = parent[l] = parent[parent[l]];
    return l;
  };
  std::vector<int> loop_of_joint(static_cast<size_t>(num_joints), -1);
  for (int l = 0; l < n; ++l) {
    for (const JointStep& s : loops.loops[l].steps) {
      if (!HasUnknown(assembly.joints()[s.joint])) continue;
      int& owner = loop_of_joint[s.joint];
      if (owner < 0) {
        owner = l;
      } else {
        parent[root(l)] = root(owner);
      }
    }
  }
  AssemblyParts result;
  result.part_of_joint.assign(static_cast<size_t>(num_joints), -1);
  std::vector<int> part_of_root(static_cast<size_t>(n), -1);
  for (int l = 0; l < n; ++l) {
    int& part = part_of_root[root(l)];
    if (part < 0) {
      part = static_cast<int>(result.parts.size());
      result.parts.push_back({{}, true});
    }
    for (const JointStep& s : loops.loops[l].steps) {
      // A constant joint may close loops of two parts: each part holds it, and it counts
      // as the first one's.
      result.parts[part].joints.push_back(s.joint);
      if (result.part_of_joint[s.joint] < 0) result.part_of_joint[s.joint] = part;
    }
  }
  for (AssemblyParts::Part& p : result.parts) {
    std::sort(p.joints.begin(), p.joints.end());
    p.joints.erase(std::unique(p.joints.begin(), p.joints.end()), p.joints.end());
  }
  for (int j = 0; j < num_joints; ++j) {
    if (loops.in_loop[j] || !HasUnknown(assembly.joints()[j])) continue;
    result.part_of_joint[j] = static_cast<int>(result.parts.size());
    result.parts.push_back({{j}, false});
  }
  return result;
}

}  // namespace constraint
