#include "constraint/search/branch_and_prune.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>

#if CONSTRAINT_HAVE_TBB
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for_each.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>
#endif

#include <fmt/format.h>

#include "constraint/system/angle_chart.h"
#include "constraint/search/composed_pruner.h"
#include "constraint/search/corner_tables.h"
#include "constraint/search/coupling_contractor.h"
#include "constraint/search/krawczyk.h"
#include "constraint/search/krawczyk_contractor.h"
#include "constraint/search/miranda.h"
#include "constraint/search/newton.h"
#include "constraint/search/trapezoid_pruner.h"
#include "corner_kernels.h"

namespace constraint {
namespace {

constexpr std::int64_t kMaxRootBoxes = std::int64_t{1} << 22;
constexpr std::int64_t kProgressInterval = 4096;

// The primary equations in one chart combination, for Newton on solution boxes; built
// the first time a worker needs them, since most combinations never hold one. From the
// layout's dense coefficients where they fit a DenseMultiAffine.
class PrimaryChartCache {
 public:
  PrimaryChartCache(const EquationSystem& system, const CornerTableLayout& layout)
      : system_(system), layout_(layout) {}
  const std::vector<DenseMultiAffine>& Get(Monomial far_charts) {
    auto it = cache_.find(far_charts);
    if (it != cache_.end()) return it->second;
    std::vector<DenseMultiAffine> primary;
    primary.reserve(system_.primary_equations().size());
    for (int j : system_.primary_equations()) {
      const std::span<const int> vars = layout_.variables(j);
      if (static_cast<int>(vars.size()) <= DenseMultiAffine::kMaxDenseVariables) {
        primary.emplace_back(std::vector<int>(vars.begin(), vars.end()),
                             ChartCoefficients(system_, layout_, j, far_charts));
      } else {
        primary.emplace_back(system_.ChartPolynomial(j, far_charts));
      }
    }
    return cache_.emplace(far_charts, std::move(primary)).first->second;
  }

 private:
  const EquationSystem& system_;
  const CornerTableLayout& layout_;
  std::map<Monomial, std::vector<DenseMultiAffine>> cache_;
};

// A stack of fixed-size blocks of doubles in one arena that only grows: after the
// deepest point of the search, pushing allocates and initialises nothing.
class BlockStack {
 public:
  explicit BlockStack(int block) : block_(block) {}
  bool empty() const { return top_ == 0; }
  double* Push() {
    if (!has_room()) Grow();
    top_ += block_;
    return data_.get() + top_ - block_;
  }
  // Whether one more block fits without growing the arena.
  bool has_room() const { return top_ + block_ <= capacity_; }
  // Bytes of the arena now, and after the next growth.
  std::int64_t bytes() const { return static_cast<std::int64_t>(capacity_ * sizeof(double)); }
  std::int64_t grown_bytes() const { return static_cast<std::int64_t>(GrownCapacity() * sizeof(double)); }
  void Grow() {
    const size_t capacity = GrownCapacity();
    auto grown = std::make_unique_for_overwrite<double[]>(capacity);
    if (top_) std::memcpy(grown.get(), data_.get(), top_ * sizeof(double));
    data_ = std::move(grown);
    capacity_ = capacity;
  }
  double* Top() { return data_.get() + top_ - block_; }
  void Pop() { top_ -= block_; }
  size_t size() const { return top_ / block_; }

 private:
  // Doubling, from 64 blocks or 1 MiB, whichever is less (but at least one block).
  size_t GrownCapacity() const {
    const size_t first = std::max(block_, std::min<size_t>(64 * block_, size_t{1} << 17));
    return std::max(2 * capacity_, first);
  }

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
// sign decided only beyond the table's error bound. Run on every solution box, so it
// shares the vectorised kernels of the pruner.
Box ToBox(const BoxView& view);

// The caller's pruner, borrowed for a ComposedPruner (which owns its parts).
class BorrowedPruner final : public Pruner {
 public:
  explicit BorrowedPruner(const Pruner& pruner) : pruner_(pruner) {}
  std::string name() const override { return pruner_.name(); }

