// The C interface over IkSolver: as constraint_c.cc, every entry point catches
// everything, so no exception crosses into the host.
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "c_api_guard.h"
#include "constraint_c.h"
#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/ik_solver.h"

struct constraint_ik {
  std::optional<constraint::IkSolver> solver;
  std::vector<constraint::IkResult> results;  // of the last solve, in target order
  std::string error;
};

namespace {

template <typename F>
constraint_status GuardIk(const constraint_ik* ik, F&& body) {
  if (ik == nullptr) return CONSTRAINT_INVALID_ARGUMENT;
  auto* handle = const_cast<constraint_ik*>(ik);  // the message is not state
  if (!handle->solver) return CONSTRAINT_BAD_STATE;  // keeps the creation's message
  handle->error.clear();
  return constraint::c_api::CatchAll(&handle->error, [&] { return body(*handle); });
}

constraint_status FailIk(constraint_ik& ik, constraint_status status, std::string message) {
  ik.error = std::move(message);
  return status;
}

}  // namespace

extern "C" {

constraint_ik* constraint_ik_create(const char* path) {
  constraint_ik* ik = new (std::nothrow) constraint_ik;
  if (ik == nullptr) return nullptr;
  // The status is not returned: the message on the handle tells the caller.
  constraint::c_api::CatchAll(&ik->error, [&] {
    if (path == nullptr || path[0] == '\0') {
      ik->error = "ik: no arm file given";
      return CONSTRAINT_INVALID_ARGUMENT;
    }
    constraint::StatusOr<constraint::Problem> arm = constraint::ReadMechanismFile(path);
    if (!arm.ok()) {
      ik->error = arm.status().message();
      return CONSTRAINT_INVALID_ARGUMENT;
    }
    if (arm->is_assembly() || arm->chain.links.empty()) {
      ik->error = fmt::format("{}: ik needs an arm given as a dh_chain", path);
      return CONSTRAINT_INVALID_ARGUMENT;
    }
    constraint::IkOptions options;
    options.solver = arm->solver;
    options.formulation = arm->formulation;
    constraint::StatusOr<constraint::IkSolver> solver = constraint::IkSolver::Create(arm->chain, options);
    if (!solver.ok()) {
      ik->error = fmt::format("{}: {}", path, solver.status().message());
      return CONSTRAINT_INVALID_ARGUMENT;
    }
    ik->solver = std::move(solver).value();
    return CONSTRAINT_OK;
  });
  return ik;
}

void constraint_ik_destroy(constraint_ik* ik) { delete ik; }

const char* constraint_ik_last_error(const constraint_ik* ik) {
  return ik == nullptr ? "no IK solver (NULL)" : ik->error.c_str();
}

constraint_status constraint_ik_get_variable_count(const constraint_ik* ik, int* count) {
  return GuardIk(ik, [&](constraint_ik& h) {
    if (count == nullptr) return FailIk(h, CONSTRAINT_INVALID_ARGUMENT, "ik: count: NULL");
    *count = static_cast<int>(h.solver->variable_names().size());
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_ik_solve(constraint_ik* ik, const double* targets, int count,
                                      int threads, int* solution_counts) {
  return GuardIk(ik, [&](constraint_ik& h) {
    if (targets == nullptr) return FailIk(h, CONSTRAINT_INVALID_ARGUMENT, "ik: targets: NULL");
    if (count < 1) return FailIk(h, CONSTRAINT_INVALID_ARGUMENT, fmt::format("ik: count: must be >= 1, got {}", count));
    if (threads < 1 || threads > constraint::SolverOptions::kMaxThreads) {
      return FailIk(h, CONSTRAINT_INVALID_ARGUMENT, fmt::format("ik: threads: must be 1 to {}, got {}",
                                                                constraint::SolverOptions::kMaxThreads, threads));
    }
    std::vector<Eigen::Matrix4d> poses(static_cast<size_t>(count));
    for (int t = 0; t < count; ++t) {
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) poses[static_cast<size_t>(t)](r, c) = targets[16 * t + 4 * r + c];
    }
    std::vector<constraint::StatusOr<constraint::IkResult>> solved = h.solver->SolveBatch(poses, threads);
    std::vector<constraint::IkResult> results;
    for (size_t t = 0; t < solved.size(); ++t) {
      if (!solved[t].ok()) {
        return FailIk(h, solved[t].status().code() == constraint::StatusCode::kInvalidArgument
                             ? CONSTRAINT_INVALID_ARGUMENT
                             : CONSTRAINT_INTERNAL,
                      fmt::format("ik: targets[{}]: {}", t, solved[t].status().message()));
      }
      results.push_back(std::move(solved[t]).value());
    }
    h.results = std::move(results);
    if (solution_counts != nullptr) {
      for (size_t t = 0; t < h.results.size(); ++t) solution_counts[t] = static_cast<int>(h.results[t].solutions.size());
    }
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_ik_get_reach(const constraint_ik* ik, int target, int* unreachable,
                                          int* complete) {
  return GuardIk(ik, [&](constraint_ik& h) {
    if (target < 0 || static_cast<size_t>(target) >= h.results.size()) {
      return FailIk(h, CONSTRAINT_NOT_FOUND, fmt::format("ik: target {}: the last solve had {} targets", target, h.results.size()));
    }
    const constraint::IkResult& r = h.results[static_cast<size_t>(target)];
    if (unreachable != nullptr) *unreachable = r.unreachable ? 1 : 0;
    if (complete != nullptr) *complete = r.complete ? 1 : 0;
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_ik_get_self_motion(const constraint_ik* ik, int target, int* components) {
  return GuardIk(ik, [&](constraint_ik& h) {
    if (target < 0 || static_cast<size_t>(target) >= h.results.size()) {
      return FailIk(h, CONSTRAINT_NOT_FOUND, fmt::format("ik: target {}: the last solve had {} targets", target, h.results.size()));
    }
    if (components == nullptr) return FailIk(h, CONSTRAINT_INVALID_ARGUMENT, "ik: components: NULL");
    *components = h.results[static_cast<size_t>(target)].self_motion_components;
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_ik_get_solution(const constraint_ik* ik, int target, int solution,
                                             double* joints, int* certified, double* residual) {
  return GuardIk(ik, [&](constraint_ik& h) {
    if (target < 0 || static_cast<size_t>(target) >= h.results.size()) {
      return FailIk(h, CONSTRAINT_NOT_FOUND, fmt::format("ik: target {}: the last solve had {} targets", target, h.results.size()));
    }
    const constraint::IkResult& r = h.results[static_cast<size_t>(target)];
    if (solution < 0 || static_cast<size_t>(solution) >= r.solutions.size()) {
      return FailIk(h, CONSTRAINT_NOT_FOUND, fmt::format("ik: target {}: solution {}: it has {} solutions", target,
                                                         solution, r.solutions.size()));
    }
    const constraint::IkSolution& s = r.solutions[static_cast<size_t>(solution)];
    if (joints != nullptr) std::copy(s.joints.begin(), s.joints.end(), joints);
    if (certified != nullptr) *certified = s.certified ? 1 : 0;
    if (residual != nullptr) *residual = s.residual;
    return CONSTRAINT_OK;
  });
}

}  // extern "C"
