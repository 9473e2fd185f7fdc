// libFuzzer target: the STEP plugin's joints side file (ParseJointFile) against one fixed
// STEP model, data/step/eight_cyl.stp (8 parts, each one cylinder: cheap face features),
// then MakeStepMechanism and the formulation, as ReadJointFile and the solver do. An error
// Status is a fine outcome; a crash, a sanitizer report, a hang, an exception other than
// the formulation's std::invalid_argument, or a message that is not the promised one
// line is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "constraint/formulate/assembly_closure.h"
#include "constraint/step/joint_file.h"
#include "constraint/step/step_assembly.h"
#include "constraint/step/step_mechanism.h"
#include "fuzz_checks.h"

namespace {

constexpr const char* kPath = "fuzz.json";
const constraint::step::StepAssembly* model = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static constraint::StatusOr<constraint::step::StepAssembly> read =
      constraint::step::ReadStepAssembly(CONSTRAINT_DATA_DIR "/step/eight_cyl.stp");
  if (!read.ok()) {
    std::fprintf(stderr, "%s\n", read.status().message().c_str());
    std::exit(1);
  }
  model = &*read;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace constraint;
  const std::string text(reinterpret_cast<const char*>(data), size);
  StatusOr<step::JointFile> file = step::ParseJointFile(text, kPath, *model);
  if (!file.ok()) {
    fuzz::CheckErrorMessage(file.status().message(), kPath);
    return 0;
  }
  StatusOr<step::StepMechanism> mechanism =
      step::MakeStepMechanism(*model, file->joints, file->fixed_parts, file->couplings);
  if (!mechanism.ok()) {
    // ReadJointFile prefixes these with the path.
    fuzz::CheckErrorMessage(std::string(kPath) + ": " + mechanism.status().message(), kPath);
    return 0;
  }
  try {
    const AssemblyFormulation formulation(mechanism->assembly);
    (void)formulation.system().num_variables();
  } catch (const std::invalid_argument&) {
    // Bad input found by the formulation: SolveMechanism turns it into a Status.
  }
  return 0;
}