 private:
  PruneOutcome DoPrune(BoxView box) const override { return pruner_.Prune(box); }
  const Pruner& pruner_;
};

CONSTRAINT_HOT_CLONES
bool MirandaHolds(const EquationSystem& system, BoxView box) {
  // The couplings are not multi-affine: their rows have no corner tables, and the
  // square system with them is certified by the Krawczyk test instead.
  if (!system.couplings().empty()) return KrawczykProves(system, ToBox(box));
  const std::vector<int>& primary = system.primary_equations();
  const int n = system.num_variables();
  if (static_cast<int>(primary.size()) != n) return false;
  std::vector<FaceSigns> signs(primary.size() * n, FaceSigns::kNone);
  std::array<FaceBounds, CornerTableLayout::kMaxTableVariables> faces;
  std::vector<double> scratch;
  std::vector<bool> paired(n, false);
  for (size_t r = 0; r < primary.size(); ++r) {
    const CornerTable t = box.table(primary[r]);
    *t.updates += kernels::RefreshTable(t, box.lo(), box.hi());
    const double e = box.ErrorBound(primary[r]);
    const int nj = static_cast<int>(t.variables.size());
    scratch.resize(t.size());
    kernels::AllFaceBounds(t.values, nj, faces.data(), scratch.data());
    for (int k = 0; k < nj; ++k) {
      if (!(t.hi[k] > t.lo[k])) continue;
      const FaceBounds& f = faces[k];
      FaceSigns s = FaceSigns::kNone;
      if (f.lo_max + e < 0 && f.hi_min - e > 0) s = FaceSigns::kIncreasing;
      if (f.lo_min - e > 0 && f.hi_max + e < 0) s = FaceSigns::kDecreasing;
      signs[r * n + t.variables[k]] = s;
      if (s != FaceSigns::kNone) paired[t.variables[k]] = true;
    }
  }
  // Most solution boxes fail here, before any matching is tried.
  if (std::find(paired.begin(), paired.end(), false) != paired.end()) return false;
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
      pieces[i] = {{AngleChart::kNear, v.range.lo / v.scale, v.range.hi / v.scale}};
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
  std::string why;
  if (!options.IsValid(&why)) {
    SearchResult result;
    result.summary.termination = Termination::kInvalidOptions;
    result.summary.message = why;
    return result;
  }
  return SolveFrom(system, RootBoxes(system), options, pruner);
}

namespace {

// What every worker shares: read-only once the search starts.
struct SearchContext {
  SearchContext(const EquationSystem& s, const CornerTableLayout& l, const Pruner& p,
                const SolverOptions& o, std::chrono::steady_clock::time_point t)
      : system(s), layout(l), pruner(p), options(o), start(t) {}
  const EquationSystem& system;
  const CornerTableLayout& layout;
  const Pruner& pruner;
  const SolverOptions& options;
  const std::chrono::steady_clock::time_point start;  // of the search, for the time limit
  std::atomic<std::int64_t> processed{0};  // counted only under a box limit
  std::atomic<bool> stopped{false};  // a limit was reached, or the search was cancelled
  std::atomic<bool> cancelled{false};  // stopped by SolverOptions::cancel
  std::atomic<bool> timed_out{false};  // stopped by the time limit
  // Bytes of every worker's stack arena, of the blocks handed between workers and of
  // the solution boxes: counted only under a memory limit.
  std::atomic<std::int64_t> memory{0};
  std::atomic<bool> out_of_memory{false};  // stopped by the memory limit
  std::int64_t solution_bytes = 0;  // the estimate for one solution box
  std::atomic<double> resolved{0.0};
  std::mutex progress_mutex;
  double reported = 0.0;  // the last share reported (under progress_mutex)
};

// Adds `bytes` to the search's memory if that keeps it within the limit (always when
// there is none); otherwise leaves it and returns false.
bool Fits(SearchContext& ctx, std::int64_t bytes) {
  const std::int64_t limit = ctx.options.max_memory_bytes;
  if (limit == 0) return true;
  if (ctx.memory.fetch_add(bytes, std::memory_order_relaxed) + bytes > limit) {
    ctx.memory.fetch_sub(bytes, std::memory_order_relaxed);
    return false;
  }
  return true;
}

void StopOutOfMemory(SearchContext& ctx) {
  ctx.out_of_memory.store(true, std::memory_order_relaxed);
  ctx.stopped.store(true, std::memory_order_relaxed);
}

// Fits, or else the search stops.
bool Reserve(SearchContext& ctx, std::int64_t bytes) {
  if (Fits(ctx, bytes)) return true;
  StopOutOfMemory(ctx);
  return false;
}

void Release(SearchContext& ctx, std::int64_t bytes) {
  if (ctx.options.max_memory_bytes > 0) ctx.memory.fetch_sub(bytes, std::memory_order_relaxed);
}

// A box a stopped search leaves: its bounds, its block (bounds, share, corner tables;
// empty for a root not yet started) and its share of the search's volume.
struct Pending {
  Box box;
  std::vector<double> block;
  double share = 0.0;
};

// Where a search starts: a box, with its block when it has one (a resumed search's).
struct Start {
  const Box* box = nullptr;
  const std::vector<double>* block = nullptr;  // null: a root, whose tables are computed
  double share = 0.0;
};

Pending PendingOf(const Start& start) {
  return {*start.box, start.block ? *start.block : std::vector<double>{}, start.share};
}

// One worker's state: its own stack, counts and solution boxes (merged at the end).
struct Worker {
  Worker(const EquationSystem& system, const CornerTableLayout& layout)
      : stack(layout.block_size()), before_lo(system.num_variables()), before_hi(system.num_variables()),
        primary(system, layout) {}
  BlockStack stack;
  std::vector<double> before_lo, before_hi;
  PrimaryChartCache primary;
  SolverSummary stats;
  std::vector<SolutionBox> solutions;
  std::vector<Pending> unfinished;  // left when a limit or a cancel stopped the search
  std::int64_t unreported_boxes = 0;
  double unreported_resolved = 0.0;  // share of the volume resolved since the last report
};

// Makes room for one more block on w's stack within the memory limit; returns false
// (the search stops) when growing the stack would pass it.
bool MakeRoom(SearchContext& ctx, Worker& w) {
  if (w.stack.has_room()) return true;
  const std::int64_t before = w.stack.bytes();
  if (!Reserve(ctx, w.stack.grown_bytes())) return false;
  w.stack.Grow();
  Release(ctx, before);
  return true;
}

// Takes the box on top of the worker's stack through one step of Algorithm 3.1:
// reduces it (Alg. 3.2) and pops it as empty or as a solution box, or replaces it by
// its two halves (the lower on top). Returns false once the search is cancelled or a
// limit (time, boxes, memory) is reached; the box is then still on the stack,
// unprocessed.
bool ProcessTop(SearchContext& ctx, Worker& w) {
  const int n = ctx.system.num_variables();
  if (ctx.options.cancel.cancelled()) {
    ctx.cancelled.store(true, std::memory_order_relaxed);
    ctx.stopped.store(true, std::memory_order_relaxed);
    return false;
  }
  if (ctx.options.time_limit_s > 0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx.start).count() >=
          ctx.options.time_limit_s) {
    ctx.timed_out.store(true, std::memory_order_relaxed);
    ctx.stopped.store(true, std::memory_order_relaxed);
    return false;
  }
  if (ctx.options.max_boxes > 0) {  // exact count, shared: only when there is a limit
    if (ctx.processed.fetch_add(1, std::memory_order_relaxed) + 1 > ctx.options.max_boxes) {
      ctx.stopped.store(true, std::memory_order_relaxed);
      return false;
    }
  }
  // Room for both halves of a bisection, and for a solution box, before any work: a
  // box stopped here is returned as it is.
  if (ctx.options.max_memory_bytes > 0) {
    if (!MakeRoom(ctx, w)) return false;
    if (ctx.memory.load(std::memory_order_relaxed) + ctx.solution_bytes > ctx.options.max_memory_bytes) {
      StopOutOfMemory(ctx);
      return false;
    }
  }
  // Progress is gathered per worker and published in batches, so that workers do not
  // contend for one cache line on every box. The share is read again under the lock:
  // another worker may have added to it and reported since this one did.
  if (ctx.options.progress && ++w.unreported_boxes == kProgressInterval) {
    w.unreported_boxes = 0;
    ctx.resolved.fetch_add(w.unreported_resolved, std::memory_order_relaxed);
    w.unreported_resolved = 0.0;
    std::unique_lock<std::mutex> lock(ctx.progress_mutex, std::try_to_lock);
    if (lock) {
      const double resolved = std::min(1.0, ctx.resolved.load(std::memory_order_relaxed));
      if (resolved > ctx.reported) {
        ctx.reported = resolved;
        ctx.options.progress(resolved);
      }
    }
  }
  BoxView box(ctx.layout, w.stack.Top());
  ++w.stats.processed_boxes;
  double resolved = 0.0;
  bool empty = false;
  for (;;) {  // Algorithm 3.2: repeat until empty, small, or no longer shrinking
    w.before_lo.assign(box.lo(), box.lo() + n);
    w.before_hi.assign(box.hi(), box.hi() + n);
    ++w.stats.box_reductions;
    if (ctx.pruner.Prune(box) == PruneOutcome::kEmpty) {
      empty = true;
      break;
    }
    const double ratio = VolumeRatio(box.lo(), box.hi(), w.before_lo, w.before_hi);
    resolved += box.share() * (1.0 - ratio);
    box.share() *= ratio;
    // Not `ratio > rho`: a NaN ratio (from a side too wide for its width to be finite)
    // must end the loop too.
    if (box.MaxWidth() < ctx.options.sigma || !(ratio <= ctx.options.rho)) break;
  }
  if (empty || box.MaxWidth() < ctx.options.sigma) resolved += box.share();
  w.unreported_resolved += resolved;
  w.stats.resolved_share += resolved;
  if (empty) {
    ++w.stats.empty_boxes;
    w.stack.Pop();
    return true;
  }
  if (box.MaxWidth() < ctx.options.sigma) {
    ++w.stats.solution_boxes;
    if (ctx.options.max_memory_bytes > 0) {
      ctx.memory.fetch_add(ctx.solution_bytes, std::memory_order_relaxed);
    }
    SolutionBox solution;
    solution.box = ToBox(box);
    if (!ctx.options.verify_solution_boxes) {
      w.stack.Pop();
      w.solutions.push_back(std::move(solution));
      return true;
    }
    solution.miranda = MirandaHolds(ctx.system, box);
    w.stack.Pop();
    // Newton from the centre (Alg. 3.2, line 13); followed only while it stays near
    // the box, since a root found far away says nothing about this box.
    NewtonOptions newton_options;
    newton_options.max_distance = 8 * solution.box.MaxWidth() + 1e-9;
    const std::vector<DenseMultiAffine>& primary = w.primary.Get(solution.box.far_charts);
    const std::vector<double> centre = solution.box.Center();
    NewtonResult newton =
        NewtonSolve(primary, ctx.system, solution.box.far_charts, centre, newton_options);
    solution.verified = solution.miranda || (newton.converged && solution.box.Contains(newton.x));
    if (ctx.options.verify_along_solution_set && !solution.verified && newton.converged &&
        newton.jacobian_rank < n) {
      // On a motion set, Newton lands on the set beside the box: slide along the set
      // towards the centre and try once more from there (the test of §3.3.2).
      NewtonResult again = NewtonSolve(primary, ctx.system, solution.box.far_charts,
                                       StepAlongSolutionSet(primary, newton.x, centre), newton_options);
      if (again.converged && solution.box.Contains(again.x)) {
        solution.verified = true;
        newton = std::move(again);
      }
    }
    if (newton.converged) {
      solution.refined = true;
      solution.refined_point = std::move(newton.x);
      solution.jacobian_rank = newton.jacobian_rank;
      solution.refined_residual = newton.residual;
    }
    w.stats.verified_boxes += solution.verified;
    w.solutions.push_back(std::move(solution));
    return true;
  }
  // Bisect the widest side: the box becomes its upper half and a copy on top, its
  // lower half, which is processed next.
  int axis = 0;
  for (int i = 1; i < n; ++i) {
    if (box.hi()[i] - box.lo()[i] > box.hi()[axis] - box.lo()[axis]) axis = i;
  }
  const double mid = 0.5 * (box.lo()[axis] + box.hi()[axis]);
  ++w.stats.bisections;
  box.share() *= 0.5;
  const int block = ctx.layout.block_size();
  double* lower = w.stack.Push();  // a push may move the arena: take pointers after it
  double* upper = lower - block;
  std::memcpy(lower, upper, block * sizeof(double));
  BoxView(ctx.layout, upper).lo()[axis] = mid;
  BoxView(ctx.layout, lower).hi()[axis] = mid;
  return true;
}

// Writes the block of a start (bounds, share, corner tables) into `block`: a resumed
// box's own, or a root's, whose tables are computed. Done as each is reached, so that
// only the boxes being searched occupy memory.
void InitializeStart(const SearchContext& ctx, const Start& start, double* block) {
  BoxView view(ctx.layout, block);
  if (start.block) {
    std::copy(start.block->begin(), start.block->end(), block);
    view.share() = start.share;
    return;
  }
  const Box& root = *start.box;
  view.set_far_charts(root.far_charts);
  view.share() = start.share;
  std::copy(root.lo.begin(), root.lo.end(), view.lo());
  std::copy(root.hi.begin(), root.hi.end(), view.hi());
  InitializeTables(ctx.system, view);
}

// Moves the boxes of w's stack above `base` into w.unfinished (the search stopped),
// the top first: the order the search would have taken them in.
void KeepUnfinished(const SearchContext& ctx, size_t base, Worker& w) {
  const size_t block = static_cast<size_t>(ctx.layout.block_size());
  while (w.stack.size() > base) {
    double* top = w.stack.Top();
    BoxView view(ctx.layout, top);
    w.unfinished.push_back({ToBox(view), std::vector<double>(top, top + block), view.share()});
    w.stack.Pop();
  }
}

void RunSequential(SearchContext& ctx, const std::vector<Start>& starts, Worker& w) {
  for (size_t r = 0; r < starts.size(); ++r) {
    if (!MakeRoom(ctx, w)) {
      for (size_t k = r; k < starts.size(); ++k) w.unfinished.push_back(PendingOf(starts[k]));
      return;
    }
    InitializeStart(ctx, starts[r], w.stack.Push());
    while (!w.stack.empty()) {
      if (!ProcessTop(ctx, w)) {
        KeepUnfinished(ctx, 0, w);
        for (size_t k = r + 1; k < starts.size(); ++k) w.unfinished.push_back(PendingOf(starts[k]));
        return;
      }
    }
  }
}

#if CONSTRAINT_HAVE_TBB
// A unit of parallel work: a start, or the block of a box handed over by a worker.
struct WorkItem {
  const Start* start = nullptr;
  std::vector<double> block;
};

// Work stealing on oneTBB: each task runs a depth-first search on its worker's own
// stack and hands the upper half of a bisection to the scheduler only while fewer
// boxes wait than there are threads, so boxes stay local (no lock, no allocation)
// except when another thread would otherwise idle.
void RunParallel(SearchContext& ctx, const std::vector<Start>& starts,
                 tbb::enumerable_thread_specific<Worker>& workers) {
  const int block = ctx.layout.block_size();
  const int threads = ctx.options.threads;
  std::vector<WorkItem> items(starts.size());
  for (size_t i = 0; i < starts.size(); ++i) items[i].start = &starts[i];
  std::atomic<int> waiting{static_cast<int>(starts.size())};
  const std::int64_t handed_bytes = static_cast<std::int64_t>(sizeof(WorkItem) + block * sizeof(double));
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for_each(items.begin(), items.end(), [&](WorkItem& item,
                                                           tbb::feeder<WorkItem>& feeder) {
      waiting.fetch_sub(1, std::memory_order_relaxed);
      Worker& w = workers.local();
      if (ctx.stopped.load(std::memory_order_relaxed) || !MakeRoom(ctx, w)) {  // unfinished, as it came
        if (item.start) {
          w.unfinished.push_back(PendingOf(*item.start));
        } else {
          BoxView view(ctx.layout, item.block.data());
          const double share = view.share();
          w.unfinished.push_back({ToBox(view), std::move(item.block), share});
          Release(ctx, handed_bytes);
        }
        return;
      }
      const size_t base = w.stack.size();
      double* top = w.stack.Push();
      if (item.start) {
        InitializeStart(ctx, *item.start, top);
      } else {
        std::memcpy(top, item.block.data(), block * sizeof(double));
        Release(ctx, handed_bytes);
      }
      while (w.stack.size() > base) {
        if (ctx.stopped.load(std::memory_order_relaxed) || !ProcessTop(ctx, w)) {
          KeepUnfinished(ctx, base, w);
          return;
        }
        // After a bisection the two halves are on top: give the upper one away if
        // the scheduler is short of work (and the copy fits in the memory limit).
        if (w.stack.size() >= base + 2 && waiting.load(std::memory_order_relaxed) < 2 * threads &&
            Fits(ctx, handed_bytes)) {
          double* lower = w.stack.Top();
          double* upper = lower - block;
          WorkItem handed;
          handed.block.assign(upper, upper + block);
          std::memcpy(upper, lower, block * sizeof(double));
          w.stack.Pop();
          waiting.fetch_add(1, std::memory_order_relaxed);
          feeder.add(std::move(handed));
        }
      }
    });
  });
}
#endif

// The order of the output boxes: total, since no two boxes of a search are equal.
bool BoxBefore(const Box& a, const Box& b);
bool PendingBefore(const Pending& a, const Pending& b) { return BoxBefore(a.box, b.box); }
bool BoxBefore(const Box& a, const Box& b) {
  if (a.far_charts != b.far_charts) return a.far_charts < b.far_charts;
  if (a.lo != b.lo) return a.lo < b.lo;
  return a.hi < b.hi;
}

// Sorts solution boxes so that the output does not depend on scheduling, on the
// search's threads.
void SortSolutionBoxes(std::vector<SolutionBox>* boxes, int threads) {
  const auto before = [](const SolutionBox& a, const SolutionBox& b) { return BoxBefore(a.box, b.box); };
#if CONSTRAINT_HAVE_TBB
  if (threads > 1) {
    tbb::task_arena(threads).execute([&] { tbb::parallel_sort(boxes->begin(), boxes->end(), before); });
    return;
  }
#endif
  std::sort(boxes->begin(), boxes->end(), before);
}


}  // namespace

