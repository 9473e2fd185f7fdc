#include "constraint/solve/two_phase_search.h"

#include <numbers>

#include "constraint/formulate/angle_chart.h"

namespace constraint {

TwoPhaseResult SolveTwoPhase(const EquationSystem& full, const EliminatedSystem& eliminated,
                             const SolverOptions& options, const Pruner* pruner) {
  TwoPhaseResult result;
  result.reduced = Solve(eliminated.reduced, options, pruner);

  // The eliminated variables' domains, as chart pieces (or a length's range).
  struct Piece {
    double lo, hi;
    bool far;
  };
  std::vector<int> dropped;
  std::vector<std::vector<Piece>> pieces;
  for (int i = 0; i < full.num_variables(); ++i) {
    if (!(eliminated.eliminated >> i & 1)) continue;
    dropped.push_back(i);
    const Variable& v = full.variables()[i];
    std::vector<Piece> p;
    if (v.kind == VariableKind::kAngle) {
      for (const ChartPiece& c : ChartPieces(v.range)) {
        p.push_back({c.t_lo, c.t_hi, c.chart == AngleChart::kFar});
      }
    } else {
      p.push_back({v.range.lo, v.range.hi, false});
    }
    pieces.push_back(std::move(p));
  }

  std::vector<Box> roots;
  for (const SolutionBox& s : result.reduced.solution_boxes) {
    Box base;
    base.lo.assign(static_cast<size_t>(full.num_variables()), 0.0);
    base.hi.assign(static_cast<size_t>(full.num_variables()), 0.0);
    for (size_t k = 0; k < eliminated.kept.size(); ++k) {
      const int i = eliminated.kept[k];
      base.lo[i] = s.box.lo[k];
      base.hi[i] = s.box.hi[k];
      if (s.box.far_charts >> k & 1) base.far_charts |= Monomial{1} << i;
    }
    std::vector<size_t> pick(dropped.size(), 0);
    while (true) {
      Box box = base;
      for (size_t d = 0; d < dropped.size(); ++d) {
        const Piece& p = pieces[d][pick[d]];
        box.lo[dropped[d]] = p.lo;
        box.hi[dropped[d]] = p.hi;
        if (p.far) box.far_charts |= Monomial{1} << dropped[d];
      }
      roots.push_back(std::move(box));
      size_t d = 0;
      while (d < dropped.size() && ++pick[d] == pieces[d].size()) pick[d++] = 0;
      if (d == dropped.size()) break;
    }
  }
  if (roots.empty()) {
    result.full.summary = SolverSummary{};  // nothing left for phase 2
    result.full.summary.termination = result.reduced.summary.termination;
    return result;
  }
  result.full = SolveFrom(full, roots, options, pruner);
  if (!result.reduced.summary.complete()) {
    result.full.summary.termination = result.reduced.summary.termination;
  }
  return result;
}

}  // namespace constraint
