#ifndef CONSTRAINT_STEP_STEP_READER_H_
#define CONSTRAINT_STEP_STEP_READER_H_

#include <string>
#include <vector>

#include "constraint/io/reader.h"
#include "constraint/io/reader_registry.h"
#include "constraint/pipeline/problem.h"
#include "constraint/step/step_assembly.h"
#include "constraint/step/step_mechanism.h"

namespace constraint::step {

/// A STEP assembly and the mechanism built on it as a Problem: the mechanism's
/// assembly, named after the file's root product (the file's name when it has several
/// roots), and the file's placement (each moving body at its part's placement, the
/// ground at the world frame), so that the modes nearest the file come first.
Problem ToProblem(const StepAssembly& step, const StepMechanism& mechanism);

/// STEP files (".step", ".stp") as a Reader: ReadStepAssembly, then the joints side file
/// ReadOptions::joints_path (ReadJointFile), then ToProblem. A STEP file holds no joints,
/// so the side file is required; without one the error says to pass it (`--joints`).
/// Joints are not inferred from the geometry in its place: InferJoints proposes every
/// coaxial, coplanar or concentric pair (a bolt in its nut as well as a crank on its
/// pin) and knows neither the ground nor what is driven. Stateless; copyable.
class StepReader final : public Reader {
 public:
  std::string name() const override { return "STEP"; }
  std::vector<std::string> extensions() const override { return {".step", ".stp"}; }
  bool takes_joints_file() const override { return true; }

 private:
  StatusOr<Problem> DoRead(const std::string& path, const ReadOptions& options) const override;
};

/// Registers StepReader for ".step" and ".stp".
void RegisterStepReader(ReaderRegistry* registry);

}  // namespace constraint::step

#endif  // CONSTRAINT_STEP_STEP_READER_H_
