// libFuzzer target: the mechanism JSON reader (ParseMechanism, both the DH-chain and the
// assembly form) and the formulation the solver builds from what it read. An error
// Status is a fine outcome; a crash, a sanitizer report, a hang, an exception other than
// the formulation's std::invalid_argument (which SolveMechanism reports as bad input),
// or a message that is not the promised one line is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "constraint/formulate/assembly_closure.h"
#include "constraint/formulate/dh_closure.h"
#include "constraint/formulate/elimination.h"
#include "constraint/io/mechanism_file.h"
#include "fuzz_checks.h"

namespace constraint::fuzz {
namespace {

constexpr const char* kPath = "fuzz.json";

bool Good(const std::optional<Range>& r) {
  return !r || (std::isfinite(r->lo) && std::isfinite(r->hi) && r->lo <= r->hi);
}

// A file the reader accepted must hold what its checks promise.
void CheckChain(const DhChain& chain) {
  if (chain.links.empty()) Finding("accepted", "an empty chain");
  for (const DhLink& l : chain.links) {
    if (!std::isfinite(l.alpha) || !std::isfinite(l.a) || !std::isfinite(l.d) ||
        !std::isfinite(l.theta) || !Good(l.theta_range) || !Good(l.d_range)) {
      Finding("accepted", "a link with a non-finite number or an inverted range");
    }
    if (l.d_varies() && !l.d_range) Finding("accepted", "a sliding link without bounds");
  }
  if (chain.target && !chain.target->allFinite()) Finding("accepted", "a non-finite target");
}

// What SolveMechanism does before its search: formulate, and eliminate by hand.
void Formulate(const Problem& file) {
  if (file.is_assembly()) {
    const AssemblyFormulation formulation(*file.assembly, file.assembly_formulation);
    (void)formulation.system().num_variables();
    return;
  }
  CheckChain(file.chain);
  const EquationSystem system = BuildDhSystem(file.chain, file.formulation);
  if (file.eliminate.empty()) return;
  Monomial mask = 0;
  for (const std::string& name : file.eliminate) {
    for (int i = 0; i < system.num_variables(); ++i) {
      if (system.variables()[i].name == name) mask |= Monomial{1} << i;
    }
  }
  std::vector<LoopElimination> groups;
  for (size_t l = 0; l < system.loops().size(); ++l) {
    const Monomial in_loop = system.loops()[l].variables() & mask;
    if (in_loop) groups.push_back({static_cast<int>(l), in_loop});
  }
  if (!groups.empty()) (void)EliminateVariables(system, groups).ok();
}

}  // namespace
}  // namespace constraint::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace constraint;
  const std::string text(reinterpret_cast<const char*>(data), size);
  StatusOr<Problem> file = ParseMechanism(text, fuzz::kPath);
  if (!file.ok()) {
    fuzz::CheckErrorMessage(file.status().message(), fuzz::kPath);
    return 0;
  }
  try {
    fuzz::Formulate(*file);
  } catch (const std::invalid_argument&) {
    // Bad input found by the formulation: SolveMechanism turns it into a Status.
  }
  return 0;
}
