#include "constraint/pipeline/ik_solver.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>
#include <random>
#include <stdexcept>

#include <Eigen/LU>
#include <fmt/format.h>

#include "constraint/analyze/solution_set.h"
#include "constraint/pipeline/solve_mechanism.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/strategy/elimination_planner.h"
#include "constraint/strategy/two_phase_search.h"

#ifdef CONSTRAINT_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace constraint {
namespace {

// The box limit of the first candidate's search on each sample target (see Create).
constexpr std::int64_t kFirstProbeBoxes = 20000;
// A target's box limit on an arm with coaxial joints, unless the caller sets one.
constexpr std::int64_t kSelfMotionBoxes = 400000;

// The first two consecutive revolute joints about one axis (link i's x step is zero and
// its twist 0 or π), as "theta1 and theta2"; empty if none. Only their sum (or
// difference) moves the end effector, so every target reached is reached along a
// continuum.
std::string CoaxialJoints(const DhChain& arm) {
  const std::vector<std::string> names = arm.VariableNames();
  double scale = 0.0;
  for (const DhLink& link : arm.links) scale = std::max({scale, std::abs(link.a), std::abs(link.d)});
  size_t next = 0;  // index of link i's first variable
  for (size_t i = 0; i + 1 < arm.links.size(); ++i) {
    const DhLink& link = arm.links[i];
    const size_t theta_i = next;
    next += static_cast<size_t>(link.theta_varies()) + static_cast<size_t>(link.d_varies());
    if (!link.theta_varies() || !arm.links[i + 1].theta_varies()) continue;
    if (std::abs(std::sin(link.alpha)) <= 1e-12 && std::abs(link.a) <= 1e-12 * scale) {
      return names[theta_i] + " and " + names[next];
    }
  }
  return {};
}

// Joint values drawn within the arm's ranges (angles over a turn without one).
std::vector<double> RandomJoints(const DhChain& arm, std::mt19937* rng) {
  std::vector<double> q;
  auto draw = [&](const Range& r) { return std::uniform_real_distribution<double>(r.lo, r.hi)(*rng); };
  for (const DhLink& link : arm.links) {
    if (link.theta_varies()) q.push_back(draw(link.theta_range.value_or(Range{-std::numbers::pi, std::numbers::pi})));
    if (link.d_varies()) q.push_back(draw(*link.d_range));
  }
  return q;
}

Status CheckTarget(const Eigen::Matrix4d& t) {
  if (!t.allFinite()) return Status::Error("target: not finite");
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  const double defect = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (defect > 1e-9 || r.determinant() < 0) {
    return Status::Error(fmt::format("target: the rotation is not orthonormal (off by {:.3g})", defect));
  }
  if (t(3, 0) != 0 || t(3, 1) != 0 || t(3, 2) != 0 || t(3, 3) != 1) {
    return Status::Error("target: the last row must be 0 0 0 1");
  }
  return Status::Ok();
}

// A candidate's reduced system for one target: its loop eliminations, or its pairs at
// once (§6.2.1).
StatusOr<EliminatedSystem> Reduce(const EquationSystem& system, const std::vector<LoopElimination>& eliminations,
                                  const std::vector<LoopElimination>& redundant_pairs) {
  return redundant_pairs.empty() ? EliminateVariables(system, eliminations)
                                 : EliminatePairsRedundantly(system, redundant_pairs);
}

// Max-norm distance in joint space, angles modulo 2π.
double JointDistance(const DhChain& arm, const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  size_t i = 0;
  for (const DhLink& link : arm.links) {
    if (link.theta_varies()) {
      d = std::max(d, std::abs(std::remainder(a[i] - b[i], 2 * std::numbers::pi)));
      ++i;
    }
    if (link.d_varies()) {
      d = std::max(d, std::abs(a[i] - b[i]));
      ++i;
    }
  }
  return d;
}

}  // namespace