std::string MemoryLimitMessage(std::int64_t limit) {
  const double bytes = static_cast<double>(limit);
  const std::string size = bytes >= 0x1p30   ? fmt::format("{:.3g} GiB", bytes / 0x1p30)
                           : bytes >= 0x1p20 ? fmt::format("{:.3g} MiB", bytes / 0x1p20)
                                             : fmt::format("{:.3g} KiB", bytes / 0x1p10);
  return fmt::format("its boxes would have taken more than max_memory_bytes = {} ({})", limit, size);
}

std::string TimeLimitMessage(double limit_s) {
  return fmt::format("the search ran for more than time_limit_s = {:g} s", limit_s);
}

double RemainingTimeLimit(double limit_s, std::chrono::steady_clock::time_point start) {
  if (limit_s == 0) return 0;
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Never 0, which would mean no limit: the smallest positive time stops at the first box.
  return std::max(limit_s - spent, std::numeric_limits<double>::min());
}

// The struct (twice, for the slack of a growing vector) and its three vectors of n
// doubles (bounds and refined point) with their heap headers.
std::int64_t SolutionBoxesBytes(size_t count, int n) {
  const size_t one = 2 * sizeof(SolutionBox) + 3 * (static_cast<size_t>(n) * sizeof(double) + 16);
  return static_cast<std::int64_t>(count * one);
}

