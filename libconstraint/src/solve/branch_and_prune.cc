#include "constraint/solve/branch_and_prune.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

#include "constraint/formulate/angle_chart.h"
#include "constraint/solve/corner_tables.h"
#include "constraint/solve/miranda.h"
#include "constraint/solve/newton.h"
#include "constraint/solve/trapezoid_pruner.h"

namespace constraint {
namespace {

constexpr std::int64_t kMaxRootBoxes = std::int64_t{1} << 22;
constexpr std::int64_t kProgressInterval = 4096;

// The equations of one chart combination, derived once per combination.
struct ChartSystem {
  std::vector<MultiAffinePolynomial> equations;
  std::vector<MultiAffinePolynomial> magnitudes;
  std::vector<MultiAffinePolynomial> primary;
};

class ChartCache {
 public:
  explicit ChartCache(const EquationSystem& system) : system_(system) {}
  const ChartSystem& Get(Monomial far_charts) {
    auto it = cache_.find(far_charts);
    if (it != cache_.end()) return it->second;
    ChartSystem s;
    for (int j = 0; j < system_.num_equations(); ++j) {
      s.equations.push_back(system_.ChartPolynomial(j, far_charts));
      s.magnitudes.push_back(system_.ChartMagnitudes(j, far_charts));
    }
    for (int j : system_.primary_equations()) s.primary.push_back(s.equations[j]);
    return cache_.emplace(far_charts, std::move(s)).first->second;
  }

 private:
  const EquationSystem& system_;
  std::map<Monomial, ChartSystem> cache_;
};

// A stack of fixed-size blocks of doubles in one arena that only grows: after the
// deepest point of the search, pushing allocates and initialises nothing.
class BlockStack {
 public:
  explicit BlockStack(int block) : block_(block) {}
  bool empty() const { return top_ == 0; }
  double* Push() {
    if (top_ + block_ > capacity_) {
      const size_t capacity = std::max<size_t>(2 * capacity_, 64 * block_);
      auto grown = std::make_unique_for_overwrite<double[]>(capacity);
      if (top_) std::memcpy(grown.get(), data_.get(), top_ * sizeof(double));
      data_ = std::move(grown);
      capacity_ = capacity;
    }
    top_ += block_;
    return data_.get() + top_ - block_;
  }
  double* Top() { return data_.get() + top_ - block_; }
  void Pop() { top_ -= block_; }

 private:
  size_t block_;
  size_t top_ = 0;
  size_t capacity_ = 0;
  std::unique_ptr<double[]> data_;
};

// Ratio of the volumes of two boxes over the axes where the old one has width.
double VolumeRatio(const double* lo, const double* hi, const std::vector<double>& old_lo,
                   const std::vector<double>& old_hi) {
  double ratio = 1.0;
  for (size_t i = 0; i < old_lo.size(); ++i) {
    const double w = old_hi[i] - old_lo[i];
    if (w > 0.0) ratio *= (hi[i] - lo[i]) / w;
  }
  return ratio;
}

// Miranda's test on the box's current corner tables (thesis §3.3.1), with each
// sign decided only beyond the table's error bound.
bool MirandaHolds(const EquationSystem& system, BoxView box) {
  const std::vector<int>& primary = system.primary_equations();
  const int n = system.num_variables();
  if (static_cast<int>(primary.size()) != n) return false;
  std::vector<FaceSigns> signs(primary.size() * n, FaceSigns::kNone);
  for (size_t r = 0; r < primary.size(); ++r) {
    const int j = primary[r];
    box.Refresh(j);
    const CornerTable t = box.table(j);
    const double e = box.ErrorBound(j);
    const int nj = static_cast<int>(t.variables.size());
    for (int k = 0; k < nj; ++k) {
      if (!(t.hi[k] > t.lo[k])) continue;
      const FaceBounds f = ComputeFaceBounds(t.values, nj, k);
      FaceSigns s = FaceSigns::kNone;
      if (f.lo_max + e < 0 && f.hi_min - e > 0) s = FaceSigns::kIncreasing;
      if (f.lo_min - e > 0 && f.hi_max + e < 0) s = FaceSigns::kDecreasing;
      signs[r * n + t.variables[k]] = s;
    }
  }
  return HasMirandaPairing(static_cast<int>(primary.size()), n, signs);
}

Box ToBox(const BoxView& view) {
  Box b;
  b.lo.assign(view.lo(), view.lo() + view.num_variables());
  b.hi.assign(view.hi(), view.hi() + view.num_variables());
  b.far_charts = view.far_charts();
  return b;
}

}  // namespace

std::vector<Box> RootBoxes(const EquationSystem& system) {
  const int n = system.num_variables();
  std::vector<std::vector<ChartPiece>> pieces(n);
  std::int64_t count = 1;
  for (int i = 0; i < n; ++i) {
    const Variable& v = system.variables()[i];
    if (v.kind == VariableKind::kAngle) {
      pieces[i] = ChartPieces(v.range);
    } else {
      pieces[i] = {{AngleChart::kNear, v.range.lo, v.range.hi}};
    }
    if (pieces[i].empty()) return {};
    count *= static_cast<std::int64_t>(pieces[i].size());
    if (count > kMaxRootBoxes) {
      throw std::invalid_argument("the search would start from more than 2^22 root boxes; "
                                  "restrict some joint ranges");
    }
  }
  std::vector<Box> boxes;
  std::vector<size_t> index(n, 0);
  for (std::int64_t b = 0; b < count; ++b) {
    Box box;
    box.lo.resize(n);
    box.hi.resize(n);
    for (int i = 0; i < n; ++i) {
      const ChartPiece& p = pieces[i][index[i]];
      box.lo[i] = p.t_lo;
      box.hi[i] = p.t_hi;
      if (p.chart == AngleChart::kFar) box.far_charts |= Monomial{1} << i;
    }
    boxes.push_back(std::move(box));
    for (int i = n - 1; i >= 0; --i) {  // odometer, last variable fastest
      if (++index[i] < pieces[i].size()) break;
      index[i] = 0;
    }
  }
  return boxes;
}

SearchResult Solve(const EquationSystem& system, const SolverOptions& options,
                   const Pruner* pruner) {
  SearchResult result;
  SolverSummary& stats = result.summary;
  std::string why;
  if (!options.IsValid(&why)) {
    stats.termination = Termination::kInvalidOptions;
    stats.message = why;
    return result;
  }
  const auto start = std::chrono::steady_clock::now();
  const TrapezoidPruner default_pruner;
  if (!pruner) pruner = &default_pruner;

  const int n = system.num_variables();
  const CornerTableLayout layout(system);
  const int block = layout.block_size();
  ChartCache charts(system);

  // The search stack is one arena of fixed-size blocks: no allocation per box once
  // it has grown to the deepest point of the search.
  BlockStack stack(block);
  const std::vector<Box> roots = RootBoxes(system);
  stats.initial_boxes = static_cast<std::int64_t>(roots.size());
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
    BoxView view(layout, stack.Push());
    view.set_far_charts(it->far_charts);
    view.share() = 1.0 / static_cast<double>(roots.size());
    std::copy(it->lo.begin(), it->lo.end(), view.lo());
    std::copy(it->hi.begin(), it->hi.end(), view.hi());
    const ChartSystem& chart = charts.Get(it->far_charts);
    InitializeTables(system, chart.equations, chart.magnitudes, view);
  }

