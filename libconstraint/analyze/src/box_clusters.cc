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

// The axes in the order CGAL should see them. Its segment tree splits on the last
// dimension first and ends in a scan sorted along dimension 0, which compares every
// pair of boxes that overlap there. Boxes of a motion set often share one interval
// on an axis (a joint pinned at 0 or π along a branch, 16k boxes of the C5R on one
// interval): as dimension 0 that made the scan quadratic. So the axis with the most
// distinct lower bounds goes to dimension 0, the next to the top, and so on down.
template <int D>
std::array<int, D> AxisOrder(const std::vector<Box>& boxes, const std::vector<int>& group) {
  std::array<int, D> distinct{};
  std::vector<double> values(group.size());
  for (int i = 0; i < D; ++i) {
    for (size_t g = 0; g < group.size(); ++g) values[g] = boxes[group[g]].lo[i];
    std::sort(values.begin(), values.end());
    distinct[i] = static_cast<int>(std::unique(values.begin(), values.end()) - values.begin());
  }
  std::array<int, D> by_spread;
  std::iota(by_spread.begin(), by_spread.end(), 0);
  std::stable_sort(by_spread.begin(), by_spread.end(),
                   [&](int a, int b) { return distinct[a] > distinct[b]; });
  std::array<int, D> order;  // order[dimension] = axis
  order[0] = by_spread[0];
  for (int r = 1; r < D; ++r) order[D - r] = by_spread[r];
  return order;
}

template <int D>
void JoinTouching(const std::vector<Box>& boxes, const std::vector<int>& group, double tolerance,
                  UnionFind* components) {
  using CgalBox = CGAL::Box_intersection_d::Box_with_info_d<double, D, int>;
  const std::array<int, D> order = AxisOrder<D>(boxes, group);
  std::vector<CgalBox> cgal;
  cgal.reserve(group.size());
  double lo[D], hi[D];
  for (int index : group) {
    for (int d = 0; d < D; ++d) {
      lo[d] = boxes[index].lo[order[d]] - tolerance;
      hi[d] = boxes[index].hi[order[d]] + tolerance;
    }
    cgal.emplace_back(lo, hi, index);
  }
  CGAL::box_self_intersection_d(cgal.begin(), cgal.end(), [&](const CgalBox& a, const CgalBox& b) {
    components->Join(a.info(), b.info());
  });
}

// For more variables than the instantiated dimensions: a sweep along axis 0.
void JoinTouchingBySweep(const std::vector<Box>& boxes, std::vector<int> group, double tolerance,
                         UnionFind* components) {
  std::sort(group.begin(), group.end(), [&](int a, int b) { return boxes[a].lo[0] < boxes[b].lo[0]; });
  for (size_t p = 0; p < group.size(); ++p) {
    const Box& a = boxes[group[p]];
    for (size_t q = p + 1; q < group.size(); ++q) {
      const Box& b = boxes[group[q]];
      if (b.lo[0] > a.hi[0] + 2 * tolerance) break;
      bool touch = true;
      for (int i = 1; i < a.size() && touch; ++i) {
        touch = b.lo[i] <= a.hi[i] + 2 * tolerance && a.lo[i] <= b.hi[i] + 2 * tolerance;
      }
      if (touch) components->Join(group[p], group[q]);
    }
  }
}

template <int D>
bool Dispatch(int n, const std::vector<Box>& boxes, const std::vector<int>& group, double tolerance,
              UnionFind* components) {
  if constexpr (D > 16) {
    return false;
  } else {
    if (n == D) {
      JoinTouching<D>(boxes, group, tolerance, components);
      return true;
    }
    return Dispatch<D + 1>(n, boxes, group, tolerance, components);
  }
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
    if (!Dispatch<1>(n, boxes, group, tolerance, &components)) {
      JoinTouchingBySweep(boxes, group, tolerance, &components);
    }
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
