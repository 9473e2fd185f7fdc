#ifndef CONSTRAINT_ANALYZE_ASSEMBLY_REPORT_H_
#define CONSTRAINT_ANALYZE_ASSEMBLY_REPORT_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraint/analyze/mobility.h"
#include "constraint/analyze/solution_set.h"
#include "constraint/formulate/assembly_closure.h"

namespace constraint {

/// A solution of an assembly as a CAD user reads it.
struct AssemblyConfiguration {
  std::vector<double> joint_values;     ///< Every joint variable, as joint_variables.
  std::vector<Eigen::Matrix4d> poses;   ///< Every body's pose, as bodies.
  /// PlacementDistance to the source's placement; -1 when it gave none.
  double distance = -1.0;
};

/// What a solve tells about an assembly beyond the joint-space solution set.
struct AssemblyReport {
  std::vector<std::string> bodies;
  /// Per body: the body its pose is relative to (itself or a fixed body when grounded).
  std::vector<std::string> pose_reference;
  std::vector<bool> floating;           ///< Per body: in a part with no fixed body.
  std::vector<JointVariableInfo> joint_variables;
  /// Each loop as its joint names in order, a '~' prefix marking a joint run backwards;
  /// the independent loops first.
  std::vector<std::vector<std::string>> loops;
  int independent_loops = 0;
  MobilityReport mobility;
  std::vector<AssemblyConfiguration> configurations;  ///< Parallel to SolutionSet::solutions.
  std::vector<std::string> warnings;    ///< Floating parts, unconnected bodies, free joints.
};

/// `complete`: the search covered the whole domain.
AssemblyReport MakeAssemblyReport(const AssemblyFormulation& formulation, const SolutionSet& set,
                                  bool complete = true);

}  // namespace constraint

#endif  // CONSTRAINT_ANALYZE_ASSEMBLY_REPORT_H_