StatusOr<IkSolver> IkSolver::Create(DhChain arm, IkOptions options) {
  arm.target.reset();
  if (Status sizes = CheckLoopSizes(arm); !sizes.ok()) return sizes;
  std::string why;
  if (!options.solver.IsValid(&why)) return Status::Error("options: " + why);
  options.solver.threads = 1;
  if (!(std::isfinite(options.krawczyk_width) && options.krawczyk_width >= 0)) {
    return Status::Error(fmt::format("options: krawczyk_width must be a finite number >= 0, got {}",
                                     options.krawczyk_width));
  }
  options.solver.krawczyk_width = options.krawczyk_width;
  IkSolver solver;
  solver.options_ = options;
  try {
    (void)BuildDhSystem(arm, options.formulation);  // a chain the formulation refuses
  } catch (const std::invalid_argument& e) {
    return Status::Error(e.what());
  }
  // The target as a slot of its own (not without cyclic permutations, which merge it
  // into a neighbour): the race below and every solve use the same loop, so the plan's
  // splits mean the same on both.
  if (StatusOr<TargetedDhSystem> targeted = TargetedDhSystem::Create(arm, options.formulation); targeted.ok()) {
    solver.targeted_ = std::move(targeted).value();
  }
  auto system_for = [&](const Eigen::Matrix4d& target, const DhChain& chain) {
    return solver.targeted_ ? solver.targeted_->At(solver.targeted_->SlotOf(target))
                            : BuildDhSystem(chain, options.formulation);
  };
  // The plan, from targets the arm reaches: every candidate of the planner (the plain
  // system and each set of loop eliminations) searched to the end on each sample, and
  // the one with the fewest boxes in all kept. Box counts, not times, so the choice is
  // the same on every machine; a candidate past 4× the best so far on a sample stops
  // and counts as that many. None goes past kFirstProbeBoxes, and a sample on which
  // every candidate reaches it ends the race: on an arm with a self-motion (two coaxial
  // joints) every search follows a continuum, and unbounded probes took minutes and
  // gigabytes.
  std::mt19937 rng(20261217);
  std::vector<EliminationCandidate> candidates;
  std::vector<std::int64_t> score;
  bool capped = false;  // every candidate reached kFirstProbeBoxes on a sample
  for (int s = 0; s < options.plan_samples; ++s) {
    DhChain sample = arm;
    sample.target = ForwardKinematics(arm, RandomJoints(arm, &rng));
    const EquationSystem system = system_for(*sample.target, sample);
    if (s == 0) {
      std::vector<std::string> rejected;
      for (EliminationCandidate& c : EliminationCandidates(system, &rejected)) {
        if (!c.eliminations.empty() || !c.redundant_pairs.empty()) candidates.push_back(std::move(c));
      }
      // Last: the plain system is the slowest on most arms, and is then cut short early.
      EliminationCandidate plain;
      plain.description = "plain system";
      candidates.push_back(std::move(plain));
      score.assign(candidates.size(), 0);
    }
    std::int64_t best = 0;
    for (size_t c = 0; c < candidates.size(); ++c) {
      SolverOptions probe = options.solver;
      probe.progress = nullptr;
      probe.max_boxes = best > 0 ? std::min(4 * best, kFirstProbeBoxes) : kFirstProbeBoxes;
      if (options.solver.max_boxes > 0) probe.max_boxes = std::min(probe.max_boxes, options.solver.max_boxes);
      std::int64_t boxes = 0;
      if (candidates[c].eliminations.empty() && candidates[c].redundant_pairs.empty()) {
        boxes = constraint::Solve(system, probe).summary.processed_boxes;
      } else if (StatusOr<EliminatedSystem> reduced = Reduce(system, candidates[c].eliminations, candidates[c].redundant_pairs); reduced.ok()) {
        const TwoPhaseResult phases = SolveTwoPhase(system, *reduced, probe);
        boxes = phases.reduced.summary.processed_boxes + phases.full.summary.processed_boxes;
      } else {
        boxes = probe.max_boxes > 0 ? probe.max_boxes : std::int64_t{1} << 40;
      }
      if (probe.max_boxes > 0) boxes = std::min(boxes, probe.max_boxes);
      score[c] += boxes;
      if (best == 0 || boxes < best) best = boxes;
    }
    if (best >= kFirstProbeBoxes) {
      capped = true;
      break;
    }
  }
  if (!candidates.empty()) {
    const size_t best = static_cast<size_t>(std::min_element(score.begin(), score.end()) - score.begin());
    solver.eliminations_ = candidates[best].eliminations;
    solver.redundant_pairs_ = candidates[best].redundant_pairs;
    solver.plan_ = candidates[best].description;
    solver.plan_reason_ = fmt::format("fewest boxes on {} sample targets ({} in all, of {} candidates)",
                                      options.plan_samples, score[best], candidates.size());
    if (capped) {
      solver.plan_reason_ = fmt::format("fewest boxes ({} of {} candidates) until every candidate stopped at {} "
                                        "boxes on a sample target (a self-motion?)",
                                        score[best], candidates.size(), kFirstProbeBoxes);
    }
  } else {
    solver.plan_reason_ = "no sample targets (plan_samples = 0)";
  }
  // Coaxial joints: a search per target would follow the continuum down to σ (minutes
  // on a 6R arm), so it stops at a box limit, its result incomplete and the motion
  // reported (IkResult::self_motion_components).
  if (const std::string coaxial = CoaxialJoints(arm); !coaxial.empty()) {
    if (solver.options_.solver.max_boxes == 0) solver.options_.solver.max_boxes = kSelfMotionBoxes;
    solver.plan_reason_ += fmt::format("; joints {} are coaxial (a self-motion at every target): each target "
                                       "stops at {} boxes",
                                       coaxial, solver.options_.solver.max_boxes);
  }
  // What the plan eliminates, reduced once with the target as a slot; a plan that
  // eliminates the target's side reduces each target afresh.
  const std::vector<LoopElimination>& reduce =
      solver.redundant_pairs_.empty() ? solver.eliminations_ : solver.redundant_pairs_;
  if (solver.targeted_ && !reduce.empty()) {
    const EquationSystem sample = solver.targeted_->At(solver.targeted_->SlotOf(Eigen::Matrix4d::Identity()));
    for (const LoopElimination& e : reduce) {
      StatusOr<SlottedLoopReduction> r = SlottedLoopReduction::Create(sample, e, solver.targeted_->slot_index());
      if (!r.ok()) {
        solver.slotted_.clear();
        break;
      }
      solver.slotted_.push_back(std::move(r).value());
    }
  }
  solver.arm_ = std::move(arm);
  return solver;
}

