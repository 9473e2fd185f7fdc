#include "constraint/pipeline/solve_mechanism.h"

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "constraint/analyze/assembly_report.h"
#include "constraint/analyze/singular_points.h"
#include "constraint/analyze/solution_set.h"
#include "constraint/formulate/assembly_closure.h"
#include "constraint/formulate/dh_closure.h"
#include "constraint/graph/constraint_graph.h"
#include "constraint/graph/loop_set.h"
#include "constraint/graph/tree_poses.h"
#include "constraint/analyze/placement.h"
#include "constraint/pipeline/solve_by_parts.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/strategy/elimination_planner.h"
#include "constraint/strategy/two_phase_search.h"

namespace constraint {
namespace {

// With a placement from the source, the configurations nearest it come first (a CAD
// user's current assembly mode), solutions and configurations reordered together.
void OrderByPlacement(const Assembly& assembly, const std::vector<Eigen::Matrix4d>& placement,
                      SolveReport* report) {
  if (placement.size() != assembly.bodies().size() || !report->assembly) return;
  std::vector<AssemblyConfiguration>& configs = report->assembly->configurations;
  std::vector<Solution>& solutions = report->solutions.solutions;
  if (configs.size() != solutions.size()) return;
  const double length = CharacteristicLength(assembly);
  for (AssemblyConfiguration& c : configs) c.distance = PlacementDistance(c.poses, placement, length);
  std::vector<size_t> order(configs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return configs[a].distance < configs[b].distance; });
  std::vector<AssemblyConfiguration> c2;
  std::vector<Solution> s2;
  for (size_t i : order) {
    c2.push_back(std::move(configs[i]));
    s2.push_back(std::move(solutions[i]));
  }
  configs = std::move(c2);
  solutions = std::move(s2);
}

// The share of the pipeline's progress that phase 1 (the planner's race) takes before
// phase 2, and that the search takes before a filter pass.
constexpr double kFirstStageProgress = 0.9;

Status Cancelled(const Problem& mechanism) {
  return Status::Cancelled(mechanism.source() + ": cancelled");
}

Status LoopTooLarge(const std::string& which, int unknowns, const std::string& advice) {
  return Status::Error(fmt::format(
      "{} has {} unknown joint variables; at most {} are supported (its closure equations "
      "would have 2^{} terms){}",
      which, unknowns, kMaxLoopVariables, unknowns, advice));
}

}  // namespace

Status CheckLoopSizes(const DhChain& chain) {
  int unknowns = 0;
  for (const DhLink& link : chain.links) unknowns += link.theta_varies() + link.d_varies();
  if (unknowns > kMaxLoopVariables) return LoopTooLarge("dh_chain: the loop", unknowns, "");
  return Status::Ok();
}

Status CheckLoopSizes(const Assembly& assembly, const AssemblyFormulationOptions& options) {
  const ConstraintGraph graph(assembly);
  const LoopSet loops = FindLoops(assembly, graph, {.redundant_loops = options.redundant_loops});
  for (size_t l = 0; l < loops.loops.size(); ++l) {
    int unknowns = 0;
    std::vector<std::string> names;
    for (const JointStep& step : loops.loops[l].steps) {
      const Joint& joint = assembly.joints()[static_cast<size_t>(step.joint)];
      for (size_t v = 0; v < JointVariables(joint.type).size(); ++v) {
        unknowns += !joint.setting(v).value.has_value();
      }
      names.push_back(joint.name);
    }
    if (unknowns > kMaxLoopVariables) {
      return LoopTooLarge(fmt::format("loop {}{} ({})", l + 1,
                                      loops.loops[l].redundant ? " (redundant)" : "",
                                      fmt::join(names, ", ")),
                          unknowns, ": drive some of its joints (a value), or split the loop");
    }
  }
  return Status::Ok();
}

SolveReport ReportFor(const Problem& problem, const SolverOptions& options) {
  SolveReport report;
  report.mechanism_path = problem.path;
  report.name = problem.name;
  report.warnings = problem.warnings;
  report.sigma = options.sigma;
  report.rho = options.rho;
  return report;
}

