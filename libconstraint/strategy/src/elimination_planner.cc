#include "constraint/strategy/elimination_planner.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "constraint/strategy/two_phase_search.h"
#include "constraint/system/angle_chart.h"

#ifdef CONSTRAINT_HAVE_TBB
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>
#endif

namespace constraint {
namespace {

// The challengers' share of the race: together they do at most this much work per unit
// of the favourite's (README, "Method": the planner), work counted as BoxWork.
constexpr double kChallengerShare = 0.2;
// A slice of a search between two turns of the race, in boxes of the favourite.
constexpr std::int64_t kMinimumSlice = 64;
// What a box costs besides its corner values (its stack entry, split and the pruner's
// passes), in corner values: fitted to the time per box of the Bricard loops' plain
// system (7 × 64 values, 2.8 µs) and reduced triples (2 × 8, 1.05 µs). Counting boxes
// alone let a challenger on dearer boxes spend several times its share (6r-16: 68
// boxes of 7 × 64 and 16 × 16 values beside a 278-box search of 4 × 16, twice its time).
constexpr double kBoxOverhead = 256.0;

constexpr double kPhaseTwoBoxesPerRoot = 3.0;
// A pair's separation this many times the next one's: the structure decides for it.
constexpr double kClearSeparation = 2.0;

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

// How far the local z axis and `other` are from meeting: the sine of their angle times
// their distance over the loop's size, 0 when they intersect or are parallel.
double SeparationFromZAxis(const Line& other, double length_scale) {
  const double cross[3] = {-other.d[1], other.d[0], 0.0};  // e_z × d
  const double s = std::hypot(cross[0], cross[1]);
  if (s < 1e-9) return 0.0;  // parallel
  const double distance = std::abs(other.p[0] * cross[0] + other.p[1] * cross[1]) / s;
  if (distance < 1e-9 * length_scale) return 0.0;
  return s * distance / length_scale;
}

// One elimination a loop allows.
struct LoopOption {
  LoopElimination elimination;
  double separation = 1.0;  // of a pair's axes (SeparationFromZAxis); 1 for a triple
  double reduction_s = 0.0;  // the time its reduction took (OutlineCandidates)
};

// The loop's runs of `length` consecutive angles that no other loop shares.
std::vector<LoopOption> LoopOptions(const EquationSystem& full, int l, int length,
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
  std::vector<LoopOption> options;
  if (m > length) {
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
      LoopOption option{{l, mask, EliminationSplit::kWithTrailingConstant}, 1.0};
      if (length == 2) {
        // The constants between the two joints place the second axis in the first's frame.
        DualQuaternion<double> between{{1, 0, 0, 0}, {0, 0, 0, 0}};
        for (int i = positions[s] + 1; i != positions[(s + 1) % m]; i = (i + 1) % n) {
          between = between * factors[static_cast<size_t>(i)].constant;
        }
        option.separation = SeparationFromZAxis(AxisAfter(between), scale);
        if (option.separation == 0.0) {
          rejected->push_back(label + ": the axes intersect or are parallel, so eliminating "
                                      "them leaves a larger solution set (thesis §6.2.1)");
          continue;
        }
      }
      options.push_back(option);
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

// The candidates before their reduced systems are assembled. Each loop option is reduced
// once (a reduction depends on its loop alone), which tells whether it is valid and how
// many equations it leaves; a combination over several loops is valid when its loops'
// reductions are, so the planner can order every candidate and assemble only those it
// races.
struct CandidateOutline {
  EliminationCandidate candidate;  // `reduced` set once assembled
  std::vector<size_t> pick;        // per loop with options, the one it takes
  int equations = 0;               // of its reduced system
  int unknowns = 0;
  // The time its formulation took (its loops' reductions, and its assembly once made):
  // what a solve given this choice spends too, so not the planner's own cost.
  double formulation_s = 0.0;
};

struct CandidateOutlines {
  // Per loop with options, its options and their reductions (same order).
  std::vector<std::vector<LoopOption>> options;
  std::vector<std::vector<LoopReduction>> reductions;
  std::vector<CandidateOutline> candidates;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

CandidateOutlines OutlineCandidates(const EquationSystem& full, std::vector<std::string>* rejected) {
  std::vector<std::string> ignored;
  if (!rejected) rejected = &ignored;
  CandidateOutlines out;
  // Per loop, its options of the most variables (a triple beats a pair: fewer
  // variables in phase 1, and the loops' phase-2 searches are independent anyway).
  std::vector<int> loop_equations(full.loops().size(), 0);
  for (const Equation& e : full.equations()) ++loop_equations[static_cast<size_t>(e.loop)];
  for (size_t l = 0; l < full.loops().size(); ++l) {
    if (full.loops()[l].variables() == 0) continue;
    if (loop_equations[l] == 0) continue;  // an implied loop (redundant, cyclic permutation)
    // Pairs only where no triple is left: the triples' reduced systems are smaller.
    std::vector<LoopOption> kept;
    std::vector<LoopReduction> reductions;
    for (int length = 3; length >= 2 && kept.empty(); --length) {
      for (LoopOption& o : LoopOptions(full, static_cast<int>(l), length, rejected)) {
        const auto start = std::chrono::steady_clock::now();
        StatusOr<LoopReduction> reduced = ReduceLoop(full, o.elimination);
        if (!reduced.ok()) continue;  // e.g. three axes that do not meet
        o.reduction_s = SecondsSince(start);
        kept.push_back(o);
        reductions.push_back(std::move(reduced).value());
      }
    }
    if (!kept.empty()) {
      out.options.push_back(std::move(kept));
      out.reductions.push_back(std::move(reductions));
    }
  }
  const auto& per_loop = out.options;
  // §6.2.1: a loop's pairs all at once, as redundant reduced equations (no phase 2
  // search; every variable stays), for a single loop whose options are pairs. Assembled
  // now: whether every loop variable stays in some equation decides its validity.
  if (per_loop.size() == 1 && per_loop[0].size() >= 2 &&
      std::popcount(per_loop[0][0].elimination.variables) == 2) {
    const auto start = std::chrono::steady_clock::now();
    StatusOr<EliminatedSystem> reduced = AssembleRedundantPairs(full, out.reductions[0]);
    if (reduced.ok()) {
      CandidateOutline c;
      c.formulation_s = SecondsSince(start);
      for (const LoopOption& o : per_loop[0]) c.formulation_s += o.reduction_s;
      c.candidate.reduced = std::move(reduced).value();
      for (const LoopOption& o : per_loop[0]) c.candidate.redundant_pairs.push_back(o.elimination);
      c.candidate.description = fmt::format("the {} pairs at once, from cyclic permutations (§6.2.1)",
                                            c.candidate.redundant_pairs.size());
      c.equations = static_cast<int>(c.candidate.reduced->reduced.equations().size());
      c.unknowns = c.candidate.reduced->reduced.num_variables();
      out.candidates.push_back(std::move(c));
    }
  }
  // Every loop that can lose variables does (one option each); capped, since the
  // combinations multiply. Each is valid, its loops' reductions being so.
  if (per_loop.empty()) return out;
  std::vector<size_t> pick(per_loop.size(), 0);
  constexpr size_t kMaxCandidates = 16;
  while (out.candidates.size() < kMaxCandidates) {
    CandidateOutline c;
    c.pick = pick;
    c.equations = static_cast<int>(full.equations().size());
    c.unknowns = full.num_variables();
    for (size_t g = 0; g < per_loop.size(); ++g) {
      const LoopOption& o = per_loop[g][pick[g]];
      c.candidate.eliminations.push_back(o.elimination);
      c.candidate.separation = std::min(c.candidate.separation, o.separation);
      c.formulation_s += o.reduction_s;
      // The loop's equations give way to its reduced ones, its variables to none.
      c.equations += static_cast<int>(out.reductions[g][pick[g]].equations.size()) -
                     loop_equations[static_cast<size_t>(o.elimination.loop)];
      c.unknowns -= std::popcount(o.elimination.variables);
    }
    c.candidate.description = Describe(full, c.candidate);
    out.candidates.push_back(std::move(c));
    size_t g = 0;
    while (g < per_loop.size() && ++pick[g] == per_loop[g].size()) pick[g++] = 0;
    if (g == per_loop.size()) break;
  }
  return out;
}

// Sets the candidate's reduced system from its loops' reductions, if not yet set.
void Assemble(const EquationSystem& full, const CandidateOutlines& outlines, CandidateOutline* c) {
  if (c->candidate.reduced || c->candidate.eliminations.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  std::vector<LoopReduction> reductions;
  for (size_t g = 0; g < c->pick.size(); ++g) reductions.push_back(outlines.reductions[g][c->pick[g]]);
  c->candidate.reduced = AssembleElimination(full, reductions).value();
  c->formulation_s += SecondsSince(start);
}

}  // namespace

std::vector<EliminationCandidate> EliminationCandidates(const EquationSystem& full,
                                                        std::vector<std::string>* rejected) {
  CandidateOutlines outlines = OutlineCandidates(full, rejected);
  std::vector<EliminationCandidate> candidates;
  for (CandidateOutline& c : outlines.candidates) {
    Assemble(full, outlines, &c);
    candidates.push_back(std::move(c.candidate));
  }
  return candidates;
}

namespace {

// The candidates in the order the structure predicts them fastest (index into
// `outlines`, whose first is the plain system): eliminations whose reduced systems are
// not underdetermined, the most variables first (a triple per loop beats pairs); a
// single loop's pairs all at once (§6.2.1) before its pairs one at a time, unless one
// pair's axes are clearly the best separated; the plain system; the underdetermined.
// A reduced system with fewer equations than unknowns has a solution set of positive
// dimension in phase 1, whose boxes each start a phase-2 search (the triples of the
// Bricard loops).
struct Prediction {
  std::vector<size_t> order;
  // The favourite leaves no doubt: a determined reduction that eliminates three
  // variables or more, more than every other candidate (a wrist's or three parallel
  // axes' triple beside pairs and the plain system). It then runs alone; the others race
  // only if it stops at the box limit.
  bool decisive = false;
};

Prediction PredictedOrder(const std::vector<CandidateOutline>& outlines) {
  struct Key {
    int group;        // 0 reductions, 1 the plain system, 2 underdetermined reductions
    int eliminated;   // variables eliminated (more first)
    int pairs_first;  // 0 for the §6.2.1 candidate unless a pair is clearly best
    double separation;
  };
  double best = 0.0, second = 0.0;  // the pairs' separations (single-pair candidates)
  for (const CandidateOutline& outline : outlines) {
    const EliminationCandidate& c = outline.candidate;
    if (c.eliminations.size() != 1 || std::popcount(c.eliminations[0].variables) != 2) continue;
    if (c.separation > best) second = best, best = c.separation;
    else second = std::max(second, c.separation);
  }
  const bool clear_pair = best > 0 && best >= kClearSeparation * second;
  std::vector<Key> keys;
  for (const CandidateOutline& outline : outlines) {
    const EliminationCandidate& c = outline.candidate;
    Key k{1, 0, 1, c.separation};
    const bool pairs_at_once = !c.redundant_pairs.empty();
    if (!c.eliminations.empty() || pairs_at_once) {
      k.group = outline.equations < outline.unknowns ? 2 : 0;
      for (const LoopElimination& e : c.eliminations) k.eliminated += std::popcount(e.variables);
      if (pairs_at_once) k.eliminated = 2;  // it stands for the loop's pairs
      k.pairs_first = pairs_at_once ? (clear_pair ? 1 : 0) : (clear_pair && c.separation == best ? 0 : 1);
    }
    keys.push_back(k);
  }
  std::vector<size_t> order(outlines.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const Key& x = keys[a];
    const Key& y = keys[b];
    if (x.group != y.group) return x.group < y.group;
    if (x.eliminated != y.eliminated) return x.eliminated > y.eliminated;
    if (x.pairs_first != y.pairs_first) return x.pairs_first < y.pairs_first;
    return x.separation > y.separation;
  });
  Prediction prediction;
  if (order.size() > 1) {
    const Key& first = keys[order[0]];
    const Key& second = keys[order[1]];
    const EliminationCandidate& favourite = outlines[order[0]].candidate;
    // Pairs are left to the race, however their axes compare: the best separated by 2×
    // lost to the pairs at once by 80 boxes to 152,988 on a planted chain with joint
    // ranges, and a lone pair to the plain system on chains of lengths (1,018 boxes
    // plain, 14,040 with the pair).
    prediction.decisive = first.group == 0 && !favourite.eliminations.empty() && first.eliminated >= 3 &&
                          (second.group != 0 || second.eliminated < first.eliminated);
  }
  prediction.order = std::move(order);
  return prediction;
}

}  // namespace

double BoxWork(const EquationSystem& system) {
  double work = kBoxOverhead;
  for (const Equation& e : system.equations()) {
    work += std::ldexp(1.0, std::popcount(e.polynomial.variables() | e.magnitudes.variables()));
  }
  return work;
}

EliminationPlan PlanElimination(const EquationSystem& full, const SolverOptions& options,
                                const Pruner* pruner) {
  const auto start = std::chrono::steady_clock::now();
  EliminationPlan plan;
  CandidateOutlines outlines = OutlineCandidates(full, &plan.rejected);
  std::vector<CandidateOutline>& candidates = outlines.candidates;
  CandidateOutline plain;
  plain.candidate.description = "plain system";
  candidates.insert(candidates.begin(), std::move(plain));
  const Prediction prediction = PredictedOrder(candidates);
  const std::vector<size_t>& order = prediction.order;

  // Where the structure decides (Prediction::decisive), the favourite runs alone, and
  // the challengers join only if it stops at the caller's box limit (a degenerate
  // favourite whose phase 1 fills it with a curve's boxes). Otherwise the favourite,
  // the structure's first choice, races the next one and the plain
  // system (the challengers), which may do kChallengerShare units of work per unit of
  // the favourite's between them (work: boxes times BoxWork). Each search goes on where
  // its last slice stopped (the search's unfinished boxes), so the race wastes nothing
  // but the losers' slices. A challenger wins only by finishing first (its phase 2
  // estimated), i.e. by needing at most a tenth to a twentieth of the favourite's
  // phase-1 work (the favourite's slices run up to twice ahead): it then saves the
  // favourite's search. So the race costs at most a fifth of the favourite's work when
  // the structure is right, and bounds the loss to about twenty times the best
  // challenger's when it is wrong.
  std::vector<size_t> racing = {order[0]};
  if (order.size() > 1) racing.push_back(order[1]);
  if (std::find(racing.begin(), racing.end(), size_t{0}) == racing.end()) racing.push_back(0);
  struct Runner {
    size_t candidate = 0;
    double weight = 1.0;  // the share of the race's work it may do
    double box_work = 1.0;  // BoxWork of its (reduced) system
    std::optional<EliminatedSystem> reduced;
    std::vector<Box> roots;
    // The boxes left to search: the roots, then a slice's unfinished boxes with their
    // corner tables (ResumeSearch). All go to each slice, so that a slice on several
    // threads has work for each.
    SearchResult pending;
    bool done = false;  // phase 1 (or the plain search) complete, or stopped
    SearchResult result;
    double cost = 0.0;  // work done (boxes × box_work), plus phase 2's estimate once phase 1 is done
    bool phase2_counted = false;
    std::int64_t phase2_pieces = 0;  // chart combinations of the eliminated variables
    // Phase 2 of an elimination: a few boxes of the full system per root (3 on the
    // thesis's cases), one root per phase-1 box and chart piece of the eliminated
    // variables.
    double PhaseTwoEstimate(double full_box_work) const {
      return kPhaseTwoBoxesPerRoot * static_cast<double>(phase2_pieces) *
             static_cast<double>(result.solution_boxes.size()) * full_box_work;
    }
    double Normalized() const { return cost / weight; }
    // Stopped at the caller's max_boxes: out of the race, which the others go on with
    // (a degenerate favourite's phase 1 can fill the limit with a curve's boxes where
    // the plain system completes), its incomplete search kept in case all stop. (Any
    // other stop ends the race.)
    bool Stopped() const { return done && result.summary.termination == Termination::kBoxLimit; }
  };
  const double full_box_work = BoxWork(full);
  std::vector<Runner> runners;
  runners.reserve(racing.size());  // never moved: a runner's search refers to its system
  auto enter = [&](size_t k) {
    Runner& r = runners.emplace_back();
    r.candidate = racing[k];
    r.weight = k == 0 ? 1.0 : kChallengerShare / static_cast<double>(racing.size() - 1);
    Assemble(full, outlines, &candidates[r.candidate]);  // only the racers' systems
    r.reduced = candidates[r.candidate].candidate.reduced;
    r.roots = RootBoxes(r.reduced ? r.reduced->reduced : full);
    r.box_work = r.reduced ? BoxWork(r.reduced->reduced) : full_box_work;
    r.pending.unfinished = r.roots;
    if (r.reduced) {
      r.phase2_pieces = 1;  // 1 for redundant pairs: phase 2 checks the same boxes
      for (int i = 0; i < full.num_variables(); ++i) {
        if (r.reduced->eliminated >> i & 1) {
          r.phase2_pieces *= static_cast<std::int64_t>(ChartPieces(full.variables()[i].range).size());
        }
      }
    }
    r.result.summary.termination = Termination::kComplete;
  };
  for (size_t k = 0; k < (prediction.decisive ? 1 : racing.size()); ++k) enter(k);
  // The race reports the share of the favourite's roots done (1 when the winner
  // completes), never less than it reported before.
  double reported = 0.0;
  auto report = [&](double share) {
    if (options.progress && share > reported) {
      reported = share;
      options.progress(share);
    }
  };
  int winner = -1;
  // One slice of a runner's search: the favourite's doubles its lead over the runner
  // next behind it; a challenger's catches up with the favourite, so that it never
  // spends more than its share. (Catching up with the other challenger instead took 160
  // slices of the smallest size, each a search of its own, on Dietmaier's loop: 18 now.)
  struct Slice {
    size_t runner = 0;
    SolverOptions options;
    bool caller_limit = false;  // the slice stops at the caller's max_boxes, not the race's
    double before = 0.0;        // the progress reported before it
    SearchResult from;  // its unfinished boxes (and continuation) are the slice's start
    SearchResult result;
  };
  auto prepare = [&](size_t c) {
    Runner& r = runners[c];
    Slice slice;
    slice.runner = c;
    double goal = 0.0;
    if (c == 0) {
      double behind = -1;
      for (size_t i = 1; i < runners.size(); ++i) {
        if (runners[i].Stopped()) continue;
        behind = behind < 0 ? runners[i].Normalized() : std::min(behind, runners[i].Normalized());
      }
      if (behind >= 0) goal = 2 * behind - r.Normalized();
    } else if (runners[0].Stopped()) {
      goal = r.Normalized();  // no favourite to catch up with: each slice doubles its work
    } else {
      goal = runners[0].Normalized() - r.Normalized();
    }
    // In boxes of its own: at least kMinimumSlice boxes' work of the favourite, by its
    // weight, and at least one box.
    const double slice_work = std::max(kMinimumSlice * runners[0].box_work * r.weight, goal * r.weight);
    std::int64_t boxes = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(slice_work / r.box_work)));
    if (runners.size() == 1) boxes = 0;  // alone: no slices
    SolverOptions& o = slice.options;
    o = r.reduced ? PhaseOneOptions(options) : options;  // its cancel token too
    o.progress = nullptr;
    // The favourite's progress: each slice's share of what was left, on top of what was
    // reported before it.
    slice.before = reported;
    if (options.progress && c == 0) {
      o.progress = [&report, before = slice.before](double share) { report(before + share * (1 - before)); };
    }
    o.time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
    o.max_boxes = boxes;
    if (options.max_boxes > 0) {
      // At least 1: 0 would mean no limit (a parallel slice may overshoot its budget).
      const std::int64_t left = std::max<std::int64_t>(1, options.max_boxes - r.result.summary.processed_boxes);
      if (boxes == 0 || left <= boxes) o.max_boxes = left, slice.caller_limit = true;
    }
    // The memory limit covers the solution boxes the race keeps, too.
    if (options.max_memory_bytes > 0) {
      std::int64_t kept = 0;
      for (const Runner& q : runners) {
        kept += SolutionBoxesBytes(q.result.solution_boxes.size(), full.num_variables());
      }
      o.max_memory_bytes = std::max<std::int64_t>(1, options.max_memory_bytes - kept);
    }
    slice.from = std::move(r.pending);
    return slice;
  };
  auto run = [&](Slice& slice) {
    const Runner& r = runners[slice.runner];
    slice.result = ResumeSearch(r.reduced ? r.reduced->reduced : full, slice.from, slice.options, pruner);
  };
  // Counts a slice's boxes to its runner; sets `winner` when the race ends with it.
  auto finish = [&](Slice& slice) {
    const size_t c = slice.runner;
    Runner& r = runners[c];
    SearchResult& one = slice.result;
    plan.probe_boxes += one.summary.processed_boxes;
    r.cost += static_cast<double>(one.summary.processed_boxes) * r.box_work;
    SolverSummary& s = r.result.summary;
    s.AddCounts(one.summary);
    s.time_s += one.summary.time_s;
    for (SolutionBox& b : one.solution_boxes) r.result.solution_boxes.push_back(std::move(b));
    if (one.summary.termination == Termination::kBoxLimit && !slice.caller_limit) {
      // The slice is over: the search goes on from its unfinished boxes next turn.
      if (c == 0) report(std::min(0.99, slice.before + one.summary.resolved_share * (1 - slice.before)));
      r.pending.unfinished = std::move(one.unfinished);
      r.pending.continuation = std::move(one.continuation);
      return;
    }
    r.done = true;
    if (one.summary.termination == Termination::kBoxLimit) {
      // The caller's box limit: the others may still complete within theirs (Stopped).
      s.termination = one.summary.termination;
      s.message = one.summary.message;
      r.result.unfinished = std::move(one.unfinished);
      return;
    }
    if (!one.summary.complete()) {  // cancel, the time or memory limit: return what it allowed
      s.termination = one.summary.termination;
      // A stop under the share of a limit the race left: report the caller's limit.
      s.message = one.summary.termination == Termination::kMemoryLimit
                      ? MemoryLimitMessage(options.max_memory_bytes)
                  : one.summary.termination == Termination::kTimeLimit
                      ? TimeLimitMessage(options.time_limit_s)
                      : one.summary.message;
      r.result.unfinished = std::move(one.unfinished);
      winner = static_cast<int>(c);
    } else if (c == 0) {
      // The favourite finished first. (The challengers, half its normalized cost behind
      // after its last slice, used to catch up to it: twice their spending, for a win
      // that would have needed a twentieth of its work instead of a tenth.)
      winner = 0;
    }
  };
  while (winner < 0) {
    // The runner furthest behind its share goes next (the favourite on ties), of those
    // not stopped at the box limit.
    size_t c = runners.size();
    for (size_t i = 0; i < runners.size(); ++i) {
      if (!runners[i].Stopped() && (c == runners.size() || runners[i].Normalized() < runners[c].Normalized())) c = i;
    }
    if (c == runners.size()) {
      if (runners.size() < racing.size()) {  // the decisive favourite stopped: the others race
        for (size_t k = runners.size(); k < racing.size(); ++k) enter(k);
        continue;
      }
      winner = 0;  // every runner stopped: the favourite's incomplete search
      break;
    }
    Runner& r = runners[c];
    if (r.done) {
      // Phase 1 done: phase 2 starts one root per phase-1 box and chart piece of the
      // eliminated variables. A challenger's is counted before its win, so that a
      // reduced system whose many solution boxes make phase 2 dear does not beat the
      // favourite; the favourite's phase 2 is the search's own cost, not the race's.
      if (c != 0 && r.reduced && !r.phase2_counted) {
        r.cost += r.PhaseTwoEstimate(full_box_work);
        r.phase2_counted = true;
        continue;
      }
      winner = static_cast<int>(c);
      break;
    }
    std::vector<Slice> slices;  // not an initializer list, which would copy each slice
    slices.push_back(prepare(c));
    // On several threads, when the other challenger is behind the favourite too, it
    // would go right after this one, to the same goal: both search at once, each on
    // one thread (their slices of tens to hundreds of boxes gained nothing from a
    // second thread, Dietmaier's 6–400).
    if (c != 0 && options.threads > 1 && runners.size() == 3) {
      const size_t other = c == 1 ? 2 : 1;
      if (!runners[other].done && !runners[0].Stopped() && runners[other].Normalized() < runners[0].Normalized()) {
        slices.push_back(prepare(other));
      }
    }
    if (slices.size() == 1) {
      run(slices[0]);
    } else {
      for (Slice& slice : slices) {
        slice.options.threads = 1;
        // They share what the memory limit leaves.
        if (slice.options.max_memory_bytes > 0) {
          slice.options.max_memory_bytes = std::max<std::int64_t>(1, slice.options.max_memory_bytes / 2);
        }
      }
#ifdef CONSTRAINT_HAVE_TBB
      tbb::task_arena(2).execute([&] { tbb::parallel_invoke([&] { run(slices[0]); }, [&] { run(slices[1]); }); });
#else
      for (Slice& slice : slices) run(slice);
#endif
    }
    for (Slice& slice : slices) {
      finish(slice);
      if (winner >= 0) break;
    }
  }
  if (runners.size() > 1) {
    for (const Runner& r : runners) {
      plan.race.push_back({candidates[r.candidate].candidate.description, r.result.summary.processed_boxes,
                           r.box_work});
    }
  }
  Runner& won = runners[static_cast<size_t>(winner)];
  const std::string favourite = candidates[runners[0].candidate].candidate.description;
  plan.chosen = std::move(candidates[won.candidate].candidate);
  plan.formulation_time_s = candidates[won.candidate].formulation_s;
  plan.search = std::move(won.result);
  plan.search.summary.initial_boxes = static_cast<std::int64_t>(won.roots.size());
  plan.search.summary.resolved_share = plan.search.summary.complete() ? 1.0 : 0.0;
  if (plan.search.summary.complete()) report(1.0);
  if (candidates.size() == 1) {
    plan.reason = "plain system: no loop has consecutive axes to eliminate";
  } else {
    plan.reason =
        runners.size() == 1
            ? fmt::format("{}: the structure's choice ({} boxes; not raced: no other of the {} "
                          "formulations eliminates as many variables)",
                          plan.chosen.description, plan.search.summary.processed_boxes, candidates.size())
            : fmt::format(
        "{}: {} ({} boxes; {} in the race of {} of {} formulations)", plan.chosen.description,
        winner == 0 ? "the structure's choice"
        : runners[0].Stopped()
            ? "won the race against the structure's choice, " + favourite + ", which stopped at the box limit"
            : "won the race against the structure's choice, " + favourite,
        plan.search.summary.processed_boxes, plan.probe_boxes, runners.size(), candidates.size());
  }
  plan.probe_time_s = SecondsSince(start);
  return plan;
}

}  // namespace constraint