// What a stopped search leaves for ResumeSearch (branch_and_prune.h).
class SearchContinuation {
 public:
  const EquationSystem* system = nullptr;  // the system searched
  std::shared_ptr<const CornerTableLayout> layout;
  // Per unfinished box, in SearchResult::unfinished's order: its block (empty for a root
  // not yet started) and its share of the stopped search's volume.
  std::vector<std::vector<double>> blocks;
  std::vector<double> shares;
};

namespace {

// The search of SolveFrom and ResumeSearch from `starts` (boxes valid for `system`).
SearchResult Search(const EquationSystem& system, std::shared_ptr<const CornerTableLayout> layout_ptr,
                    const std::vector<Start>& starts, const SolverOptions& options, const Pruner* pruner,
                    std::chrono::steady_clock::time_point start) {
  SearchResult result;
  SolverSummary& stats = result.summary;
  const TrapezoidPruner default_pruner;
  if (!pruner) pruner = &default_pruner;
  // The couplings are contracted beside the pruner (docs/ARCHITECTURE.md, "Couplings"),
  // and small boxes by Krawczyk's operator when asked.
  std::unique_ptr<ComposedPruner> composed;
  std::vector<std::unique_ptr<Contractor>> contractors = CouplingContractors(system);
  if (options.krawczyk_width > 0) {
    contractors.push_back(std::make_unique<KrawczykContractor>(system, options.krawczyk_width));
  }
  if (!contractors.empty()) {
    composed = std::make_unique<ComposedPruner>(std::make_unique<BorrowedPruner>(*pruner), std::move(contractors));
    pruner = composed.get();
  }
  const int n = system.num_variables();
  const CornerTableLayout& layout = *layout_ptr;
  stats.initial_boxes = static_cast<std::int64_t>(starts.size());

  SearchContext ctx(system, layout, *pruner, options, start);
  ctx.solution_bytes = SolutionBoxesBytes(1, n);
  std::vector<Pending> unfinished;
  bool parallel = options.threads > 1;
#if CONSTRAINT_HAVE_TBB
  if (parallel) {
    tbb::enumerable_thread_specific<Worker> workers([&] { return Worker(system, layout); });
    RunParallel(ctx, starts, workers);
    // The largest worker's boxes are adopted whole and the others appended, so that a
    // large search does not move every box into a new vector.
    Worker* largest = nullptr;
    size_t total = 0;
    for (Worker& w : workers) {
      total += w.solutions.size();
      if (!largest || w.solutions.size() > largest->solutions.size()) largest = &w;
    }
    if (largest) result.solution_boxes = std::move(largest->solutions);
    result.solution_boxes.reserve(total);
    for (Worker& w : workers) {
      stats.AddCounts(w.stats);
      stats.resolved_share += w.stats.resolved_share;
      std::move(w.unfinished.begin(), w.unfinished.end(), std::back_inserter(unfinished));
      if (&w == largest) continue;
      std::move(w.solutions.begin(), w.solutions.end(), std::back_inserter(result.solution_boxes));
    }
    std::sort(unfinished.begin(), unfinished.end(), PendingBefore);
  }
#else
  if (parallel) {
    stats.message = "built without oneTBB: solved on one thread";
    parallel = false;
  }
#endif
  if (!parallel) {
    Worker w(system, layout);
    RunSequential(ctx, starts, w);
    stats.AddCounts(w.stats);
    stats.resolved_share += w.stats.resolved_share;
    result.solution_boxes = std::move(w.solutions);
    unfinished = std::move(w.unfinished);
  }
  if (!unfinished.empty()) {
    auto continuation = std::make_shared<SearchContinuation>();
    continuation->system = &system;
    continuation->layout = std::move(layout_ptr);
    result.unfinished.reserve(unfinished.size());
    for (Pending& p : unfinished) {
      result.unfinished.push_back(std::move(p.box));
      continuation->blocks.push_back(std::move(p.block));
      continuation->shares.push_back(p.share);
    }
    result.continuation = std::move(continuation);
  }
  SortSolutionBoxes(&result.solution_boxes, parallel ? options.threads : 1);
  // Several workers may stop for different reasons: a cancel is the caller's word and
  // comes first, then the limits.
  stats.termination = ctx.cancelled.load()       ? Termination::kCancelled
                      : ctx.out_of_memory.load() ? Termination::kMemoryLimit
                      : ctx.timed_out.load()     ? Termination::kTimeLimit
                      : ctx.stopped.load()       ? Termination::kBoxLimit
                                                 : Termination::kComplete;
  const std::string reason = stats.termination == Termination::kCancelled ? "cancelled"
                             : stats.termination == Termination::kMemoryLimit
                                 ? MemoryLimitMessage(options.max_memory_bytes)
                             : stats.termination == Termination::kTimeLimit
                                 ? TimeLimitMessage(options.time_limit_s)
                                 : "";
  if (!reason.empty()) {
    if (!stats.message.empty()) stats.message += "; ";
    stats.message += reason;
  }
  if (options.progress && stats.complete()) options.progress(1.0);
  stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// A result that reports invalid options; none when they are valid.
std::optional<SearchResult> RefuseInvalid(const SolverOptions& options) {
  std::string why;
  if (options.IsValid(&why)) return std::nullopt;
  SearchResult result;
  result.summary.termination = Termination::kInvalidOptions;
  result.summary.message = why;
  return result;
}

}  // namespace

SearchResult SolveFrom(const EquationSystem& system, const std::vector<Box>& roots,
                       const SolverOptions& options, const Pruner* pruner) {
  if (std::optional<SearchResult> refused = RefuseInvalid(options)) return std::move(*refused);
  const auto start = std::chrono::steady_clock::now();
  const int n = system.num_variables();
  for (const Box& root : roots) {
    if (root.size() != n || root.hi.size() != root.lo.size()) {
      throw std::invalid_argument("SolveFrom: a root box has the wrong number of variables");
    }
    for (int i = 0; i < n; ++i) {
      if (!(root.lo[i] <= root.hi[i])) throw std::invalid_argument("SolveFrom: a root box has lo > hi");
      // Its volume share and bisections would turn to inf and NaN and never end.
      if (!std::isfinite(root.hi[i] - root.lo[i])) {
        throw std::invalid_argument(fmt::format(
            "{}: the range [{}, {}] is too wide: its width is not a finite number",
            system.variables()[i].name, root.lo[i], root.hi[i]));
      }
    }
  }
  std::vector<Start> starts;
  starts.reserve(roots.size());
  for (const Box& root : roots) starts.push_back({&root, nullptr, 1.0 / static_cast<double>(roots.size())});
  return Search(system, std::make_shared<const CornerTableLayout>(system), starts, options, pruner, start);
}

SearchResult ResumeSearch(const EquationSystem& system, const SearchResult& stopped,
                          const SolverOptions& options, const Pruner* pruner) {
  const SearchContinuation* c = stopped.continuation.get();
  if (!c || c->system != &system || c->blocks.size() != stopped.unfinished.size()) {
    return SolveFrom(system, stopped.unfinished, options, pruner);
  }
  if (std::optional<SearchResult> refused = RefuseInvalid(options)) return std::move(*refused);
  const auto start = std::chrono::steady_clock::now();
  // The shares, of the stopped search's volume, become shares of what is left.
  double left = 0.0;
  for (double share : c->shares) left += share;
  const double scale = left > 0.0 ? 1.0 / left : 0.0;
  std::vector<Start> starts;
  starts.reserve(stopped.unfinished.size());
  for (size_t k = 0; k < stopped.unfinished.size(); ++k) {
    const double share = scale > 0.0 ? c->shares[k] * scale : 1.0 / static_cast<double>(c->shares.size());
    starts.push_back({&stopped.unfinished[k], c->blocks[k].empty() ? nullptr : &c->blocks[k], share});
  }
  return Search(system, c->layout, starts, options, pruner, start);
}

}  // namespace constraint
