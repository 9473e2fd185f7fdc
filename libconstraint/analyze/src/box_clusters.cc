#include "constraint/analyze/box_clusters.h"

#include <algorithm>
#include <array>
#include <bit>
#include <map>
#include <numbers>
#include <numeric>

#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/box_intersection_d.h>

#ifdef CONSTRAINT_HAVE_TBB
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace constraint {
namespace {

class UnionFind {
 public:
  explicit UnionFind(int size) : parent_(size) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void Join(int a, int b) { parent_[Find(a)] = Find(b); }

 private:
  std::vector<int> parent_;
};

// The components as sorted lists of indices, in order of their smallest member.
std::vector<std::vector<int>> Groups(UnionFind* components, int count) {
  std::map<int, std::vector<int>> groups;
  for (int b = 0; b < count; ++b) groups[components->Find(b)].push_back(b);
  std::vector<std::vector<int>> clusters;
  for (auto& [root, members] : groups) clusters.push_back(std::move(members));
  std::sort(clusters.begin(), clusters.end());
  return clusters;
}

// The axes by how many distinct lower bounds the group's boxes have on them, most first.
// Boxes of a motion set often share one interval on an axis (a joint pinned at 0 or π
// along a branch, 16k boxes of the C5R on one interval).
std::vector<int> AxesBySpread(const std::vector<Box>& boxes, const std::vector<int>& group) {
  const int n = boxes[static_cast<size_t>(group[0])].size();
  std::vector<int> distinct(static_cast<size_t>(n));
  std::vector<double> values(group.size());
  for (int i = 0; i < n; ++i) {
    for (size_t g = 0; g < group.size(); ++g) values[g] = boxes[static_cast<size_t>(group[g])].lo[i];
    std::sort(values.begin(), values.end());
    distinct[static_cast<size_t>(i)] = static_cast<int>(std::unique(values.begin(), values.end()) - values.begin());
  }
  std::vector<int> axes(static_cast<size_t>(n));
  std::iota(axes.begin(), axes.end(), 0);
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return distinct[a] > distinct[b]; });
  return axes;
}

// CGAL sees at most this many axes, the best spread; the callback checks the others.
// Its segment tree recurses once per axis, and on a motion set's σ-boxes (a curve)
// three axes already leave few false pairs: with all seven of the C5R's it took 3× as
// long.
constexpr int kCgalAxes = 3;
// A chart with this many boxes is joined on several threads (a motion set's: 200k boxes
// of the C5R).
constexpr size_t kParallelJoinBoxes = 4096;

// Joins the group's boxes that touch (closed boxes, each widened by `tolerance`).
template <int D>
void JoinTouching(const std::vector<Box>& boxes, const std::vector<int>& group, double tolerance,
                  int threads, UnionFind* components) {
  using CgalBox = CGAL::Box_intersection_d::Box_with_info_d<double, D, int>;
  // CGAL splits on its last dimension first and ends in a scan sorted along dimension 0,
  // which compares every pair of boxes that overlap there: an axis where many boxes
  // share one interval as dimension 0 made it quadratic. So the best spread axis goes to
  // dimension 0, the next to the top, and so on down.
  const std::vector<int> axes = AxesBySpread(boxes, group);
  std::array<int, D> order;  // order[dimension] = axis
  order[0] = axes[0];
  for (int r = 1; r < D; ++r) order[D - r] = axes[static_cast<size_t>(r)];
  const std::vector<int> rest(axes.begin() + D, axes.end());
  const auto touch_elsewhere = [&](int a, int b) {
    const Box& x = boxes[static_cast<size_t>(a)];
    const Box& y = boxes[static_cast<size_t>(b)];
    for (int i : rest) {
      if (!(x.lo[i] <= y.hi[i] + 2 * tolerance && y.lo[i] <= x.hi[i] + 2 * tolerance)) return false;
    }
    return true;
  };
  std::vector<CgalBox> cgal;
  cgal.reserve(group.size());
  double lo[D], hi[D];
  for (int index : group) {
    for (int d = 0; d < D; ++d) {
      lo[d] = boxes[static_cast<size_t>(index)].lo[order[d]] - tolerance;
      hi[d] = boxes[static_cast<size_t>(index)].hi[order[d]] + tolerance;
    }
    cgal.emplace_back(lo, hi, index);
  }
#ifdef CONSTRAINT_HAVE_TBB
  if (threads > 1 && group.size() >= kParallelJoinBoxes) {
    // CGAL reports pairs from several threads at once: each thread joins into its own
    // union-find over the group, and the threads' joins are merged afterwards.
    std::vector<int> local(boxes.size(), -1);  // box index -> its place in the group
    for (size_t g = 0; g < group.size(); ++g) local[static_cast<size_t>(group[g])] = static_cast<int>(g);
    const int size = static_cast<int>(group.size());
    tbb::enumerable_thread_specific<UnionFind> joins([size] { return UnionFind(size); });
    tbb::task_arena(threads).execute([&] {
      CGAL::box_self_intersection_d<CGAL::Parallel_tag>(
          cgal.begin(), cgal.end(), [&](const CgalBox& a, const CgalBox& b) {
            if (touch_elsewhere(a.info(), b.info())) joins.local().Join(local[a.info()], local[b.info()]);
          });
    });
    for (UnionFind& j : joins) {
      for (int g = 0; g < size; ++g) components->Join(group[g], group[j.Find(g)]);
    }
    return;
  }
#endif
  (void)threads;
  CGAL::box_self_intersection_d(cgal.begin(), cgal.end(), [&](const CgalBox& a, const CgalBox& b) {
    if (touch_elsewhere(a.info(), b.info())) components->Join(a.info(), b.info());
  });
}

}  // namespace