bool IkSolver::refills_target() const {
  return targeted_ && ((eliminations_.empty() && redundant_pairs_.empty()) || !slotted_.empty());
}

StatusOr<IkSolver::TargetSystems> IkSolver::SystemsFor(const DhChain& chain) const {
  std::optional<TargetSlot> slot;
  if (targeted_) slot = targeted_->SlotOf(*chain.target);
  TargetSystems out{slot ? targeted_->At(*slot) : BuildDhSystem(chain, options_.formulation), std::nullopt};
  if (eliminations_.empty() && redundant_pairs_.empty()) return out;
  StatusOr<EliminatedSystem> reduced = Status::Error("not reduced");
  if (!slotted_.empty()) {
    std::vector<LoopReduction> reductions;
    for (const SlottedLoopReduction& r : slotted_) {
      StatusOr<LoopReduction> filled = r.Fill(slot->value, slot->radius);
      if (!filled.ok()) return filled.status();
      reductions.push_back(std::move(filled).value());
    }
    reduced = redundant_pairs_.empty() ? AssembleElimination(out.full, reductions)
                                       : AssembleRedundantPairs(out.full, reductions);
  } else {
    reduced = Reduce(out.full, eliminations_, redundant_pairs_);
  }
  if (!reduced.ok()) return reduced.status();
  out.reduced = std::move(reduced).value();
  return out;
}

