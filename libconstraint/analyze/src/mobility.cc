#include "constraint/analyze/mobility.h"

#include <algorithm>

#include <fmt/format.h>

namespace constraint {

MobilityReport AssessMobility(const AssemblyFormulation& formulation, int dimension,
                              bool complete) {
  MobilityReport m;
  const Assembly& assembly = formulation.assembly();
  m.bodies = formulation.graph().num_vertices();
  m.joints = static_cast<int>(assembly.joints().size());
  int constrained = 0;
  for (const Joint& j : assembly.joints()) {
    const int f = static_cast<int>(JointVariables(j.type).size());
    m.joint_freedoms += f;
    constrained += 6 - f;
  }
  // Each coupling takes one freedom (those substituted away drove a variable instead).
  m.grubler = 6 * (m.bodies - formulation.graph().num_components()) - constrained -
              static_cast<int>(assembly.couplings().size());
  for (const JointVariableInfo& v : formulation.joint_variables()) {
    m.driven += v.role == VariableRole::kDriven;
    m.unknowns += v.role == VariableRole::kUnknown;
    m.free_variables += v.role == VariableRole::kFree;
  }
  m.loops = formulation.loops().independent;
  m.redundant_loops = formulation.num_loop_products() - m.loops;
  m.dimension = dimension;
  const int counted = m.grubler - m.driven;
  if (dimension < 0) {
    m.verdict = complete ? "no configuration exists: the joints cannot all be closed within "
                           "their ranges (proven by the complete search)"
                         : "no configuration was found, but the search was cut short";
    return m;
  }
  m.found = dimension + m.free_variables;
  m.dependent_conditions = std::max(0, m.found - counted);
  if (m.found == 0) {
    m.verdict = counted < 0
                    ? fmt::format("rigid: isolated assembly modes ({} closure conditions are "
                                  "dependent: Grübler–Kutzbach counts {})",
                                  m.dependent_conditions, counted)
                    : "rigid: isolated assembly modes, as counted";
  } else if (m.found > counted) {
    m.verdict = fmt::format(
        "overconstrained: moves with {} degree{} of freedom where Grübler–Kutzbach counts {} "
        "({} closure conditions are dependent)",
        m.found, m.found == 1 ? "" : "s", counted, m.dependent_conditions);
  } else if (m.found == counted) {
    m.verdict = fmt::format("mobile: {} degree{} of freedom, as counted", m.found,
                            m.found == 1 ? "" : "s");
  } else {
    m.verdict = fmt::format("{} degree{} of freedom found where {} are counted (the ranges or "
                            "a singular configuration restrict the motion)",
                            m.found, m.found == 1 ? "" : "s", counted);
  }
  return m;
}

}  // namespace constraint
