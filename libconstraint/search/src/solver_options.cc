#include "constraint/search/solver_options.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace constraint {

bool SolverOptions::IsValid(std::string* why) const {
  auto fail = [&](std::string message) {
    if (why) *why = std::move(message);
    return false;
  };
  if (!(std::isfinite(sigma) && sigma > 0.0)) {
    return fail(fmt::format("sigma must be a finite number > 0, got {}", sigma));
  }
  if (!(std::isfinite(rho) && rho > 0.0 && rho < 1.0)) {
    return fail(fmt::format("rho must be in (0, 1), got {}", rho));
  }
  if (threads < 1 || threads > kMaxThreads) {
    return fail(fmt::format("threads must be in [1, {}], got {}", kMaxThreads, threads));
  }
  if (!(std::isfinite(krawczyk_width) && krawczyk_width >= 0.0)) {
    return fail(fmt::format("krawczyk_width must be a finite number >= 0 (0: never), got {}", krawczyk_width));
  }
  if (max_boxes < 0) return fail(fmt::format("max_boxes must be >= 0, got {}", max_boxes));
  if (max_memory_bytes < 0) {
    return fail(fmt::format("max_memory_bytes must be >= 0 (0: no limit), got {}", max_memory_bytes));
  }
  if (!(std::isfinite(time_limit_s) && time_limit_s >= 0.0)) {
    return fail(fmt::format("time_limit_s must be a finite number >= 0 (0: no limit), got {}",
                            time_limit_s));
  }
  return true;
}

std::function<void(double)> ProgressStage(const std::function<void(double)>& progress,
                                          double from, double to) {
  if (!progress) return {};
  return [progress, from, to](double share) {
    progress(from + std::clamp(share, 0.0, 1.0) * (to - from));
  };
}

}  // namespace constraint