StatusOr<SolveReport> SolveMechanism(const Problem& mechanism, const SolverOptions& options,
                                     const SolveStrategy& strategy) {
  const auto start = std::chrono::steady_clock::now();
  const std::string source = mechanism.source();
  SolveReport report = ReportFor(mechanism, options);
  try {
    // Before anything is expanded: a large loop would take time and memory exponential
    // in its size before the first box.
    const Status sizes = mechanism.is_assembly()
                             ? CheckLoopSizes(*mechanism.assembly, mechanism.assembly_formulation)
                             : CheckLoopSizes(mechanism.chain);
    if (!sizes.ok()) return Status::Error(source + ": " + sizes.message());
    // The CAD question (the modes at the placement), and an assembly with no closed
    // loop, are answered part by part.
    if (mechanism.is_assembly()) {
      const ConstraintGraph graph(*mechanism.assembly);
      if (!mechanism.wants_motion_set() || FindLoops(*mechanism.assembly, graph).independent == 0) {
        return SolveAssemblyByParts(mechanism, options, strategy);
      }
    }
    // The assembly form keeps its formulation to map solutions back to joints and poses.
    std::optional<AssemblyFormulation> formulation;
    if (mechanism.is_assembly()) {
      const Assembly& given = *mechanism.assembly;
      if (!given.couplings().empty() && mechanism.placement.size() == given.bodies().size()) {
        // Couplings without an offset take the one the placement shows.
        int total = 0;
        const std::vector<int> first = FirstJointVariables(given, &total);
        std::vector<double> values = JointValuesFromPlacements(given, mechanism.placement);
        for (size_t j = 0; j < given.joints().size(); ++j) {
          for (size_t v = 0; v < JointVariables(given.joints()[j].type).size(); ++v) {
            if (const std::optional<double> d = given.joints()[j].setting(v).value) {
              values[static_cast<size_t>(first[j]) + v] = *d;
            }
          }
        }
        formulation.emplace(WithCouplingOffsets(given, values, first), mechanism.assembly_formulation);
      } else {
        formulation.emplace(given, mechanism.assembly_formulation);
      }
    }
    const EquationSystem system =
        formulation ? formulation->system() : BuildDhSystem(mechanism.chain, mechanism.formulation);
    if (options.cancel.cancelled()) return Cancelled(mechanism);
    // Each search gets the time left of the limit, and its share of the progress.
    const double search_share = strategy.filter ? kFirstStageProgress : 1.0;
    auto stage = [&](double from, double to) {
      SolverOptions o = options;
      o.progress = ProgressStage(options.progress, from * search_share, to * search_share);
      o.time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
      return o;
    };
    report.variables = system.VariableNames();
    for (const Variable& v : system.variables()) report.variable_kinds.push_back(v.kind);
    SearchResult search;
    // The planner races trapezoid searches; with another pruner (LP), or when told,
    // the closure equations are searched as they are.
    const bool trapezoid = !strategy.pruner || strategy.pruner->name() == "trapezoid";
    // Couplings are searched with the closure equations as they are: elimination would
    // renumber the variables they join.
    const bool coupled = !system.couplings().empty();
    if (coupled && !mechanism.eliminate.empty()) {
      return Status::Error(source + ": eliminate: variables cannot be eliminated from a system "
                           "with couplings (gears, racks, screws); leave 'eliminate' out");
    }
    if (mechanism.eliminate.empty() && (mechanism.strategy == "plain" || !trapezoid || coupled)) {
      search = Solve(system, stage(0, 1), strategy.pruner);
    } else if (mechanism.eliminate.empty()) {
      EliminationPlan plan = PlanElimination(system, stage(0, kFirstStageProgress), strategy.pruner);
      report.strategy = "auto";
      report.strategy_reason = plan.reason;
      report.planner_boxes = plan.probe_boxes;
      report.planner_time_s = plan.probe_time_s;
      report.planner_formulation_time_s = plan.formulation_time_s;
      report.planner_rejected = plan.rejected;
      if (!plan.chosen.reduced) {
        search = std::move(plan.search);
      } else {
        const std::optional<EliminatedSystem>& reduced = plan.chosen.reduced;
        for (int i = 0; i < system.num_variables(); ++i) {
          if (reduced->eliminated >> i & 1) report.eliminated.push_back(system.variables()[i].name);
        }
        TwoPhaseResult phases = CompleteTwoPhase(system, *reduced, std::move(plan.search),
                                                 stage(kFirstStageProgress, 1), strategy.pruner);
        report.reduced_summary = phases.reduced.summary;
        search = std::move(phases.full);
      }
    } else {
      report.strategy = "eliminate";
      Monomial mask = 0;
      for (const std::string& name : mechanism.eliminate) {
        int found = -1;
        for (int i = 0; i < system.num_variables(); ++i) {
          if (system.variables()[i].name == name) found = i;
        }
        if (found < 0) {
          return Status::Error(source + ": options.eliminate: no unknown named '" +
                               name + "'");
        }
        mask |= Monomial{1} << found;
      }
      // Grouped by loop: the variables of one loop are eliminated together.
      std::vector<LoopElimination> groups;
      for (size_t l = 0; l < system.loops().size(); ++l) {
        const Monomial in_loop = system.loops()[l].variables() & mask;
        if (in_loop) groups.push_back({static_cast<int>(l), in_loop});
      }
      StatusOr<EliminatedSystem> reduced = EliminateVariables(system, groups);
      if (!reduced.ok()) {
        return Status::Error(source + ": options.eliminate: " + reduced.status().message());
      }
      TwoPhaseResult phases = SolveTwoPhase(system, *reduced, stage(0, 1), strategy.pruner);
      report.eliminated = mechanism.eliminate;
      report.reduced_summary = phases.reduced.summary;
      search = std::move(phases.full);
    }
    // A search stopped inside by the time left reports the caller's limit.
    auto limit_message = [&](SolverSummary* s) {
      if (s->termination == Termination::kTimeLimit) s->message = TimeLimitMessage(options.time_limit_s);
    };
    limit_message(&search.summary);
    limit_message(&report.reduced_summary);
    report.summary = search.summary;
    if (search.summary.termination == Termination::kInvalidOptions) {
      return Status::Error(source + ": options: " + search.summary.message);
    }
    if (options.cancel.cancelled()) return Cancelled(mechanism);
    if (strategy.pruner) report.pruner = strategy.pruner->name();
    if (strategy.filter && search.summary.complete()) {
      std::vector<Box> boxes;
      for (const SolutionBox& b : search.solution_boxes) boxes.push_back(b.box);
      SolverOptions filter = options;
      filter.progress = ProgressStage(options.progress, search_share, 1);
      filter.time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
      search = SolveFrom(system, boxes, filter, strategy.filter);
      limit_message(&search.summary);
      report.filter = strategy.filter->name();
      report.filter_summary = search.summary;
      if (options.cancel.cancelled()) return Cancelled(mechanism);
    }
    AnalysisOptions analysis;
    analysis.threads = options.threads;
    analysis.closure_residual = [&](std::span<const double> values) {
      return formulation ? formulation->ClosureResidual(values)
                         : ClosureResidual(mechanism.chain, values);
    };
    report.solutions = AnalyzeSolutions(system, search, analysis);
    if (options.cancel.cancelled()) return Cancelled(mechanism);
    if (report.solutions.dimension > 0) {
      report.singular_points =
          FindSingularPoints(system, search, report.solutions.dimension, options.threads);
    }
    if (formulation) {
      report.assembly = MakeAssemblyReport(*formulation, report.solutions,
                                           report.summary.complete() &&
                                               (report.filter.empty() ||
                                                report.filter_summary.complete()));
      for (const std::string& w : report.assembly->warnings) report.warnings.push_back(w);
      OrderByPlacement(*mechanism.assembly, mechanism.placement, &report);
    }
    if (options.cancel.cancelled()) return Cancelled(mechanism);
    // The planner's plain winner leaves phase 2's share unreported.
    const bool complete = report.summary.complete() &&
                          (report.filter.empty() || report.filter_summary.complete()) &&
                          (!report.two_phase() || report.reduced_summary.complete());
    if (options.progress && complete) options.progress(1.0);
    report.total_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } catch (const std::invalid_argument& e) {
    return Status::Error(source + ": " + e.what());
  }
  return report;
}

StatusOr<SolveReport> SolveAssembly(const Assembly& assembly, const SolverOptions& options,
                                    const AssemblyFormulationOptions& formulation,
                                    const SolveStrategy& strategy) {
  Problem mechanism;
  mechanism.name = "assembly";
  mechanism.assembly = assembly;
  mechanism.assembly_formulation = formulation;
  return SolveMechanism(mechanism, options, strategy);
}

}  // namespace constraint