std::vector<std::vector<int>> TouchingClusters(const std::vector<Box>& boxes, double tolerance,
                                               int threads) {
  const int count = static_cast<int>(boxes.size());
  if (count == 0) return {};
  UnionFind components(count);
  std::map<Monomial, std::vector<int>> by_chart;
  for (int b = 0; b < count; ++b) by_chart[boxes[b].far_charts].push_back(b);
  std::vector<const std::vector<int>*> groups;
  for (const auto& [charts, group] : by_chart) {
    if (group.size() >= 2) groups.push_back(&group);
  }
  // Largest first, so that a parallel run does not end on the largest chart alone.
  std::sort(groups.begin(), groups.end(), [](const auto* a, const auto* b) { return a->size() > b->size(); });
  const int n = boxes[0].size();
  // A chart's joins touch only its own boxes' entries of `components`, so charts can
  // be joined at once.
  auto join = [&](const std::vector<int>& group) {
    if (n == 1) JoinTouching<1>(boxes, group, tolerance, threads, &components);
    else if (n == 2) JoinTouching<2>(boxes, group, tolerance, threads, &components);
    else JoinTouching<kCgalAxes>(boxes, group, tolerance, threads, &components);
  };
#ifdef CONSTRAINT_HAVE_TBB
  if (threads > 1 && groups.size() > 1) {
    tbb::task_arena(threads).execute([&] {
      tbb::parallel_for(size_t{0}, groups.size(), [&](size_t g) { join(*groups[g]); });
    });
    return Groups(&components, count);
  }
#endif
  (void)threads;
  for (const std::vector<int>* group : groups) join(*group);
  return Groups(&components, count);
}

std::vector<std::vector<int>> TouchingClustersAcrossCharts(const std::vector<Box>& boxes,
                                                           Monomial angles, double tolerance,
                                                           int threads) {
  const int count = static_cast<int>(boxes.size());
  if (count == 0) return {};
  // A box on a chart's edge gets a flat copy on the matching edge of the other chart.
  std::vector<Box> extended(boxes);
  std::vector<int> original(count);
  std::iota(original.begin(), original.end(), 0);
  for (int b = 0; b < count; ++b) {
    for (Monomial m = angles; m != 0; m &= m - 1) {
      const int i = std::countr_zero(m);
      for (const double edge : {1.0, -1.0}) {
        const bool on_edge = edge > 0 ? boxes[b].hi[i] >= edge - tolerance
                                      : boxes[b].lo[i] <= edge + tolerance;
        if (!on_edge) continue;
        Box face = boxes[b];
        face.far_charts ^= Monomial{1} << i;
        face.lo[i] = face.hi[i] = -edge;
        extended.push_back(std::move(face));
        original.push_back(b);
      }
    }
  }
  UnionFind components(count);
  for (const std::vector<int>& cluster : TouchingClusters(extended, tolerance, threads)) {
    for (int member : cluster) components.Join(original[member], original[cluster[0]]);
  }
  return Groups(&components, count);
}

}  // namespace constraint
