#include "constraint/analyze/assembly_report.h"

#include <fmt/format.h>

namespace constraint {

AssemblyReport MakeAssemblyReport(const AssemblyFormulation& formulation, const SolutionSet& set,
                                  bool complete) {
  AssemblyReport r;
  const Assembly& assembly = formulation.assembly();
  const LoopSet& loops = formulation.loops();
  for (size_t b = 0; b < assembly.bodies().size(); ++b) {
    r.bodies.push_back(assembly.bodies()[b].name);
    r.pose_reference.push_back(assembly.bodies()[loops.root[b]].name);
    r.floating.push_back(loops.floating[b]);
  }
  r.joint_variables = formulation.joint_variables();
  for (const Loop& loop : loops.loops) {
    std::vector<std::string> names;
    for (const JointStep& s : loop.steps) {
      names.push_back((s.forward ? "" : "~") + assembly.joints()[s.joint].name);
    }
    r.loops.push_back(std::move(names));
  }
  r.independent_loops = loops.independent;
  r.mobility = AssessMobility(formulation, set.dimension, complete);
  for (const Solution& s : set.solutions) {
    r.configurations.push_back({formulation.JointValues(s.values), formulation.BodyPoses(s.values)});
  }

  // Say what the solver cannot decide for the user.
  std::vector<int> joined(assembly.bodies().size(), 0);
  for (size_t j = 0; j < assembly.joints().size(); ++j) {
    ++joined[assembly.BodyA(static_cast<int>(j))];
    ++joined[assembly.BodyB(static_cast<int>(j))];
  }
  bool any_fixed = false;
  for (const Body& b : assembly.bodies()) any_fixed |= b.fixed;
  if (!any_fixed) {
    r.warnings.push_back(fmt::format("no body is fixed: the assembly floats freely; poses are "
                                     "relative to body '{}'",
                                     r.pose_reference.front()));
  }
  for (size_t b = 0; b < r.bodies.size(); ++b) {
    if (joined[b] == 0 && !assembly.bodies()[b].fixed) {
      r.warnings.push_back(fmt::format("body '{}' is joined to nothing: its pose is free "
                                       "(reported as the identity)",
                                       r.bodies[b]));
    } else if (any_fixed && r.floating[b] && loops.root[b] == static_cast<int>(b) && joined[b] > 0) {
      r.warnings.push_back(fmt::format("bodies connected to '{}' are not connected to the "
                                       "ground: they float freely; their poses are relative "
                                       "to '{}'",
                                       r.bodies[b], r.bodies[b]));
    }
  }
  std::vector<std::string> free;
  for (const JointVariableInfo& v : r.joint_variables) {
    if (v.role == VariableRole::kFree) free.push_back(v.name);
  }
  if (!free.empty()) {
    r.warnings.push_back(fmt::format(
        "{} on no closed loop: {} free degree{} of freedom, not searched; poses are given at "
        "{} = 0 (or the nearest end of its range)",
        fmt::join(free, ", "), free.size(), free.size() == 1 ? "" : "s",
        free.size() == 1 ? "that value" : "each value"));
  }
  return r;
}

}  // namespace constraint
