#include "ik_command.h"

#include <chrono>
#include <cstdio>

#include <fmt/format.h>

#include "constraint/io/ik_files.h"
#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/ik_solver.h"

namespace constraint::cli {

int RunIk(const IkArgs& args) {
  StatusOr<Problem> arm = ReadMechanismFile(args.arm);
  if (!arm.ok()) {
    fmt::print(stderr, "constraint: {}\n", arm.status().message());
    return 2;
  }
  if (arm->is_assembly() || arm->chain.links.empty()) {
    fmt::print(stderr, "constraint: {}: ik needs an arm given as a dh_chain\n", args.arm);
    return 2;
  }
  if (args.threads < 1 || args.threads > SolverOptions::kMaxThreads) {
    fmt::print(stderr, "constraint: --threads: must be 1 to {}, got {}\n", SolverOptions::kMaxThreads, args.threads);
    return 2;
  }
  StatusOr<std::vector<Eigen::Matrix4d>> targets = ReadTargetsFile(args.targets);
  if (!targets.ok()) {
    fmt::print(stderr, "constraint: {}\n", targets.status().message());
    return 2;
  }
  IkOptions options;
  options.solver = arm->solver;  // the arm file's sigma, rho and limits; its target is ignored
  options.formulation = arm->formulation;
  StatusOr<IkSolver> solver = IkSolver::Create(arm->chain, options);
  if (!solver.ok()) {
    fmt::print(stderr, "constraint: {}: {}\n", args.arm, solver.status().message());
    return 2;
  }
  // Progress on stderr for a batch that takes a while: every tenth, after two seconds.
  const auto start = std::chrono::steady_clock::now();
  int printed = 0;
  auto progress = [&](double share) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (args.quiet || elapsed < 2.0 || static_cast<int>(share * 10) <= printed) return;
    printed = static_cast<int>(share * 10);
    fmt::print(stderr, "constraint: ik: {:.0f}% of {} targets ({:.1f} s)\n", 100 * share, targets->size(), elapsed);
  };
  const std::vector<StatusOr<IkResult>> results = solver->SolveBatch(*targets, args.threads, progress);
  const double time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!args.quiet) {
    size_t reachable = 0, unreachable = 0, solutions = 0, certified = 0, failed = 0;
    for (size_t t = 0; t < results.size(); ++t) {
      if (!results[t].ok()) {
        ++failed;
        fmt::print(stderr, "constraint: {}: targets[{}]: {}\n", args.targets, t, results[t].status().message());
        continue;
      }
      reachable += results[t]->reachable();
      unreachable += results[t]->unreachable;
      for (const IkSolution& s : results[t]->solutions) solutions += 1, certified += s.certified;
    }
    fmt::print("{} targets in {:.3f} s ({:.1f} us each, {} thread{}); plan: {}\n", results.size(), time_s,
               results.empty() ? 0.0 : time_s / static_cast<double>(results.size()) * 1e6, args.threads,
               args.threads == 1 ? "" : "s", solver->plan());
    fmt::print("reachable {}, proven out of reach {}, failed {}; {} solutions, {} certified\n", reachable,
               unreachable, failed, solutions, certified);
    if (results.size() <= 10) {
      const std::vector<std::string> names = solver->variable_names();
      for (size_t t = 0; t < results.size(); ++t) {
        if (!results[t].ok()) continue;
        const int motions = results[t]->self_motion_components;
        fmt::print("target {}: {} solutions{}{}\n", t, results[t]->solutions.size(),
                   results[t]->unreachable ? " (proven out of reach)" : "",
                   motions > 0 ? fmt::format(", and reached along {} self-motion{} (a continuum of configurations)",
                                             motions, motions == 1 ? "" : "s")
                               : "");
        for (const IkSolution& s : results[t]->solutions) {
          std::string line;
          for (size_t k = 0; k < names.size(); ++k) line += fmt::format(" {}={:.9f}", names[k], s.joints[k]);
          fmt::print(" {}{}\n", s.certified ? "certified" : "unproven ", line);
        }
      }
    }
  }
  if (!args.json_out.empty()) {
    if (args.json_out == "-") {
      fmt::print("{}\n", IkResultsJson(*solver, results, time_s, args.threads));
    } else if (Status written = WriteIkResultsFile(*solver, results, time_s, args.threads, args.json_out);
               !written.ok()) {
      fmt::print(stderr, "constraint: {}\n", written.message());
      return 3;
    }
  }
  return 0;
}

}  // namespace constraint::cli
