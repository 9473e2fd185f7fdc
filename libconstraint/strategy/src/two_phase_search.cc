#include "constraint/strategy/two_phase_search.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <optional>

#include "constraint/algebra/interval.h"
#include "constraint/algebra/rotation_triple.h"
#include "constraint/search/krawczyk.h"
#include "constraint/search/krawczyk_contractor.h"
#include "constraint/system/angle_chart.h"

namespace constraint {
namespace {

// SolveTwoPhase's progress: phase 1 takes this share, phase 2 the rest (phase 2 is
// usually much the smaller: 19 boxes to 278 on 6r-16 with theta1, theta6 eliminated).
constexpr double kPhaseOneProgress = 0.9;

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
    pieces.push_back({v.range.lo / v.scale, v.range.hi / v.scale, false});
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

// What is known of an eliminated angle's coordinate t in one chart: values within an
// interval, nothing (its formula's denominator may vanish), or that |t| > 1, so the angle
// lies in no piece of that chart (every piece lies within |t| ≤ 1; a piece within |t| ≤ 1
// of the near chart holds only angles with cos θ ≥ 0, one of the far chart cos θ ≤ 0).
struct ChartValues {
  enum class Kind { kWithin, kAnywhere, kBeyondUnit };
  Kind kind = Kind::kAnywhere;
  Interval t{0.0};  // for kWithin
  static ChartValues Within(Interval t) { return {Kind::kWithin, t}; }
  static ChartValues Anywhere() { return {}; }
  static ChartValues BeyondUnit() { return {Kind::kBeyondUnit, Interval(0.0)}; }
};

// What both say of the same coordinate.
ChartValues Meet(const ChartValues& x, const ChartValues& y) {
  using Kind = ChartValues::Kind;
  if (x.kind == Kind::kBeyondUnit || y.kind == Kind::kAnywhere) return x;
  if (y.kind == Kind::kBeyondUnit || x.kind == Kind::kAnywhere) return y;
  return ChartValues::Within(Interval(std::max(x.t.lo(), y.t.lo()), std::min(x.t.hi(), y.t.hi())));
}

// The values of ±num/den; anywhere when den may vanish, unless |num| > |den| holds
// throughout: then |t| > 1.
ChartValues Ratio(Interval num, Interval den, bool negate) {
  if (!den.IsPositive() && !den.IsNegative()) {
    const double least = num.IsPositive() ? num.lo() : num.IsNegative() ? -num.hi() : 0.0;
    if (least > den.mag() * (1 + 1e-12)) return ChartValues::BeyondUnit();
    return ChartValues::Anywhere();
  }
  return ChartValues::Within(negate ? -(num / den) : num / den);
}

// The part of piece p that the values allow (none: std::nullopt). The margin covers
// pieces rounded outward past |t| = 1.
std::optional<Piece> Narrowed(const Piece& p, const ChartValues& v) {
  switch (v.kind) {
    case ChartValues::Kind::kAnywhere:
      return p;
    case ChartValues::Kind::kBeyondUnit:
      if (std::max(std::abs(p.lo), std::abs(p.hi)) > 1 + 1e-12) return p;
      return std::nullopt;
    case ChartValues::Kind::kWithin:
      break;
  }
  const double lo = std::max(p.lo, v.t.lo()), hi = std::min(p.hi, v.t.hi());
  if (!(lo <= hi)) return std::nullopt;
  return Piece{lo, hi, p.far};
}

// Eq. 6.20 over a phase-1 box: v = C_r⁺ L(box) (widened by the pseudo-inverse's
// defect) holds c′(1, t_a, t_b, t_a t_b) in the near charts, so t_a = v₁/v₀ = v₃/v₂ and,
// in the far chart (t′ = −1/t), t′_a = −v₀/v₁ = −v₂/v₃; likewise for t_b. Each chart
// piece is narrowed to what the ratios allow, and a piece they exclude is dropped.
void AppendRecoveredRoots(const Box& base, const PairRecovery& r, const std::vector<Piece>& pa,
                          const std::vector<Piece>& pb, std::vector<Box>* out) {
  std::vector<Interval> x(base.lo.size(), Interval(0.0));
  for (size_t i = 0; i < x.size(); ++i) x[i] = Interval(base.lo[i], base.hi[i]);
  const DualQuaternion<Interval> l = r.left.Evaluate<Interval>(x, base.far_charts);
  Interval v[4];
  double largest = 0.0;
  for (int i = 0; i < 4; ++i) {
    Interval sum(0.0);
    for (int c = 0; c < 8; ++c) sum += Interval(r.pseudo_inverse[static_cast<size_t>(8 * i + c)]) * l.component(c);
    v[i] = sum;
    largest = std::max(largest, sum.mag());
  }
  // |v_true − C_r⁺L| ≤ e |v_true| and |v_true| ≤ |C_r⁺L| / (1 − e).
  const double slack = r.inverse_error * largest / (1 - r.inverse_error) * (1 + 1e-12) + 1e-300;
  for (Interval& vi : v) vi += Interval(-slack, slack);
  const ChartValues a_near = Meet(Ratio(v[1], v[0], false), Ratio(v[3], v[2], false));
  const ChartValues a_far = Meet(Ratio(v[0], v[1], true), Ratio(v[2], v[3], true));
  const ChartValues b_near = Meet(Ratio(v[2], v[0], false), Ratio(v[3], v[1], false));
  const ChartValues b_far = Meet(Ratio(v[0], v[2], true), Ratio(v[1], v[3], true));
  for (const Piece& qa : pa) {
    const std::optional<Piece> na = Narrowed(qa, qa.far ? a_far : a_near);
    if (!na) continue;
    for (const Piece& qb : pb) {
      const std::optional<Piece> nb = Narrowed(qb, qb.far ? b_far : b_near);
      if (!nb) continue;
      Box box = base;
      box.lo[r.a] = na->lo, box.hi[r.a] = na->hi;
      box.lo[r.b] = nb->lo, box.hi[r.b] = nb->hi;
      if (na->far) box.far_charts |= Monomial{1} << r.a;
      if (nb->far) box.far_charts |= Monomial{1} << r.b;
      out->push_back(std::move(box));
    }
  }
}

// The chart coordinate of an angle in the near chart, t = tan(θ/2) = sin θ / (1 + cos θ),
// or in the far one, t′ = tan((θ − π)/2) = −sin θ / (1 − cos θ). The sign of cos θ
// decides first (cos θ = (1 − t²)/(1 + t²)), also where the denominator may vanish (a
// root near θ = 0, in the far chart).
ChartValues ChartCoordinate(const AngleEnclosure& e, bool far) {
  if (e.free) return ChartValues::Anywhere();
  if (far ? e.cos.lo() > 1e-11 : e.cos.hi() < -1e-11) return ChartValues::BeyondUnit();
  const Interval one(1.0);
  const Interval den = far ? one - e.cos : one + e.cos;
  if (!den.IsPositive()) return ChartValues::Anywhere();
  return ChartValues::Within(far ? -(e.sin / den) : e.sin / den);
}

bool Intersect(const Box& a, const Box& b) {
  if (a.far_charts != b.far_charts) return false;
  for (int i = 0; i < a.size(); ++i) {
    if (a.hi[i] < b.lo[i] || b.hi[i] < a.lo[i]) return false;
  }
  return true;
}

bool Inside(const Box& inner, const Box& outer) {
  if (inner.far_charts != outer.far_charts) return false;
  for (int i = 0; i < inner.size(); ++i) {
    if (inner.lo[i] < outer.lo[i] || inner.hi[i] > outer.hi[i]) return false;
  }
  return true;
}

// Adds `box` to `boxes` joined with every box it meets, through their hulls (a hull can
// meet boxes the box alone did not), so that no two of `boxes` meet.
void AddJoined(Box box, std::vector<Box>* boxes) {
  bool grew = true;
  while (grew) {
    grew = false;
    for (size_t i = 0; i < boxes->size(); ++i) {
      const Box& other = (*boxes)[i];
      if (!Intersect(other, box)) continue;
      for (int k = 0; k < box.size(); ++k) {
        box.lo[k] = std::min(box.lo[k], other.lo[k]);
        box.hi[k] = std::max(box.hi[k], other.hi[k]);
      }
      boxes->erase(boxes->begin() + static_cast<std::ptrdiff_t>(i));
      grew = true;
      break;
    }
  }
  boxes->push_back(std::move(box));
}

// The closed form of three angles (TripleRecovery) over a phase-1 box, for axes through
// one point or parallel ones: each root becomes the chart pieces its angles allow, and
// boxes that meet are joined, so one solution is never searched twice. Without a closed
// form (other axes, a link without length, L may vanish), every chart combination.
void AppendWristRoots(const EquationSystem& full, const Box& base, const TripleRecovery& r,
                      std::vector<Box>* out) {
  std::vector<Interval> x(base.lo.size(), Interval(0.0));
  for (size_t i = 0; i < x.size(); ++i) x[i] = Interval(base.lo[i], base.hi[i]);
  const DualQuaternion<Interval> l = r.left.Evaluate<Interval>(x, base.far_charts);
  // c₀ R′ c₃ ∝ l̄ with R′ = r_z c₁ r_z c₂ r_z, so R′ ∝ c̄₀ l̄ c̄₃ (rigid motions: c̄ ∝ c⁻¹).
  const DualQuaternion<Interval> h = r.constants[0].Conjugate() * l.Conjugate() * r.constants[3].Conjugate();
  const auto roots = r.parallel_axes ? EncloseParallelTriple(r.constants[1], r.constants[2], h)
                                     : EncloseRotationTriple(r.constants[1].real, r.constants[2].real, h.real);
  const std::vector<int> dropped(r.angles.begin(), r.angles.end());
  std::array<std::vector<Piece>, 3> pieces;
  for (int k = 0; k < 3; ++k) pieces[k] = DomainPieces(full.variables()[r.angles[k]]);
  if (!roots) {
    AppendCombinations(base, dropped, {pieces.begin(), pieces.end()}, out);
    return;
  }
  std::vector<Box> boxes;
  for (const std::array<AngleEnclosure, 3>& root : *roots) {
    std::array<std::vector<Piece>, 3> allowed;
    for (int k = 0; k < 3; ++k) {
      for (const Piece& p : pieces[k]) {
        if (const std::optional<Piece> n = Narrowed(p, ChartCoordinate(root[k], p.far))) allowed[k].push_back(*n);
      }
    }
    if (std::any_of(allowed.begin(), allowed.end(), [](const auto& a) { return a.empty(); })) continue;
    AppendCombinations(base, dropped, {allowed.begin(), allowed.end()}, &boxes);
  }
  std::vector<Box> joined;
  for (Box& box : boxes) AddJoined(std::move(box), &joined);
  for (Box& box : joined) out->push_back(std::move(box));
}

// The phase-2 roots of one elimination on top of `base`: by Eq. 6.20 or a wrist's closed
// form when one applies, else every chart combination of the eliminated variables.
void AppendPhaseTwoRoots(const EquationSystem& full, const Box& base, Monomial variables,
                         const std::optional<PairRecovery>& recovery,
                         const std::optional<TripleRecovery>& triple, std::vector<Box>* out) {
  if (triple) {
    AppendWristRoots(full, base, *triple, out);
    return;
  }
  std::vector<int> dropped;
  std::vector<std::vector<Piece>> pieces;
  for (int i = 0; i < full.num_variables(); ++i) {
    if (!(variables >> i & 1)) continue;
    dropped.push_back(i);
    pieces.push_back(DomainPieces(full.variables()[i]));
  }
  if (recovery) {
    AppendRecoveredRoots(base, *recovery, pieces[0], pieces[1], out);
  } else {
    AppendCombinations(base, dropped, pieces, out);
  }
}

// A phase-2 start, and whether it is narrow (below σ/8 after Krawczyk's operator on the
// reduced equations): only those are worth Krawczyk's test before the search
// (SolveUnsettled). The full boxes made from a seed carry its flag.
struct Seed {
  Box box;
  bool narrowed = false;
};

// `boxes`, each with the flag of the seed they came from, appended to `seeds`.
void AppendSeeds(std::vector<Box> boxes, bool narrowed, std::vector<Seed>* seeds) {
  for (Box& b : boxes) seeds->push_back({std::move(b), narrowed});
}

// The phase-1 boxes as phase 2 starts from them: each narrowed by Krawczyk's operator on
// the reduced equations (every full root's kept values are a root of those, so none is
// lost), a box shown to hold no root of them dropped, and narrowed boxes that meet joined
// (the σ-boxes around one simple root shrink onto it). Boxes that could not be narrowed
// to below σ/8 on every side (singular or near-singular ones, or a curve's boxes, which
// shrink across the curve only) stay as they are and are never joined: a hull of a
// cluster would only be wider, and joining a curve's thousands of boxes pairwise would
// take quadratic time. A narrowed box inside one of those is already covered.
// Without eliminated variables (a loop's pairs at once, §6.2.1) phase 2 checks the same
// boxes in the full system, which prunes them as well, and the contraction of its many
// redundant equations would cost more than phase 2: the boxes are taken as they are.
std::vector<Seed> PhaseOneSeeds(const EliminatedSystem& eliminated, const std::vector<SolutionBox>& boxes,
                                double sigma) {
  std::vector<Seed> seeds;
  if (eliminated.eliminated == 0) {
    for (const SolutionBox& s : boxes) seeds.push_back({s.box, false});
    return seeds;
  }
  const EquationSystem& reduced = eliminated.reduced;
  std::vector<Box> narrowed, kept;
  const KrawczykContractor contractor(reduced);
  for (const SolutionBox& s : boxes) {
    Box box = s.box;
    // Newton and Krawczyk's test in phase 2 (SolveUnsettled) take a box from here on:
    // the passes beyond 10⁻⁵ σ, towards the rounding floor, buy nothing (wider seeds
    // cost phase 2 more Newton steps than the passes save), and a box the search's own
    // contraction left that narrow needs none.
    const double enough = sigma * 1e-5;
    if (box.MaxWidth() <= enough) {
      AddJoined(std::move(box), &narrowed);
      continue;
    }
    const Contraction c = contractor.Contract(&box, enough);
    if (c == Contraction::kEmpty) continue;
    if (c == Contraction::kUnchanged || !(box.MaxWidth() <= sigma / 8)) {
      kept.push_back(std::move(box));
      continue;
    }
    AddJoined(std::move(box), &narrowed);
  }
  for (Box& box : kept) {
    const bool narrow = box.MaxWidth() <= sigma / 8;  // at the floor of what the operator narrows
    seeds.push_back({std::move(box), narrow});
  }
  for (Box& box : narrowed) {
    if (std::none_of(seeds.begin(), seeds.end(), [&](const Seed& k) { return Inside(box, k.box); })) {
      seeds.push_back({std::move(box), true});
    }
  }
  return seeds;
}

// The phase-2 boxes Krawczyk's test settled (SettleByProof), and their counts.
struct Settled {
  std::vector<SolutionBox> solutions;
  SolverSummary counts;
};

// A phase-2 box settled without a search (docs/ARCHITECTURE.md, "Phase 2 of a wrist"). A
// box R below σ from a narrow phase-1 seed, its eliminated variables recovered, usually
// holds one simple root: Newton from its centre in double, then Krawczyk's test
// (KrawczykAtPoint) at a point x of Newton's last step, on B: R, x and Newton's point,
// widened. A proof says B, so R, holds at most one root, which lies in K(B): R becomes
// a verified solution box K(B) (the value), or is empty if K(B) misses it (`empty`).
// Newton leaving R's neighbourhood, or the test failing, leave R to the search (nothing).
std::optional<SolutionBox> ProveOneRoot(const EquationSystem& full, const Box& r, bool* empty) {
  constexpr int kIterations = 8;
  // A Newton step this small (relative) leaves an error of about its square times the
  // root's curvature: its end is the refined point, and Krawczyk's test is made where
  // it began (any point of the box will do).
  constexpr double kConverged = 1e-8;
  constexpr double kTight = 1e-11;  // the certificate's radius, relative
  const int n = full.num_variables();
  const double width = r.MaxWidth();
  const std::vector<double> centre = r.Center();
  std::optional<KrawczykAtPoint> at = KrawczykAtPoint::At(full, r.far_charts, centre);
  std::vector<double> refined;
  for (int k = 0; k < kIterations && at; ++k) {
    std::vector<double> next = at->NewtonPoint();
    double step = 0.0, scale = 1.0, away = 0.0;
    for (int i = 0; i < n; ++i) {
      step = std::max(step, std::abs(next[i] - at->x()[i]));
      scale = std::max(scale, 1 + std::abs(next[i]));
      away = std::max(away, std::abs(next[i] - centre[i]));
    }
    if (!(away <= 8 * width + 1e-9)) return std::nullopt;  // a root elsewhere says nothing of R
    if (step <= kConverged * scale) {
      refined = std::move(next);
      break;
    }
    at = KrawczykAtPoint::At(full, r.far_charts, std::move(next));
  }
  if (!at || refined.empty()) return std::nullopt;
  // B: R, x and the refined point, widened by half R's width and twice the tight
  // radius, so that the tight box tried below lies inside it and the root proven there
  // is B's one.
  const std::vector<double>& x = at->x();
  Box b = r;
  for (int i = 0; i < n; ++i) {
    const double margin = 0.5 * (r.hi[i] - r.lo[i]) + 2 * kTight * (1 + std::abs(refined[i])) + std::abs(x[i] - refined[i]);
    b.lo[i] = std::min({r.lo[i], x[i], refined[i]}) - margin;
    b.hi[i] = std::max({r.hi[i], x[i], refined[i]}) + margin;
  }
  SolutionBox s;
  if (!at->Holds(b, &s.box)) return std::nullopt;
  for (int i = 0; i < n; ++i) {
    if (s.box.hi[i] < r.lo[i] || s.box.lo[i] > r.hi[i]) {
      *empty = true;
      return std::nullopt;
    }
  }
  // K(B) is the root's certificate when it is as tight as CertifyRoot's boxes (a root
  // on a range's end is certified only by a box within the range's rounding slack) and
  // holds the refined point. Its width grows with B's radius squared: from a wider seed
  // the box of that radius around the refined point is tried instead, and if Krawczyk's
  // test fails there too (near-singular roots) the certificate is left to the analysis
  // (CertifyRoot, with Miranda's test).
  bool tight = s.box.Contains(refined);
  for (int i = 0; i < n; ++i) tight = tight && s.box.hi[i] - s.box.lo[i] <= 2 * kTight * (1 + std::abs(refined[i]));
  if (!tight) {
    if (const std::optional<KrawczykAtPoint> there = KrawczykAtPoint::At(full, r.far_charts, refined)) {
      Box around = r;
      for (int i = 0; i < n; ++i) {
        around.lo[i] = refined[i] - kTight * (1 + std::abs(refined[i]));
        around.hi[i] = refined[i] + kTight * (1 + std::abs(refined[i]));
      }
      if (there->Holds(around)) s.box = std::move(around), tight = true;
    }
  }
  s.unique_root = tight;
  s.verified = s.refined = true;
  for (int j = 0; j < n; ++j) s.refined_residual = std::max(s.refined_residual, std::abs(at->value(j)));
  s.refined_point = std::move(refined);
  s.jacobian_rank = n;
  return s;
}

// The boxes of `roots` that ProveOneRoot settles go to `settled`; the others are returned.
std::vector<Box> SettleByProof(const EquationSystem& full, std::vector<Seed> roots, double sigma, Settled* settled) {
  std::vector<Box> rest;
  for (Seed& root : roots) {
    Box& r = root.box;
    bool empty = false;
    std::optional<SolutionBox> s;
    if (root.narrowed && r.MaxWidth() < sigma) s = ProveOneRoot(full, r, &empty);
    if (!s && !empty) {
      rest.push_back(std::move(r));
      continue;
    }
    ++settled->counts.processed_boxes;
    ++settled->counts.proven_boxes;
    if (empty) {
      ++settled->counts.empty_boxes;
      continue;
    }
    ++settled->counts.solution_boxes;
    ++settled->counts.verified_boxes;
    settled->solutions.push_back(std::move(*s));
  }
  return rest;
}

// The search on the boxes ProveOneRoot left, with the settled ones added to its result.
// Only boxes from narrow seeds (Seed::narrowed) are tried: the others
// (the pairs-at-once system's phase-1 boxes, taken as they are, or boxes Krawczyk's
// operator could not narrow) mostly hold no root, and Dietmaier's 2,522 such boxes
// cost 76 M instructions of Newton's first step, leaving each a few widths away.
SearchResult SolveUnsettled(const EquationSystem& full, std::vector<Seed> roots, const SolverOptions& options,
                            const Pruner* pruner) {
  const auto start = std::chrono::steady_clock::now();
  Settled settled;
  std::vector<Box> rest = SettleByProof(full, std::move(roots), options.sigma, &settled);
  SearchResult result;
  if (rest.empty()) {  // nothing left to search (a search on no boxes would still lay out its tables)
    result.summary.termination = Termination::kComplete;
    result.summary.resolved_share = 1.0;
  } else {
    SolverOptions searched = options;
    searched.time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
    result = SolveFrom(full, rest, searched, pruner);
  }
  settled.counts.initial_boxes = settled.counts.processed_boxes;
  result.summary.AddCounts(settled.counts);
  result.summary.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (SolutionBox& s : settled.solutions) result.solution_boxes.push_back(std::move(s));
  return result;
}

// A cancel or the time limit: the searches left would stop at their first box.
bool Ended(const SolverSummary& s) {
  return s.termination == Termination::kCancelled || s.termination == Termination::kTimeLimit;
}

}  // namespace

SolverOptions PhaseOneOptions(const SolverOptions& options) {
  SolverOptions phase1 = options;
  phase1.verify_solution_boxes = false;
  return phase1;
}

TwoPhaseResult SolveTwoPhase(const EquationSystem& full, const EliminatedSystem& eliminated,
                             const SolverOptions& options, const Pruner* pruner) {
  const auto start = std::chrono::steady_clock::now();
  SolverOptions phase1 = PhaseOneOptions(options);
  phase1.progress = ProgressStage(options.progress, 0.0, kPhaseOneProgress);
  SearchResult reduced = Solve(eliminated.reduced, phase1, pruner);
  SolverOptions phase2 = options;
  phase2.progress = ProgressStage(options.progress, kPhaseOneProgress, 1.0);
  phase2.time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
  TwoPhaseResult result = CompleteTwoPhase(full, eliminated, std::move(reduced), phase2, pruner);
  if (result.full.summary.termination == Termination::kTimeLimit) {
    result.full.summary.message = TimeLimitMessage(options.time_limit_s);
  }
  return result;
}

TwoPhaseResult CompleteTwoPhase(const EquationSystem& full, const EliminatedSystem& eliminated,
                                SearchResult reduced, const SolverOptions& phase2_options,
                                const Pruner* pruner) {
  TwoPhaseResult result;
  result.reduced = std::move(reduced);
  const auto start = std::chrono::steady_clock::now();
  // Phase 2 starts from narrowed boxes (PhaseOneSeeds): Krawczyk's operator on the full
  // loop in its searches would cost more than it saves.
  SolverOptions options = phase2_options;
  options.krawczyk_width = 0.0;

  // Each phase-1 seed as a full box: the kept variables from it, the eliminated ones at 0
  // until their loop's search below sets them.
  std::vector<Seed> bases;
  for (const Seed& s : PhaseOneSeeds(eliminated, result.reduced.solution_boxes, options.sigma)) {
    const Box& seed = s.box;
    Box base;
    base.lo.assign(static_cast<size_t>(full.num_variables()), 0.0);
    base.hi.assign(static_cast<size_t>(full.num_variables()), 0.0);
    for (size_t k = 0; k < eliminated.kept.size(); ++k) {
      const int i = eliminated.kept[k];
      base.lo[i] = seed.lo[k];
      base.hi[i] = seed.hi[k];
      if (seed.far_charts >> k & 1) base.far_charts |= Monomial{1} << i;
    }
    bases.push_back({std::move(base), s.narrowed});
  }

  // Loops share no eliminated variable, so given a phase-1 box each loop's eliminated
  // variables are found from that loop's equations alone: a search per loop (the other
  // loops' eliminated variables held at a point, which its equations do not involve),
  // then the full system on the combinations. Searching them jointly would bisect one
  // loop's variables once per box of the other's.
  SolverSummary& stats = result.full.summary;
  stats.termination = Termination::kComplete;
  if (Ended(result.reduced.summary)) {  // no time left, or cancelled: phase 2 is not begun
    stats.termination = result.reduced.summary.termination;
    stats.message = result.reduced.summary.message;
    return result;
  }
  // One eliminating loop that carries every equation (a single-loop mechanism): its
  // search is the full system's already.
  if (eliminated.eliminations.size() == 1 &&
      std::all_of(full.equations().begin(), full.equations().end(), [&](const Equation& e) {
        return e.loop == eliminated.eliminations[0].loop;
      })) {
    std::vector<Seed> roots;
    for (const Seed& base : bases) {
      std::vector<Box> boxes;
      AppendPhaseTwoRoots(full, base.box, eliminated.eliminated, eliminated.recoveries[0],
                          eliminated.triple_recoveries[0], &boxes);
      AppendSeeds(std::move(boxes), base.narrowed, &roots);
    }
    SolverOptions one = options;
    one.time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
    result.full = SolveUnsettled(full, std::move(roots), one, pruner);
    if (result.full.summary.termination == Termination::kTimeLimit) {
      result.full.summary.message = TimeLimitMessage(options.time_limit_s);
    }
    if (!result.reduced.summary.complete()) {
      result.full.summary.termination = result.reduced.summary.termination;
      result.full.summary.message = result.reduced.summary.message;
    }
    return result;
  }
  std::vector<std::vector<std::vector<Box>>> found(bases.size());  // [base][loop] boxes
  // Progress: each of the searches below (one per loop and base, then the last) an
  // equal share.
  const double searches = static_cast<double>(eliminated.eliminations.size() * bases.size() + 1);
  double searched = 0;
  auto stage = [&](SolverOptions* o) {
    o->progress = ProgressStage(options.progress, searched / searches, (searched + 1) / searches);
    o->time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
    ++searched;
  };
  bool ended = false;
  for (size_t g = 0; g < eliminated.eliminations.size(); ++g) {
    const LoopElimination& group = eliminated.eliminations[g];
    std::vector<Equation> equations;
    for (const Equation& e : full.equations()) {
      if (e.loop == group.loop) equations.push_back(e);
    }
    const EquationSystem loop_system(full.variables(), full.loops(), std::move(equations),
                                     full.length_unit());
    // One search per phase-1 box, so that each loop box is known to belong to it (a
    // box on a face two phase-1 boxes share would otherwise fit either).
    SolverOptions loop_options = options;
    loop_options.verify_solution_boxes = false;  // the full system verifies below
    for (size_t b = 0; b < bases.size(); ++b) {
      found[b].emplace_back();
      stage(&loop_options);
      if (ended) continue;
      std::vector<Box> roots;
      AppendPhaseTwoRoots(full, bases[b].box, group.variables, eliminated.recoveries[g],
                          eliminated.triple_recoveries[g], &roots);
      if (roots.empty()) continue;
      SearchResult loop_search = SolveFrom(loop_system, roots, loop_options, pruner);
      stats.AddCounts(loop_search.summary);
      if (!loop_search.summary.complete()) {
        stats.termination = loop_search.summary.termination;
        stats.message = loop_search.summary.message;
        ended = Ended(loop_search.summary);
      }
      for (SolutionBox& s : loop_search.solution_boxes) found[b].back().push_back(std::move(s.box));
    }
  }
  // The combinations of the loops' boxes, on the full system.
  std::vector<Seed> combined;
  for (size_t b = 0; b < bases.size() && !ended; ++b) {
    std::vector<Box> partial = {bases[b].box};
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
    AppendSeeds(std::move(partial), bases[b].narrowed, &combined);
  }
  SearchResult last;  // not run when a cancel or the time limit ended the loops' searches
  if (!ended) {
    SolverOptions last_options = options;
    stage(&last_options);
    last = SolveUnsettled(full, std::move(combined), last_options, pruner);
    stats.AddCounts(last.summary);
    if (!last.summary.complete()) {
      stats.termination = last.summary.termination;
      stats.message = last.summary.message;
    }
  }
  if (stats.termination == Termination::kTimeLimit) stats.message = TimeLimitMessage(options.time_limit_s);
  stats.solution_boxes = last.summary.solution_boxes;
  stats.verified_boxes = last.summary.verified_boxes;
  stats.resolved_share = 1.0;
  result.full.solution_boxes = std::move(last.solution_boxes);
  if (!result.reduced.summary.complete()) {
    stats.termination = result.reduced.summary.termination;
    stats.message = result.reduced.summary.message;
  }
  stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace constraint
