#ifndef CONSTRAINT_IO_MECHANISM_FILE_H_
#define CONSTRAINT_IO_MECHANISM_FILE_H_

#include <string>
#include <vector>

#include <optional>

#include "constraint/formulate/assembly_closure.h"
#include "constraint/formulate/dh_closure.h"
#include "constraint/model/assembly.h"
#include "constraint/model/dh_chain.h"
#include "constraint/solve/solver_options.h"
#include "constraint/status.h"

namespace constraint {

inline constexpr const char* kMechanismFormat = "constraint-mechanism/1";

/// A mechanism file (README, "Mechanism files") as read: a DH chain or an assembly,
/// the settings the file asks for, and warnings about what was repaired (a target
/// rotation that was not orthonormal).
struct MechanismFile {
  std::string path;
  std::string name;
  DhChain chain;                     ///< The DH form (empty for an assembly).
  std::optional<Assembly> assembly;  ///< The assembly form.
  SolverOptions solver;
  DhFormulationOptions formulation;
  AssemblyFormulationOptions assembly_formulation;
  /// The placement the source shows (a CAD file's part poses, one per body), if any: the
  /// configurations are then listed nearest to it first (PlacementDistance).
  std::vector<Eigen::Matrix4d> placement;
  /// Variables to eliminate (thesis §6.1) before a two-phase search, by name; those of
  /// each loop must be consecutive around it, and no other loop may share them.
  std::vector<std::string> eliminate;
  /// Without `eliminate`: "auto" lets the planner choose what to eliminate (or
  /// nothing), "plain" searches the closure equations as they are.
  std::string strategy = "auto";
  std::vector<std::string> warnings;

  bool is_assembly() const { return assembly.has_value(); }
};

/// Reads and validates a mechanism file. Errors are one line naming the file, the
/// item and the field ("f.json: dh_chain.links[2].alpha: expected a finite number").
StatusOr<MechanismFile> ReadMechanismFile(const std::string& path);

/// The same from JSON text; `path` only names the source in messages.
StatusOr<MechanismFile> ParseMechanism(const std::string& text, const std::string& path);

}  // namespace constraint

#endif  // CONSTRAINT_IO_MECHANISM_FILE_H_
