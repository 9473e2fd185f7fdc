#ifndef CONSTRAINT_IO_IK_FILES_H_
#define CONSTRAINT_IO_IK_FILES_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraint/pipeline/ik_solver.h"
#include "constraint/status.h"

namespace constraint {

inline constexpr const char* kTargetsFormat = "constraint-targets/1";
inline constexpr const char* kIkResultFormat = "constraint-ik-result/1";

/// The targets of `constraint ik` (README, "Robot inverse kinematics"):
/// {"format": "constraint-targets/1", "targets": [T, …]}, each T a 4×4 rigid transform
/// (rows) or {"position": [x, y, z], "quaternion": [w, x, y, z]} (normalized here). Errors
/// are one line naming the file, the target and the field.
StatusOr<std::vector<Eigen::Matrix4d>> ParseTargets(const std::string& text, const std::string& path);
StatusOr<std::vector<Eigen::Matrix4d>> ReadTargetsFile(const std::string& path);

/// The batch's results as JSON, in target order: per target its solutions (joints by
/// name, certified, residual), whether it is reachable (a solution found), proven out of
/// reach, complete, or the error that stopped it; and the batch's wall time.
std::string IkResultsJson(const IkSolver& solver, const std::vector<StatusOr<IkResult>>& results,
                          double time_s, int threads);
Status WriteIkResultsFile(const IkSolver& solver, const std::vector<StatusOr<IkResult>>& results,
                          double time_s, int threads, const std::string& path);

}  // namespace constraint

#endif  // CONSTRAINT_IO_IK_FILES_H_