StatusOr<IkResult> IkSolver::Solve(const Eigen::Matrix4d& target) const {
  if (Status ok = CheckTarget(target); !ok.ok()) return ok;
  const auto start = std::chrono::steady_clock::now();
  DhChain chain = arm_;
  chain.target = target;
  IkResult result;
  try {
    StatusOr<TargetSystems> systems = SystemsFor(chain);
    if (!systems.ok()) return systems.status();
    const EquationSystem& system = systems->full;
    SearchResult search;
    if (!systems->reduced) {
      search = constraint::Solve(system, options_.solver);
      result.complete = search.summary.complete();
      result.boxes = search.summary.processed_boxes;
    } else {
      TwoPhaseResult phases = SolveTwoPhase(system, *systems->reduced, options_.solver);
      result.complete = phases.reduced.summary.complete() && phases.full.summary.complete();
      result.boxes = phases.reduced.summary.processed_boxes + phases.full.summary.processed_boxes;
      search = std::move(phases.full);
    }
    AnalysisOptions analysis;
    analysis.closure_residual = [&](std::span<const double> values) {
      return ClosureResidual(chain, values);
    };
    const SolutionSet set = AnalyzeSolutions(system, search, analysis);
    for (const Solution& s : set.solutions) result.solutions.push_back({s.values, s.certified, s.residual});
    result.unresolved_clusters = set.unresolved_clusters;
    for (const Component& c : set.components) result.self_motion_components += c.dimension >= 1;
    result.unreachable = result.complete && search.solution_boxes.empty();
  } catch (const std::invalid_argument& e) {
    return Status::Error(e.what());
  }
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

StatusOr<std::vector<IkTrackStep>> IkSolver::Track(std::span<const Eigen::Matrix4d> path,
                                                   const std::vector<double>& start) const {
  if (start.size() != arm_.VariableNames().size()) {
    return Status::Error(fmt::format("track: start has {} values for {} joint variables", start.size(),
                                     arm_.VariableNames().size()));
  }
  std::vector<IkTrackStep> steps;
  std::vector<double> previous = start;
  bool ended = false;
  for (size_t t = 0; t < path.size(); ++t) {
    IkTrackStep step;
    if (ended) {
      steps.push_back(std::move(step));
      continue;
    }
    StatusOr<IkResult> r = Solve(path[t]);
    if (!r.ok()) return Status::Error(fmt::format("track: target {}: {}", t, r.status().message()));
    std::vector<double> d;
    for (const IkSolution& s : r->solutions) d.push_back(JointDistance(arm_, s.joints, previous));
    if (d.empty()) {
      step.why = r->unreachable ? "out of reach (proven)" : "no solution found";
    } else {
      const size_t best = static_cast<size_t>(std::min_element(d.begin(), d.end()) - d.begin());
      double second = 1e300;
      for (size_t k = 0; k < d.size(); ++k) {
        if (k != best) second = std::min(second, d[k]);
      }
      if (d[best] > options_.max_track_jump) {
        step.why = fmt::format("the nearest solution is {:.3g} away (more than max_track_jump {:g})", d[best],
                               options_.max_track_jump);
      } else if (d[best] > 0.5 * second) {
        step.why = fmt::format("two solutions are about as near ({:.3g} and {:.3g}): branches meet", d[best], second);
      } else {
        step.solution = r->solutions[best];
        previous = r->solutions[best].joints;
      }
    }
    if (!step.solution) step.branch_ends = ended = true;
    steps.push_back(std::move(step));
  }
  return steps;
}

std::vector<StatusOr<IkResult>> IkSolver::SolveBatch(std::span<const Eigen::Matrix4d> targets,
                                                     int threads,
                                                     const std::function<void(double)>& progress) const {
  std::vector<StatusOr<IkResult>> results(targets.size(), Status::Error("not solved"));
  std::atomic<size_t> done{0};
  std::mutex report;
  double reported = 0.0;
  auto solve_one = [&](size_t i) {
    results[i] = Solve(targets[i]);
    const size_t n = ++done;
    if (!progress) return;
    // Every 1/256 of the batch, and at the end.
    const double share = static_cast<double>(n) / static_cast<double>(targets.size());
    if (n == targets.size() || share - reported >= 1.0 / 256) {
      std::lock_guard<std::mutex> lock(report);
      if (share > reported) {
        reported = share;
        progress(share);
      }
    }
  };
#ifdef CONSTRAINT_HAVE_TBB
  if (threads > 1) {
    tbb::task_arena arena(threads);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, targets.size(), 1),
                        [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i) solve_one(i);
                        });
    });
    return results;
  }
#endif
  (void)threads;
  for (size_t i = 0; i < targets.size(); ++i) solve_one(i);
  return results;
}

}  // namespace constraint
