// The elimination planner beside what it chooses from: for each thesis case and robot,
// every candidate searched to the end (both phases' boxes, capped), then the planner's
// choice, its race (the challengers' boxes and the planner's own time) beside the
// search it plans.
//
//   planner [--cap N] [NAME-SUBSTRING...]
//
// A favourite that is not the candidate with the fewest boxes shows here; box counts
// compare across machines, times only side by side on one.
#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "constraint/formulate/assembly_closure.h"
#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/strategy/elimination_planner.h"
#include "constraint/strategy/two_phase_search.h"

namespace {

using namespace constraint;

double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t cap = 400000;
  std::vector<std::string> filters;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cap" && i + 1 < argc) {
      cap = std::atoll(argv[++i]);
    } else if (a == "--help" || a == "-h") {
      fmt::print("usage: planner [--cap N] [NAME-SUBSTRING...]\n");
      return 0;
    } else {
      filters.push_back(a);
    }
  }
  const std::string data = CONSTRAINT_DATA_DIR;
  const std::vector<std::string> names = {
      "mechanisms/6r-16-solutions", "mechanisms/6r-bad-eg0", "mechanisms/bennett-4r",
      "mechanisms/goldberg-5r", "mechanisms/bricard-trihedral-6r", "mechanisms/double-hooke-6r",
      "mechanisms/sarrus-6r", "mechanisms/schatz-6r", "mechanisms/bricard-plane-symmetric-6r",
      "mechanisms/dietmaier-6r", "mechanisms/puma560-ik", "mechanisms/ur5-ik",
      "mechanisms/stanford-arm-ik", "assemblies/3-rps"};
  for (const std::string& name : names) {
    bool wanted = filters.empty();
    for (const std::string& f : filters) wanted = wanted || name.find(f) != std::string::npos;
    if (!wanted) continue;
    StatusOr<Problem> problem = ReadMechanismFile(data + "/" + name + ".json");
    if (!problem.ok()) {
      fmt::print("{}: {}\n", name, problem.status().message());
      continue;
    }
    std::optional<AssemblyFormulation> formulation;
    if (problem->is_assembly()) formulation.emplace(*problem->assembly, problem->assembly_formulation);
    const EquationSystem system =
        formulation ? formulation->system() : BuildDhSystem(problem->chain, problem->formulation);
    fmt::print("\n### {} ({} unknowns)\n\n| candidate | unknowns | equations | separation | "
               "phase 1 | phase 2 | boxes | ms |\n|---|---|---|---|---|---|---|---|\n",
               name, system.num_variables());
    std::vector<std::string> rejected;
    std::vector<EliminationCandidate> candidates = EliminationCandidates(system, &rejected);
    EliminationCandidate plain;
    plain.description = "plain system";
    candidates.push_back(std::move(plain));
    for (const EliminationCandidate& c : candidates) {
      SolverOptions options = problem->solver;
      options.max_boxes = cap;
      const auto start = std::chrono::steady_clock::now();
      std::int64_t phase1 = 0, phase2 = 0;
      const EquationSystem& searched = c.reduced ? c.reduced->reduced : system;
      if (c.reduced) {
        const TwoPhaseResult r = SolveTwoPhase(system, *c.reduced, options);
        phase1 = r.reduced.summary.processed_boxes;
        phase2 = r.full.summary.processed_boxes;
      } else {
        phase1 = Solve(system, options).summary.processed_boxes;
      }
      const bool capped = phase1 >= cap || phase2 >= cap;
      fmt::print("| {} | {} | {} | {:.3f} | {} | {} | {}{} | {:.1f} |\n", c.description,
                 searched.num_variables(), searched.equations().size(), c.separation, phase1,
                 phase2, phase1 + phase2, capped ? " (capped)" : "", 1000 * Since(start));
    }
    const auto start = std::chrono::steady_clock::now();
    const EliminationPlan plan = PlanElimination(system, problem->solver);
    const double plan_s = Since(start);
    const std::int64_t winner = plan.search.summary.processed_boxes;
    fmt::print("\nplanner: {}\nrace: {} boxes, the winner's search {} of them, the challengers {} "
               "({:.0f} %); {:.2f} ms in all, the winner's search {:.2f} ms of it\n",
               plan.reason, plan.probe_boxes, winner, plan.probe_boxes - winner,
               winner > 0 ? 100.0 * static_cast<double>(plan.probe_boxes - winner) / static_cast<double>(winner) : 0.0,
               1000 * plan_s, 1000 * plan.search.summary.time_s);
  }
  return 0;
}
