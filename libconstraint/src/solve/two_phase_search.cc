#include "constraint/solve/two_phase_search.h"

#include <algorithm>
#include <bit>
#include <chrono>

#include "constraint/formulate/angle_chart.h"

namespace constraint {
namespace {

// The domain of an eliminated variable, as chart pieces (or a length's range).
struct Piece {
  double lo, hi;
  bool far;
};

std::vector<Piece> DomainPieces(const Variable& v) {
  std::vector<Piece> pieces;
  if (v.kind == VariableKind::kAngle) {
    for (const ChartPiece& c : ChartPieces(v.range)) {
      pieces.push_back({c.t_lo, c.t_hi, c.chart == AngleChart::kFar});
    }
  } else {
    pieces.push_back({v.range.lo, v.range.hi, false});
  }
  return pieces;
}

// Every combination of the pieces of `dropped` on top of `base`.
void AppendCombinations(const Box& base, const std::vector<int>& dropped,
                        const std::vector<std::vector<Piece>>& pieces, std::vector<Box>* out) {
  std::vector<size_t> pick(dropped.size(), 0);
  while (true) {
    Box box = base;
    for (size_t d = 0; d < dropped.size(); ++d) {
      const Piece& p = pieces[d][pick[d]];
      box.lo[dropped[d]] = p.lo;
      box.hi[dropped[d]] = p.hi;
      if (p.far) box.far_charts |= Monomial{1} << dropped[d];
    }
    out->push_back(std::move(box));
    size_t d = 0;
    while (d < dropped.size() && ++pick[d] == pieces[d].size()) pick[d++] = 0;
    if (d == dropped.size()) break;
  }
}

void Accumulate(const SolverSummary& from, SolverSummary* to) {
  to->processed_boxes += from.processed_boxes;
  to->box_reductions += from.box_reductions;
  to->bisections += from.bisections;
  to->empty_boxes += from.empty_boxes;
  to->initial_boxes += from.initial_boxes;
  if (!from.complete()) to->termination = from.termination;
}

}  // namespace

TwoPhaseResult SolveTwoPhase(const EquationSystem& full, const EliminatedSystem& eliminated,
                             const SolverOptions& options, const Pruner* pruner) {
  return CompleteTwoPhase(full, eliminated, Solve(eliminated.reduced, options, pruner), options,
                          pruner);
}

TwoPhaseResult CompleteTwoPhase(const EquationSystem& full, const EliminatedSystem& eliminated,
                                SearchResult reduced, const SolverOptions& options,
                                const Pruner* pruner) {
  TwoPhaseResult result;
  result.reduced = std::move(reduced);
  const auto start = std::chrono::steady_clock::now();

  // Each phase-1 box as a full box: the kept variables from it, the eliminated ones at 0
  // until their loop's search below sets them.
  std::vector<Box> bases;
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
    bases.push_back(std::move(base));
  }

  // Loops share no eliminated variable, so given a phase-1 box each loop's eliminated
  // variables are found from that loop's equations alone: a search per loop (the other
  // loops' eliminated variables held at a point, which its equations do not involve),
  // then the full system on the combinations. Searching them jointly would bisect one
  // loop's variables once per box of the other's.
  SolverSummary& stats = result.full.summary;
  stats.termination = Termination::kComplete;
  // One eliminating loop that carries every equation (a single-loop mechanism): its
  // search is the full system's already.
  if (eliminated.eliminations.size() == 1 &&
      std::all_of(full.equations().begin(), full.equations().end(), [&](const Equation& e) {
        return e.loop == eliminated.eliminations[0].loop;
      })) {
    std::vector<int> dropped;
    std::vector<std::vector<Piece>> pieces;
    for (int i = 0; i < full.num_variables(); ++i) {
      if (!(eliminated.eliminated >> i & 1)) continue;
      dropped.push_back(i);
      pieces.push_back(DomainPieces(full.variables()[i]));
    }
    std::vector<Box> roots;
    for (const Box& base : bases) AppendCombinations(base, dropped, pieces, &roots);
    result.full = SolveFrom(full, roots, options, pruner);
    if (!result.reduced.summary.complete()) {
      result.full.summary.termination = result.reduced.summary.termination;
    }
    return result;
  }
  std::vector<std::vector<std::vector<Box>>> found(bases.size());  // [base][loop] boxes
  for (const LoopElimination& group : eliminated.eliminations) {
    std::vector<Equation> equations;
    for (const Equation& e : full.equations()) {
      if (e.loop == group.loop) equations.push_back(e);
    }
    const EquationSystem loop_system(full.variables(), full.loops(), std::move(equations));
    std::vector<int> dropped;
    std::vector<std::vector<Piece>> pieces;
    for (int i = 0; i < full.num_variables(); ++i) {
      if (!(group.variables >> i & 1)) continue;
      dropped.push_back(i);
      pieces.push_back(DomainPieces(full.variables()[i]));
    }
    std::vector<Box> roots;
    std::vector<size_t> owner;
    for (size_t b = 0; b < bases.size(); ++b) {
      const size_t before = roots.size();
      AppendCombinations(bases[b], dropped, pieces, &roots);
      owner.insert(owner.end(), roots.size() - before, b);
    }
    // One search per loop over all bases' roots; each solution box is traced back to its
    // base by the kept variables, which the search never widens.
    SolverOptions loop_options = options;
    loop_options.verify_solution_boxes = false;  // the full system verifies below
    SearchResult loop_search = SolveFrom(loop_system, roots, loop_options, pruner);
    Accumulate(loop_search.summary, &stats);
    for (size_t b = 0; b < bases.size(); ++b) found[b].emplace_back();
    for (SolutionBox& s : loop_search.solution_boxes) {
      for (size_t b = 0; b < bases.size(); ++b) {
        bool inside = true;
        for (int k : eliminated.kept) {
          inside = inside && s.box.lo[k] >= bases[b].lo[k] && s.box.hi[k] <= bases[b].hi[k] &&
                   ((s.box.far_charts ^ bases[b].far_charts) >> k & 1) == 0;
        }
        if (inside) {
          found[b].back().push_back(s.box);
          break;
        }
      }
    }
  }
  // The combinations of the loops' boxes, on the full system.
  std::vector<Box> combined;
  for (size_t b = 0; b < bases.size(); ++b) {
    std::vector<Box> partial = {bases[b]};
    for (size_t g = 0; g < eliminated.eliminations.size(); ++g) {
      const Monomial mask = eliminated.eliminations[g].variables;
      std::vector<Box> next;
      for (const Box& p : partial) {
        for (const Box& q : found[b][g]) {
          Box c = p;
          for (Monomial m = mask; m != 0; m &= m - 1) {
            const int i = std::countr_zero(m);
            c.lo[i] = q.lo[i];
            c.hi[i] = q.hi[i];
          }
          c.far_charts = (c.far_charts & ~mask) | (q.far_charts & mask);
          next.push_back(std::move(c));
        }
      }
      partial = std::move(next);
    }
    for (Box& c : partial) combined.push_back(std::move(c));
  }
  SearchResult last = SolveFrom(full, combined, options, pruner);
  Accumulate(last.summary, &stats);
  stats.solution_boxes = last.summary.solution_boxes;
  stats.verified_boxes = last.summary.verified_boxes;
  stats.resolved_share = 1.0;
  result.full.solution_boxes = std::move(last.solution_boxes);
  if (!result.reduced.summary.complete()) stats.termination = result.reduced.summary.termination;
  stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace constraint
