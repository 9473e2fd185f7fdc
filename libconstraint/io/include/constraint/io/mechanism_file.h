#ifndef CONSTRAINT_IO_MECHANISM_FILE_H_
#define CONSTRAINT_IO_MECHANISM_FILE_H_

#include <string>

#include "constraint/pipeline/problem.h"
#include "constraint/status.h"

namespace constraint {

inline constexpr const char* kMechanismFormat = "constraint-mechanism/1";

/// Reads and validates a mechanism file (README, "Mechanism files"): a DH chain or an
/// assembly, the settings the file asks for, and warnings about what was repaired (a
/// target rotation that was not orthonormal). Errors are one line naming the file, the
/// item and the field ("f.json: dh_chain.links[2].alpha: expected a finite number").
StatusOr<Problem> ReadMechanismFile(const std::string& path);

/// The same from JSON text; `path` only names the source in messages.
StatusOr<Problem> ParseMechanism(const std::string& text, const std::string& path);

}  // namespace constraint

#endif  // CONSTRAINT_IO_MECHANISM_FILE_H_
