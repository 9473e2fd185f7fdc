#include "constraint/analyze/box_clusters.h"

#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace constraint {
namespace {

Box MakeBox(std::vector<double> lo, std::vector<double> hi, Monomial charts = 0) {
  return Box{std::move(lo), std::move(hi), charts};
}

// The clusters by comparing every pair (boxes of one chart only touch each other).
std::vector<std::vector<int>> BruteForceClusters(const std::vector<Box>& boxes) {
  std::vector<int> parent(boxes.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (size_t a = 0; a < boxes.size(); ++a) {
    for (size_t b = a + 1; b < boxes.size(); ++b) {
      bool touch = boxes[a].far_charts == boxes[b].far_charts;
      for (int i = 0; i < boxes[a].size(); ++i) {
        touch = touch && boxes[a].lo[i] <= boxes[b].hi[i] && boxes[b].lo[i] <= boxes[a].hi[i];
      }
      if (touch) parent[find(static_cast<int>(a))] = find(static_cast<int>(b));
    }
  }
  std::vector<std::vector<int>> by_root(boxes.size());
  for (size_t b = 0; b < boxes.size(); ++b) {
    by_root[static_cast<size_t>(find(static_cast<int>(b)))].push_back(static_cast<int>(b));
  }
  std::vector<std::vector<int>> clusters;
  for (std::vector<int>& members : by_root) {
    if (!members.empty()) clusters.push_back(std::move(members));
  }
  std::sort(clusters.begin(), clusters.end());
  return clusters;
}

TEST(BoxClustersTest, ChainsOfTouchingBoxesAreOneCluster) {
  std::vector<Box> boxes;
  for (int i = 0; i < 5; ++i) boxes.push_back(MakeBox({i * 1.0, 0, 0}, {i + 1.0, 1, 1}));  // faces shared
  boxes.push_back(MakeBox({10, 0, 0}, {11, 1, 1}));           // apart
  boxes.push_back(MakeBox({5, 1, 1}, {6, 2, 2}));             // touches box 4 at a corner
  boxes.push_back(MakeBox({0, 0, 0}, {1, 1, 1}, /*charts=*/1));  // same place, other chart
  const auto clusters = TouchingClusters(boxes, 0.0);
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0], (std::vector<int>{0, 1, 2, 3, 4, 6}));
  EXPECT_EQ(clusters[1], (std::vector<int>{5}));
  EXPECT_EQ(clusters[2], (std::vector<int>{7}));
}

TEST(BoxClustersTest, ToleranceBridgesSmallGaps) {
  const std::vector<Box> boxes = {MakeBox({0, 0}, {1, 1}), MakeBox({1.001, 0}, {2, 1})};
  EXPECT_EQ(TouchingClusters(boxes, 0.0).size(), 2u);
  EXPECT_EQ(TouchingClusters(boxes, 0.001).size(), 1u);
}

TEST(BoxClustersTest, ManyVariablesUseTheSweep) {
  std::vector<Box> boxes;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> lo(20, 0.0), hi(20, 1.0);
    lo[5] = 2.0 * i;
    hi[5] = 2.0 * i + (i == 0 ? 2.0 : 1.0);  // box 0 reaches box 1; box 2 is apart
    boxes.push_back(MakeBox(lo, hi));
  }
  const auto clusters = TouchingClusters(boxes, 0.0);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0], (std::vector<int>{0, 1}));
}

TEST(BoxClustersTest, ChartEdgesMeetAcrossCharts) {
  // θ = π/2 is t = 1 in the near chart and t' = -1 in the far one; θ = -π/2 is t = -1
  // near and t' = 1 far. Variable 1 is a length.
  const std::vector<Box> boxes = {
      MakeBox({0.9, 0.0}, {1.0, 0.1}, 0),     // near, on t = 1
      MakeBox({-1.0, 0.05}, {-0.9, 0.2}, 1),  // far, on t' = -1, overlapping in d
      MakeBox({0.9, 0.0}, {1.0, 0.1}, 1),     // far, on t' = 1 ...
      MakeBox({-1.0, 0.0}, {-0.95, 0.1}, 0),  // ... meets near t = -1
      MakeBox({-1.0, 5.0}, {-0.9, 5.1}, 1),   // far edge, but d far away
  };
  const auto clusters = TouchingClustersAcrossCharts(boxes, /*angles=*/1, 0.0);
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(clusters[1], (std::vector<int>{2, 3}));
  EXPECT_EQ(clusters[2], (std::vector<int>{4}));
}

TEST(BoxClustersTest, SharedIntervalsGiveTheBruteForceClusters) {
  // Boxes of a motion set often share one interval on an axis (a joint pinned along a
  // branch); the clustering reorders the axes for CGAL because of them. The clusters
  // must be those of comparing every pair.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> cell(0, 9);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + trial % 4;
    const int pinned = trial % n;  // this axis is one interval for most boxes
    std::vector<Box> boxes;
    for (int b = 0; b < 300; ++b) {
      std::vector<double> lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        lo[i] = cell(rng);
        hi[i] = lo[i] + 1.0;
      }
      if (b % 4 != 0) {
        lo[pinned] = 3.0;
        hi[pinned] = 3.0 + 1e-12;
      }
      boxes.push_back(MakeBox(lo, hi));
    }
    const std::vector<std::vector<int>> expected = BruteForceClusters(boxes);
    ASSERT_GT(expected.size(), 10u) << "trial " << trial;  // a real partition to reproduce
    EXPECT_EQ(TouchingClusters(boxes, 0.0), expected) << "trial " << trial;
  }
}

// On two threads the charts are joined at once: the clusters are the same, and those of
// comparing every pair.
TEST(BoxClustersTest, ChartsJoinedInParallelGiveTheSameClusters) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> cell(0, 6), chart(0, 7);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 3 + trial % 3;
    std::vector<Box> boxes;
    for (int b = 0; b < 400; ++b) {
      std::vector<double> lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        lo[i] = cell(rng);
        hi[i] = lo[i] + 1.0;
      }
      boxes.push_back(MakeBox(lo, hi, static_cast<Monomial>(chart(rng))));
    }
    const std::vector<std::vector<int>> expected = BruteForceClusters(boxes);
    ASSERT_GT(expected.size(), 8u) << "trial " << trial;
    EXPECT_EQ(TouchingClusters(boxes, 0.0, 1), expected) << "trial " << trial;
    EXPECT_EQ(TouchingClusters(boxes, 0.0, 2), expected) << "trial " << trial;
  }
}

// A chart of thousands of boxes (a motion set's), on one thread and on two: the
// clusters are those of comparing every pair.
TEST(BoxClustersTest, OneLargeChartGivesTheBruteForceClusters) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> cell(0, 15);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 2; ++trial) {
    const int n = 3 + trial;
    std::vector<Box> boxes;
    for (int b = 0; b < 6000; ++b) {
      std::vector<double> lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        lo[i] = 2.0 * cell(rng);  // a unit box, or one that reaches the next cell's
        hi[i] = lo[i] + (unit(rng) < 0.3 ? 2.0 : 1.0);
      }
      boxes.push_back(MakeBox(lo, hi));
    }
    const std::vector<std::vector<int>> expected = BruteForceClusters(boxes);
    ASSERT_GT(expected.size(), 100u) << "trial " << trial;
    EXPECT_EQ(TouchingClusters(boxes, 0.0, 2), expected) << "trial " << trial;
    EXPECT_EQ(TouchingClusters(boxes, 0.0, 1), expected) << "trial " << trial;
  }
}

}  // namespace
}  // namespace constraint
