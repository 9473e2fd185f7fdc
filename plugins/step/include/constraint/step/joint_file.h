#ifndef CONSTRAINT_STEP_JOINT_FILE_H_
#define CONSTRAINT_STEP_JOINT_FILE_H_

#include <string>
#include <vector>

#include "constraint/model/coupling.h"
#include "constraint/status.h"
#include "constraint/step/step_assembly.h"
#include "constraint/step/step_mechanism.h"

namespace constraint::step {

inline constexpr const char* kJointFileFormat = "constraint-step-joints/1";

/// What a joints side file says (README, "STEP assemblies").
struct JointFile {
  std::vector<int> fixed_parts;   ///< Indices in StepAssembly::parts.
  std::vector<StepJoint> joints;
  std::vector<Coupling> couplings;  ///< Between the joints, by name (README, "Couplings").
};

/// Parses the joints side file `text` against the parts of `step`. `path` names the
/// file in messages, which are one line naming the item and field:
/// "j.json: joints[1] (B).a.part: no part named 'crnk' (parts: …)".
StatusOr<JointFile> ParseJointFile(const std::string& text, const std::string& path,
                                   const StepAssembly& step);

/// Reads and parses the side file at `path`, then builds the mechanism (MakeStepMechanism;
/// its errors are prefixed with the path).
StatusOr<StepMechanism> ReadJointFile(const std::string& path, const StepAssembly& step);

}  // namespace constraint::step

#endif  // CONSTRAINT_STEP_JOINT_FILE_H_
