#include "constraint/search/solver_summary.h"

#include <fmt/format.h>

namespace constraint {
namespace {

const char* TerminationName(Termination t) {
  switch (t) {
    case Termination::kNotRun: return "not run";
    case Termination::kComplete: return "complete";
    case Termination::kBoxLimit: return "stopped at the box limit (incomplete)";
    case Termination::kMemoryLimit: return "stopped at the memory limit (incomplete)";
    case Termination::kTimeLimit: return "stopped at the time limit (incomplete)";
    case Termination::kCancelled: return "cancelled (incomplete)";
    case Termination::kInvalidOptions: return "invalid options";
  }
  return "?";
}

}  // namespace

void SolverSummary::AddCounts(const SolverSummary& other) {
  processed_boxes += other.processed_boxes;
  box_reductions += other.box_reductions;
  bisections += other.bisections;
  empty_boxes += other.empty_boxes;
  solution_boxes += other.solution_boxes;
  verified_boxes += other.verified_boxes;
  initial_boxes += other.initial_boxes;
  proven_boxes += other.proven_boxes;
}

std::string SolverSummary::BriefReport() const {
  std::string s = fmt::format("{}: {} processed boxes, {} solution boxes ({} verified), {:.4f} s",
                              TerminationName(termination), processed_boxes, solution_boxes,
                              verified_boxes, time_s);
  if (!message.empty()) s += " — " + message;
  return s;
}

std::string SolverSummary::FullReport() const {
  return fmt::format(
      "Search:            {}\n"
      "Processed boxes    {:>12}\n"
      "Box reductions     {:>12}\n"
      "Bisected boxes     {:>12}\n"
      "Empty boxes        {:>12}\n"
      "Solution boxes     {:>12}\n"
      "Verified boxes     {:>12}\n"
      "Proven seeds       {:>12}\n"
      "Time [s]           {:>12.6f}\n",
      TerminationName(termination), processed_boxes, box_reductions, bisections, empty_boxes,
      solution_boxes, verified_boxes, proven_boxes, time_s);
}

}  // namespace constraint