  std::vector<double> before_lo(n), before_hi(n);
  double resolved = 0.0;
  stats.termination = Termination::kComplete;
  // Boxes are reduced in place on top of the stack; a bisection pushes one copy.
  while (!stack.empty()) {
    if (options.max_boxes > 0 && stats.processed_boxes >= options.max_boxes) {
      stats.termination = Termination::kBoxLimit;
      break;
    }
    BoxView box(layout, stack.Top());
    ++stats.processed_boxes;
    if (options.progress && stats.processed_boxes % kProgressInterval == 0) {
      options.progress(std::min(1.0, resolved));
    }

    bool empty = false;
    for (;;) {  // Algorithm 3.2: repeat until empty, small, or no longer shrinking
      before_lo.assign(box.lo(), box.lo() + n);
      before_hi.assign(box.hi(), box.hi() + n);
      ++stats.box_reductions;
      if (pruner->Prune(box) == PruneOutcome::kEmpty) {
        empty = true;
        break;
      }
      const double ratio = VolumeRatio(box.lo(), box.hi(), before_lo, before_hi);
      resolved += box.share() * (1.0 - ratio);
      box.share() *= ratio;
      if (box.MaxWidth() < options.sigma || ratio > options.rho) break;
    }
    if (empty) {
      ++stats.empty_boxes;
      resolved += box.share();
      stack.Pop();
      continue;
    }
    if (box.MaxWidth() < options.sigma) {
      ++stats.solution_boxes;
      resolved += box.share();
      SolutionBox solution;
      solution.box = ToBox(box);
      solution.miranda = MirandaHolds(system, box);
      stack.Pop();
      // Newton from the centre (Alg. 3.2, line 13); followed only while it stays near
      // the box, since a root found far away says nothing about this box.
      NewtonOptions newton_options;
      newton_options.max_distance = 8 * solution.box.MaxWidth() + 1e-9;
      NewtonResult newton =
          NewtonSolve(charts.Get(solution.box.far_charts).primary, solution.box.Center(), newton_options);
      solution.verified = solution.miranda || (newton.converged && solution.box.Contains(newton.x));
      if (newton.converged) {
        solution.refined = true;
        solution.refined_point = std::move(newton.x);
        solution.jacobian_rank = newton.jacobian_rank;
        solution.refined_residual = newton.residual;
      }
      stats.verified_boxes += solution.verified;
      result.solution_boxes.push_back(std::move(solution));
      continue;
    }
    // Bisect the widest side: the box becomes its upper half and a copy on top, its
    // lower half, which is processed next.
    int axis = 0;
    for (int i = 1; i < n; ++i) {
      if (box.hi()[i] - box.lo()[i] > box.hi()[axis] - box.lo()[axis]) axis = i;
    }
    const double mid = 0.5 * (box.lo()[axis] + box.hi()[axis]);
    ++stats.bisections;
    box.share() *= 0.5;
    double* lower = stack.Push();  // a push may move the arena: take pointers after it
    double* upper = lower - block;
    std::memcpy(lower, upper, block * sizeof(double));
    BoxView(layout, upper).lo()[axis] = mid;
    BoxView(layout, lower).hi()[axis] = mid;
  }
  if (options.progress && stats.complete()) options.progress(1.0);
  stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace constraint
