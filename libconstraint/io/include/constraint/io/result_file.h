#ifndef CONSTRAINT_IO_RESULT_FILE_H_
#define CONSTRAINT_IO_RESULT_FILE_H_

#include <string>

#include "constraint/pipeline/solve_report.h"
#include "constraint/status.h"

namespace constraint {

inline constexpr const char* kResultFormat = "constraint-result/1";

/// The result as JSON text (pretty-printed).
std::string ResultJson(const SolveReport& report);

/// Writes ResultJson to `path`; an error names the file.
Status WriteResultFile(const SolveReport& report, const std::string& path);

}  // namespace constraint

#endif  // CONSTRAINT_IO_RESULT_FILE_H_
