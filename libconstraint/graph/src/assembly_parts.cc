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

// Merges the parts that couplings join, loop parts first, in order of their first part.
AssemblyParts JoinCoupledParts(const Assembly& assembly, AssemblyParts split) {
  const int count = static_cast<int>(split.parts.size());
  std::vector<int> parent(static_cast<size_t>(count));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int p) {
    while (parent[p] != p) p = parent[p] = parent[parent[p]];
    return p;
  };
  const int num_couplings = static_cast<int>(assembly.couplings().size());
  for (int c = 0; c < num_couplings; ++c) {
    const int a = split.part_of_joint[assembly.CouplingJointA(c)];
    const int b = split.part_of_joint[assembly.CouplingJointB(c)];
    if (a >= 0 && b >= 0) {
      const int ra = root(a), rb = root(b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  std::vector<AssemblyParts::Part> merged(static_cast<size_t>(count));
  for (int p = 0; p < count; ++p) {
    AssemblyParts::Part& into = merged[root(p)];
    const AssemblyParts::Part& from = split.parts[p];
    into.joints.insert(into.joints.end(), from.joints.begin(), from.joints.end());
    into.on_loops = into.on_loops || from.on_loops;
  }
  for (int c = 0; c < num_couplings; ++c) {
    int p = split.part_of_joint[assembly.CouplingJointA(c)];
    if (p < 0) p = split.part_of_joint[assembly.CouplingJointB(c)];
    if (p < 0) continue;
    // A joint of no part (all driven) comes along: its values are the coupling's constant.
    merged[root(p)].couplings.push_back(c);
    merged[root(p)].joints.push_back(assembly.CouplingJointA(c));
    merged[root(p)].joints.push_back(assembly.CouplingJointB(c));
  }
  AssemblyParts result;
  result.part_of_joint.assign(split.part_of_joint.size(), -1);
  std::vector<int> new_index(static_cast<size_t>(count), -1);
  for (bool loops_first : {true, false}) {
    for (int p = 0; p < count; ++p) {
      if (root(p) != p || merged[p].on_loops != loops_first) continue;
      AssemblyParts::Part part = std::move(merged[p]);
      std::sort(part.joints.begin(), part.joints.end());
      part.joints.erase(std::unique(part.joints.begin(), part.joints.end()), part.joints.end());
      new_index[p] = static_cast<int>(result.parts.size());
      result.parts.push_back(std::move(part));
    }
  }
  for (size_t j = 0; j < split.part_of_joint.size(); ++j) {
    const int p = split.part_of_joint[j];
    if (p >= 0) result.part_of_joint[j] = new_index[root(p)];
  }
  return result;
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
      result.parts.push_back({{}, true, {}});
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
    result.parts.push_back({{j}, false, {}});
  }
  if (assembly.couplings().empty()) return result;
  return JoinCoupledParts(assembly, std::move(result));
}

}  // namespace constraint
