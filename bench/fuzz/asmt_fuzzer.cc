// libFuzzer target: the FreeCAD / OndselSolver .asmt reader (ParseAsmt), with the default
// options and with unsupported joints skipped and motions off, and the formulation of
// what it read. An error Status is a fine outcome; a crash, a sanitizer report, a hang,
// an exception other than the formulation's std::invalid_argument, or a message that is
// not the promised one line is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "constraint/asmt/asmt_file.h"
#include "constraint/formulate/assembly_closure.h"
#include "fuzz_checks.h"

namespace constraint::fuzz {
namespace {

constexpr const char* kPath = "fuzz.asmt";

void ReadAndFormulate(const std::string& text, const AsmtReadOptions& options) {
  StatusOr<AsmtFile> file = ParseAsmt(text, kPath, options);
  if (!file.ok()) {
    const std::string& message = file.status().message();
    CheckErrorMessage(message, kPath);
    // ParseAsmt's catch-all for exceptions that are not the reader's own errors.
    if (message.rfind(std::string(kPath) + ": cannot read: ", 0) == 0) {
      Finding("an internal error as a message", message);
    }
    return;
  }
  if (file->placements.size() != file->assembly.bodies().size()) {
    Finding("accepted", "a placement count that is not the body count");
  }
  const Problem mechanism = ToProblem(*file);
  try {
    const AssemblyFormulation formulation(*mechanism.assembly, mechanism.assembly_formulation);
    (void)formulation.system().num_variables();
  } catch (const std::invalid_argument&) {
    // Bad input found by the formulation: SolveMechanism turns it into a Status.
  }
}

}  // namespace
}  // namespace constraint::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  constraint::fuzz::ReadAndFormulate(text, {});
  constraint::AsmtReadOptions lenient;
  lenient.skip_unsupported_joints = true;
  lenient.apply_motions = false;
  constraint::fuzz::ReadAndFormulate(text, lenient);
  return 0;
}
