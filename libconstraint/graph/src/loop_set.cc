#include "constraint/graph/loop_set.h"

#include <algorithm>
#include <map>
#include <optional>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/breadth_first_search.hpp>

namespace constraint {
namespace {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                    boost::property<boost::edge_index_t, int>>;

// Records, for each vertex reached, the joint (edge index) that reached it, and the
// order in which vertices are discovered.
class TreeRecorder : public boost::default_bfs_visitor {
 public:
  TreeRecorder(std::vector<int>* reached_by, std::vector<int>* order)
      : reached_by_(reached_by), order_(order) {}
  void tree_edge(Graph::edge_descriptor e, const Graph& g) const {
    (*reached_by_)[boost::target(e, g)] = boost::get(boost::edge_index, g, e);
  }
  void discover_vertex(Graph::vertex_descriptor v, const Graph&) const {
    order_->push_back(static_cast<int>(v));
  }

 private:
  std::vector<int>* reached_by_;
  std::vector<int>* order_;
};

JointStep Inverted(JointStep s) { return {s.joint, !s.forward}; }

// The cycle formed by a set of joints in which every vertex has degree 0 or 2 and that
// is connected; nothing otherwise (the composition of two loops may split in two).
std::optional<Loop> CycleOf(const std::vector<int>& joints, const ConstraintGraph& graph) {
  if (joints.empty()) return std::nullopt;
  std::map<int, int> degree;
  for (int j : joints) {
    ++degree[graph.Ends(j).first];
    ++degree[graph.Ends(j).second];
  }
  for (const auto& [v, d] : degree) {
    if (d != 2) return std::nullopt;
  }
  Loop loop;
  loop.redundant = true;
  std::vector<bool> used(joints.size(), false);
  int at = graph.Ends(joints[0]).first;
  for (size_t n = 0; n < joints.size(); ++n) {
    bool moved = false;
    for (size_t i = 0; i < joints.size() && !moved; ++i) {
      if (used[i]) continue;
      const auto [a, b] = graph.Ends(joints[i]);
      if (a != at && b != at) continue;
      used[i] = true;
      loop.steps.push_back({joints[i], a == at});
      at = a == at ? b : a;
      moved = true;
    }
    if (!moved) return std::nullopt;  // Not connected: two cycles.
  }
  return loop;
}

std::vector<int> SortedJoints(const Loop& loop) {
  std::vector<int> joints;
  for (const JointStep& s : loop.steps) joints.push_back(s.joint);
  std::sort(joints.begin(), joints.end());
  return joints;
}

}  // namespace

LoopSet FindLoops(const Assembly& assembly, const ConstraintGraph& graph,
                  const LoopOptions& options) {
  const int nv = graph.num_vertices();
  const int nj = graph.num_edges();
  Graph g(nv);
  for (int j = 0; j < nj; ++j) boost::add_edge(graph.Ends(j).first, graph.Ends(j).second, j, g);

  // A breadth-first tree per part, rooted at the ground or at the part's first body.
  std::vector<int> reached_by(nv, -1);
  std::vector<int> root_vertex(graph.num_components(), -1);
  if (graph.ground()) root_vertex[graph.component()[*graph.ground()]] = *graph.ground();
  for (size_t b = 0; b < assembly.bodies().size(); ++b) {
    const int v = graph.VertexOf(static_cast<int>(b));
    if (root_vertex[graph.component()[v]] < 0) root_vertex[graph.component()[v]] = v;
  }
  std::vector<int> order;  // vertices, each after its parent
  for (int root : root_vertex) {
    boost::breadth_first_search(g, root, boost::visitor(TreeRecorder(&reached_by, &order)));
  }
  // Each vertex's tree step from its parent, parent and depth.
  std::vector<JointStep> step_of(nv, JointStep{-1, true});
  std::vector<int> parent_vertex(nv, -1), depth(nv, 0);
  std::vector<bool> is_tree(nj, false);
  for (int v : order) {
    const int j = reached_by[v];
    if (j < 0) continue;
    is_tree[j] = true;
    const auto [a, b] = graph.Ends(j);
    step_of[v] = {j, b == v};  // forward when the joint leads from parent a to child b
    parent_vertex[v] = b == v ? a : b;
    depth[v] = depth[parent_vertex[v]] + 1;
  }

  LoopSet set;
  set.parts = graph.num_components();
  // One fundamental cycle per joint outside the tree: up from u to the common ancestor,
  // the joint, then down to v (up from v, reversed).
  for (int j = 0; j < nj; ++j) {
    if (is_tree[j]) continue;
    int u = graph.Ends(j).first, v = graph.Ends(j).second;
    std::vector<JointStep> up_u, up_v;  // from u (v) towards the ancestor
    while (depth[u] > depth[v]) up_u.push_back(step_of[u]), u = parent_vertex[u];
    while (depth[v] > depth[u]) up_v.push_back(step_of[v]), v = parent_vertex[v];
    while (u != v) {
      up_u.push_back(step_of[u]), u = parent_vertex[u];
      up_v.push_back(step_of[v]), v = parent_vertex[v];
    }
    Loop loop;
    for (auto it = up_u.rbegin(); it != up_u.rend(); ++it) loop.steps.push_back(*it);
    loop.steps.push_back({j, true});
    for (const JointStep& s : up_v) loop.steps.push_back(Inverted(s));
    set.loops.push_back(std::move(loop));
  }
  set.independent = static_cast<int>(set.loops.size());

  if (options.redundant_loops) {
    std::vector<std::vector<int>> seen;
    for (int i = 0; i < set.independent; ++i) seen.push_back(SortedJoints(set.loops[i]));
    for (int i = 0; i < set.independent; ++i) {
      for (int k = i + 1; k < set.independent; ++k) {
        std::vector<int> shared, composed;
        std::set_intersection(seen[i].begin(), seen[i].end(), seen[k].begin(), seen[k].end(),
                              std::back_inserter(shared));
        if (shared.empty()) continue;
        std::set_symmetric_difference(seen[i].begin(), seen[i].end(), seen[k].begin(),
                                      seen[k].end(), std::back_inserter(composed));
        if (std::find(seen.begin(), seen.end(), composed) != seen.end()) continue;
        if (std::optional<Loop> cycle = CycleOf(composed, graph)) {
          seen.push_back(composed);
          set.loops.push_back(std::move(*cycle));
        }
      }
    }
  }

  set.in_loop.assign(nj, false);
  for (int i = 0; i < set.independent; ++i) {
    for (const JointStep& s : set.loops[i].steps) set.in_loop[s.joint] = true;
  }
  const size_t nb = assembly.bodies().size();
  set.tree_step.assign(nb, JointStep{-1, true});
  set.parent.assign(nb, -1);
  set.root.resize(nb);
  set.floating.resize(nb);
  std::vector<int> first_body_of_vertex(nv, -1);
  std::vector<std::vector<int>> bodies_of_vertex(nv);
  for (size_t b = 0; b < nb; ++b) {
    const int v = graph.VertexOf(static_cast<int>(b));
    if (first_body_of_vertex[v] < 0) first_body_of_vertex[v] = static_cast<int>(b);
    bodies_of_vertex[v].push_back(static_cast<int>(b));
  }
  for (size_t b = 0; b < nb; ++b) {
    const int v = graph.VertexOf(static_cast<int>(b));
    const int part = graph.component()[v];
    set.tree_step[b] = step_of[v];
    if (parent_vertex[v] >= 0) set.parent[b] = first_body_of_vertex[parent_vertex[v]];
    set.root[b] = first_body_of_vertex[root_vertex[part]];
    set.floating[b] = !graph.ground() || part != graph.component()[*graph.ground()];
  }
  for (int v : order) {
    for (int b : bodies_of_vertex[v]) set.tree_order.push_back(b);
  }
  return set;
}

std::vector<JointStep> LoopSet::PathTo(int body) const {
  std::vector<JointStep> path;
  for (int b = body; b >= 0 && tree_step[static_cast<size_t>(b)].joint >= 0; b = parent[static_cast<size_t>(b)]) {
    path.push_back(tree_step[static_cast<size_t>(b)]);
  }
  return {path.rbegin(), path.rend()};
}

}  // namespace constraint
