#ifndef CONSTRAINT_TOOLS_OUTPUT_PATH_H_
#define CONSTRAINT_TOOLS_OUTPUT_PATH_H_

#include <string>

namespace constraint::cli {

/// Whether the file `path` can be written (created, or overwritten), checked before a
/// long computation so that a bad output path is reported at once: an empty string if
/// so, else a one-line reason "PATH: cannot write the WHAT: …".
std::string CheckWritable(const std::string& path, const std::string& what);

}  // namespace constraint::cli

#endif  // CONSTRAINT_TOOLS_OUTPUT_PATH_H_
