// STEP files with a joints side file as a Problem (constraint/step/step_reader.h).
#include "constraint/step/step_reader.h"

#include <filesystem>
#include <memory>

#include "constraint/step/joint_file.h"

namespace constraint::step {

Problem ToProblem(const StepAssembly& step, const StepMechanism& mechanism) {
  Problem problem;
  problem.path = step.source;
  std::vector<std::string> roots;
  for (const StepNode& node : step.tree) {
    if (node.parent < 0) roots.push_back(node.name);
  }
  problem.name = roots.size() == 1 && !roots[0].empty()
                     ? roots[0]
                     : std::filesystem::path(step.source).stem().string();
  problem.assembly = mechanism.assembly;
  problem.placement = mechanism.poses;
  return problem;
}

StatusOr<Problem> StepReader::DoRead(const std::string& path, const ReadOptions& options) const {
  if (options.joints_path.empty()) {
    return Status::Error(path + ": a STEP file holds no joints: give them in a joints file "
                         "(format " + std::string(kJointFileFormat) + ") with --joints JOINTS.json");
  }
  StatusOr<StepAssembly> step = ReadStepAssembly(path);
  if (!step.ok()) return step.status();
  StatusOr<StepMechanism> mechanism = ReadJointFile(options.joints_path, *step);
  if (!mechanism.ok()) return mechanism.status();
  return ToProblem(*step, *mechanism);
}

void RegisterStepReader(ReaderRegistry* registry) { registry->Register(std::make_unique<StepReader>()); }

}  // namespace constraint::step
