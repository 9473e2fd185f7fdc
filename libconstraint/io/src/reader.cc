#include "constraint/io/reader.h"

#include <exception>

#include "constraint/io/one_line_error.h"

namespace constraint {

StatusOr<Problem> Reader::Read(const std::string& path, const ReadOptions& options) const {
  if (!options.joints_path.empty() && !takes_joints_file()) {
    return OneLineError(path + ": a joints file (" + options.joints_path + ") was given, but a " +
                        name() + " file holds its own joints");
  }
  try {
    StatusOr<Problem> problem = DoRead(path, options);
    if (!problem.ok()) return OneLineError(problem.status().message());
    if (problem->path.empty()) problem->path = path;
    return problem;
  } catch (const std::exception& e) {
    return OneLineError(path + ": cannot read: " + e.what());
  }
}

}  // namespace constraint
