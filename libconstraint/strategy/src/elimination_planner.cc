#include "constraint/strategy/elimination_planner.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "constraint/system/angle_chart.h"

namespace constraint {
namespace {

constexpr std::int64_t kMinimumRootBudget = 128;
constexpr std::int64_t kDecisionBoxes = 5000;
constexpr double kPhaseTwoBoxesPerRoot = 3.0;

struct Line {
  double p[3];  // a point
  double d[3];  // a unit direction
};

// The z axis of the frame reached through `constant` (a rigid transform r + ε ½ p r,
// r not necessarily unit), in the frame before it.
Line AxisAfter(const DualQuaternion<double>& constant) {
  const Quaternion<double>& r = constant.real;
  const double norm2 = r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z;
  const Quaternion<double> t = constant.dual * r.Conjugate();  // = ½ p |r|²
  Line line;
  line.p[0] = 2 * t.x / norm2;
  line.p[1] = 2 * t.y / norm2;
  line.p[2] = 2 * t.z / norm2;
  const Quaternion<double> ez{0, 0, 0, 1};
  const Quaternion<double> d = r * ez * r.Conjugate();
  line.d[0] = d.x / norm2;
  line.d[1] = d.y / norm2;
  line.d[2] = d.z / norm2;
  return line;
}

// Whether the local z axis and `other` intersect or are parallel.
bool MeetsZAxis(const Line& other, double length_scale) {
  const double cross[3] = {-other.d[1], other.d[0], 0.0};  // e_z × d
  const double s = std::hypot(cross[0], cross[1]);
  if (s < 1e-9) return true;  // parallel
  const double distance = std::abs(other.p[0] * cross[0] + other.p[1] * cross[1]) / s;
  return distance < 1e-9 * length_scale;
}

std::vector<LoopElimination> LoopOptions(const EquationSystem& full, int l,
                                         std::vector<std::string>* rejected) {
  const std::vector<LoopFactor>& factors = full.loops()[l].factors();
  Monomial shared = 0;
  for (size_t o = 0; o < full.loops().size(); ++o) {
    if (static_cast<int>(o) != l) shared |= full.loops()[o].variables();
  }
  std::vector<int> positions;  // factor positions of the loop's variables
  double scale = 1.0;
  for (size_t i = 0; i < factors.size(); ++i) {
    if (factors[i].kind != LoopFactor::Kind::kConstant) positions.push_back(static_cast<int>(i));
    else {  // the loop's length scale, for the intersection test
      const Line offset = AxisAfter(factors[i].constant);
      scale = std::max(scale, std::abs(offset.p[0]) + std::abs(offset.p[1]) + std::abs(offset.p[2]));
    }
  }
  const int m = static_cast<int>(positions.size());
  const int n = static_cast<int>(factors.size());
  const std::vector<std::string> names = full.VariableNames();
  std::vector<LoopElimination> options;
  for (int length = 3; length >= 2; --length) {
    if (m <= length) continue;
    for (int s = 0; s < m; ++s) {
      Monomial mask = 0;
      bool ok = true;
      std::string label;
      for (int k = 0; k < length; ++k) {
        const LoopFactor& f = factors[static_cast<size_t>(positions[(s + k) % m])];
        ok = ok && f.kind == LoopFactor::Kind::kRotationZ && !(shared >> f.variable & 1);
        mask |= Monomial{1} << f.variable;
        label += (k ? ", " : "") + names[f.variable];
      }
      if (!ok) continue;
      if (length == 2) {
        // The constants between the two joints place the second axis in the first's frame.
        DualQuaternion<double> between{{1, 0, 0, 0}, {0, 0, 0, 0}};
        for (int i = positions[s] + 1; i != positions[(s + 1) % m]; i = (i + 1) % n) {
          between = between * factors[static_cast<size_t>(i)].constant;
        }
        if (MeetsZAxis(AxisAfter(between), scale)) {
          rejected->push_back(label + ": the axes intersect or are parallel, so eliminating "
                                      "them leaves a larger solution set (thesis §6.2.1)");
          continue;
        }
      }
      options.push_back({l, mask, EliminationSplit::kWithTrailingConstant});
    }
  }
  return options;
}

std::string Describe(const EquationSystem& full, const EliminationCandidate& c) {
  if (c.eliminations.empty()) return "plain system";
  const std::vector<std::string> names = full.VariableNames();
  std::string out = "eliminate ";
  for (size_t g = 0; g < c.eliminations.size(); ++g) {
    if (g) out += "; ";
    bool first = true;
    for (int i = 0; i < full.num_variables(); ++i) {
      if (!(c.eliminations[g].variables >> i & 1)) continue;
      out += (first ? "" : ", ") + names[i];
      first = false;
    }
  }
  return out;
}

}  // namespace

std::vector<EliminationCandidate> EliminationCandidates(const EquationSystem& full,
                                                        std::vector<std::string>* rejected) {
  std::vector<std::string> ignored;
  if (!rejected) rejected = &ignored;
  // Per loop, its options of the most variables (a triple beats a pair: fewer
  // variables in phase 1, and the loops' phase-2 searches are independent anyway).
  std::vector<std::vector<LoopElimination>> per_loop;
  std::vector<EliminatedSystem> single;  // the options' own reduced systems, in order
  for (size_t l = 0; l < full.loops().size(); ++l) {
    if (full.loops()[l].variables() == 0) continue;
    bool has_equation = false;
    for (const Equation& e : full.equations()) has_equation = has_equation || e.loop == static_cast<int>(l);
    if (!has_equation) continue;  // an implied loop (redundant, cyclic permutation)
    std::vector<LoopElimination> options;
    std::vector<EliminatedSystem> alone;  // each option's reduced system on its own
    for (const LoopElimination& o : LoopOptions(full, static_cast<int>(l), rejected)) {
      StatusOr<EliminatedSystem> reduced = EliminateVariables(full, {o});
      if (!reduced.ok()) continue;  // e.g. three axes that do not meet
      options.push_back(o);
      alone.push_back(std::move(reduced).value());
    }
    int most = 0;
    for (const LoopElimination& o : options) most = std::max(most, std::popcount(o.variables));
    std::vector<LoopElimination> kept;
    for (size_t k = 0; k < options.size(); ++k) {
      if (std::popcount(options[k].variables) < most) continue;
      kept.push_back(options[k]);
      single.push_back(std::move(alone[k]));
    }
    if (!kept.empty()) per_loop.push_back(std::move(kept));
  }
  std::vector<EliminationCandidate> candidates;
  // §6.2.1: a loop's pairs all at once, as redundant reduced equations (no phase 2
  // search; every variable stays), for a single loop whose options are pairs.
  if (per_loop.size() == 1 && per_loop[0].size() >= 2 && std::popcount(per_loop[0][0].variables) == 2) {
    StatusOr<EliminatedSystem> reduced = EliminatePairsRedundantly(full, per_loop[0]);
    if (reduced.ok()) {
      EliminationCandidate c;
      c.reduced = std::move(reduced).value();
      c.description = fmt::format("the {} pairs at once, from cyclic permutations (§6.2.1)",
                                  per_loop[0].size());
      candidates.push_back(std::move(c));
    }
  }
  // Every loop that can lose variables does (one option each); capped, since the
  // combinations multiply.
  if (per_loop.empty()) return candidates;
  std::vector<size_t> pick(per_loop.size(), 0);
  constexpr size_t kMaxCandidates = 16;
  while (candidates.size() < kMaxCandidates) {
    EliminationCandidate c;
    for (size_t g = 0; g < per_loop.size(); ++g) c.eliminations.push_back(per_loop[g][pick[g]]);
    if (per_loop.size() == 1) {
      c.reduced = std::move(single[pick[0]]);  // one loop: its option's system as it is
    } else if (StatusOr<EliminatedSystem> reduced = EliminateVariables(full, c.eliminations); reduced.ok()) {
      c.reduced = std::move(reduced).value();
    }
    if (c.reduced) {
      c.description = Describe(full, c);
      candidates.push_back(std::move(c));
    }
    size_t g = 0;
    while (g < per_loop.size() && ++pick[g] == per_loop[g].size()) pick[g++] = 0;
    if (g == per_loop.size()) break;
  }
  return candidates;
}

EliminationPlan PlanElimination(const EquationSystem& full, const SolverOptions& options,
                                const Pruner* pruner) {
  const auto start = std::chrono::steady_clock::now();
  EliminationPlan plan;
  std::vector<EliminationCandidate> candidates = EliminationCandidates(full, &plan.rejected);
  EliminationCandidate plain;
  plain.description = "plain system";
  candidates.insert(candidates.begin(), plain);
  // Without eliminated variables phase 2 starts one root per phase-1 box.

  // A fair race at the granularity of root boxes: the candidate with the fewest boxes
  // so far takes its next root, so the first to finish has (about) the fewest boxes of
  // all. A root may take at most four times the leader's count (at least 1024); one
  // that needs more (the plain 3-RPS's need ~10⁵ each) is retried later with twice the
  // budget, its spent boxes counted, so no candidate is ever dropped for good.
  struct Runner {
    std::optional<EliminatedSystem> reduced;
    std::vector<Box> roots;
    size_t next = 0;
    SearchResult result;
    std::int64_t cost = 0;      // boxes processed, wasted ones included, plus phase 2's estimate
    std::int64_t budget = 0;    // per root; 0 until a root has overflowed
    bool phase2_counted = false;
    std::int64_t phase2_pieces = 0;  // chart combinations of the eliminated variables
    // Phase 2 of an elimination: a few boxes per root (3 on the thesis's cases), one
    // root per phase-1 box and chart piece of the eliminated variables.
    double PhaseTwoEstimate() const {
      return kPhaseTwoBoxesPerRoot * static_cast<double>(phase2_pieces) *
             static_cast<double>(result.solution_boxes.size());
    }
    bool alive = true;
  };
  std::vector<Runner> runners(candidates.size());
  for (size_t c = 0; c < candidates.size(); ++c) {
    Runner& r = runners[c];
    r.reduced = candidates[c].reduced;
    r.roots = RootBoxes(r.reduced ? r.reduced->reduced : full);
    if (r.reduced) {
      r.phase2_pieces = 1;  // 1 for redundant pairs: phase 2 checks the same boxes
      for (int i = 0; i < full.num_variables(); ++i) {
        if (r.reduced->eliminated >> i & 1) {
          r.phase2_pieces *= static_cast<std::int64_t>(ChartPieces(full.variables()[i].range).size());
        }
      }
    }
    r.result.summary.termination = Termination::kComplete;
  }
  // The race reports the share of its roots done by the candidate furthest ahead (the
  // winner reaches 1), never less than it reported before.
  double reported = 0.0;
  auto report = [&](double share) {
    if (options.progress && share > reported) {
      reported = share;
      options.progress(share);
    }
  };
  int winner = -1;
  bool decided_early = false;
  while (winner < 0) {
    int c = -1;
    for (size_t i = 0; i < runners.size(); ++i) {
      if (!runners[i].alive) continue;
      if (c < 0 || runners[i].cost < runners[c].cost) {
        c = static_cast<int>(i);
      }
    }
    if (c < 0) break;  // every candidate dropped
    // A long race is decided early: once every candidate has spent kDecisionBoxes, the
    // one whose count projects (by the share of its roots done) to the fewest boxes
    // goes on alone, so racing costs about kDecisionBoxes per candidate, not a multiple
    // of the winner's search (the C5R loop: 0.9M boxes).
    if (runners[c].cost >= kDecisionBoxes) {
      int best = -1;
      double best_projection = 0.0;
      int alive = 0;
      for (size_t i = 0; i < runners.size(); ++i) {
        const Runner& q = runners[i];
        if (!q.alive) continue;
        ++alive;
        if (q.cost < kDecisionBoxes) {  // not every candidate has had its share yet
          best = -1;
          break;
        }
        // A candidate that has finished no root yet cannot be projected: not chosen.
        if (q.next == 0) continue;
        const double projection = (static_cast<double>(q.cost) + q.PhaseTwoEstimate()) *
                                  static_cast<double>(q.roots.size()) / static_cast<double>(q.next);
        if (best < 0 || projection < best_projection) best = static_cast<int>(i), best_projection = projection;
      }
      if (alive > 1 && best >= 0) {
        for (size_t i = 0; i < runners.size(); ++i) runners[i].alive = static_cast<int>(i) == best;
        decided_early = true;
        continue;
      }
    }
    Runner& r = runners[c];
    if (r.next == r.roots.size()) {
      // Phase 1 done: phase 2 starts one root per phase-1 box and chart piece of the
      // eliminated variables. Counted before the win, so that a reduced system whose
      // many solution boxes make phase 2 dear does not beat the plain one.
      if (r.reduced && !r.phase2_counted) {
        r.cost += static_cast<std::int64_t>(r.PhaseTwoEstimate());
        r.phase2_counted = true;
        continue;
      }
      winner = c;
      break;
    }
    std::int64_t leader = -1;
    for (size_t i = 0; i < runners.size(); ++i) {
      if (static_cast<int>(i) != c && runners[i].alive) {
        leader = leader < 0 ? runners[i].cost : std::min(leader, runners[i].cost);
      }
    }
    SolverOptions root_options = options;  // its cancel token too
    root_options.progress = nullptr;
    if (options.progress) {
      const double done = static_cast<double>(r.next), roots = static_cast<double>(r.roots.size());
      root_options.progress = [&report, done, roots](double share) { report((done + share) / roots); };
    }
    root_options.time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
    if (leader >= 0) {
      root_options.max_boxes = std::max({kMinimumRootBudget, 2 * leader, r.budget});
    }
    if (options.max_boxes > 0) {
      const std::int64_t left = options.max_boxes - r.result.summary.processed_boxes;
      root_options.max_boxes = root_options.max_boxes > 0 ? std::min(root_options.max_boxes, left) : left;
    }
    const bool caller_limit =
        options.max_boxes > 0 && root_options.max_boxes == options.max_boxes - r.result.summary.processed_boxes;
    // The memory limit covers the solution boxes the race keeps, too.
    if (options.max_memory_bytes > 0) {
      std::int64_t kept = 0;
      for (const Runner& q : runners) {
        kept += SolutionBoxesBytes(q.result.solution_boxes.size(), full.num_variables());
      }
      root_options.max_memory_bytes = std::max<std::int64_t>(1, options.max_memory_bytes - kept);
    }
    SearchResult one = SolveFrom(r.reduced ? r.reduced->reduced : full, {r.roots[r.next]},
                                 root_options, pruner);
    plan.probe_boxes += one.summary.processed_boxes;
    r.cost += one.summary.processed_boxes;
    if (one.summary.termination == Termination::kBoxLimit && !caller_limit) {
      // Over the race's budget: the boxes count as spent, and the root is searched
      // again from scratch with twice the budget when this candidate is behind again.
      r.budget = 2 * root_options.max_boxes;
      continue;
    }
    ++r.next;
    SolverSummary& s = r.result.summary;
    s.AddCounts(one.summary);
    s.time_s += one.summary.time_s;
    for (SolutionBox& b : one.solution_boxes) r.result.solution_boxes.push_back(std::move(b));
    if (!one.summary.complete()) {  // the caller's limit or cancel: return what it allowed
      s.termination = one.summary.termination;
      // A stop under the share of a limit the race left: report the caller's limit.
      s.message = one.summary.termination == Termination::kMemoryLimit
                      ? MemoryLimitMessage(options.max_memory_bytes)
                  : one.summary.termination == Termination::kTimeLimit
                      ? TimeLimitMessage(options.time_limit_s)
                      : one.summary.message;
      winner = c;
    }
  }
  if (winner < 0) winner = 0;
  plan.chosen = candidates[static_cast<size_t>(winner)];
  plan.search = std::move(runners[static_cast<size_t>(winner)].result);
  plan.search.summary.resolved_share = plan.search.summary.complete() ? 1.0 : 0.0;
  if (plan.search.summary.complete()) report(1.0);
  if (candidates.size() == 1) {
    plan.reason = "plain system: no loop has consecutive axes to eliminate";
  } else {
    plan.reason = fmt::format("{}: {} of {} formulations raced ({} boxes; {} in the race)",
                              plan.chosen.description,
                              decided_early ? "projected to need the fewest boxes" : "finished first",
                              candidates.size(), plan.search.summary.processed_boxes,
                              plan.probe_boxes);
  }
  plan.probe_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return plan;
}

}  // namespace constraint
