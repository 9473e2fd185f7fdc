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

// Records, for each vertex reached, the joint (edge index) that reached it.
class TreeRecorder : public boost::default_bfs_visitor {
 public:
  explicit TreeRecorder(std::vector<int>* reached_by) : reached_by_(reached_by) {}
  void tree_edge(Graph::edge_descriptor e, const Graph& g) const {
    (*reached_by_)[boost::target(e, g)] = boost::get(boost::edge_index, g, e);
  }

 private:
  std::vector<int>* reached_by_;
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
  for (int root : root_vertex) {
    boost::breadth_first_search(g, root, boost::visitor(TreeRecorder(&reached_by)));
  }

  // Tree paths: walk up from each vertex to its root.
  std::vector<std::vector<JointStep>> vertex_path(nv);
  std::vector<bool> is_tree(nj, false);
  for (int v = 0; v < nv; ++v) {
    std::vector<JointStep> up;
    for (int at = v; reached_by[at] >= 0;) {
      const int j = reached_by[at];
      is_tree[j] = true;
      const auto [a, b] = graph.Ends(j);
      up.push_back({j, b == at});  // Forward when the joint leads from parent a to child b.
      at = b == at ? a : b;
    }
    vertex_path[v].assign(up.rbegin(), up.rend());
  }

  LoopSet set;
  set.parts = graph.num_components();
  for (int j = 0; j < nj; ++j) {
    if (is_tree[j]) continue;
    const auto [u, v] = graph.Ends(j);
    const std::vector<JointStep>& pu = vertex_path[u];
    const std::vector<JointStep>& pv = vertex_path[v];
    size_t common = 0;
    while (common < pu.size() && common < pv.size() && pu[common] == pv[common]) ++common;
    Loop loop;
    loop.steps.assign(pu.begin() + static_cast<std::ptrdiff_t>(common), pu.end());
    loop.steps.push_back({j, true});
    for (size_t i = pv.size(); i > common; --i) loop.steps.push_back(Inverted(pv[i - 1]));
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
  set.paths.resize(nb);
  set.root.resize(nb);
  set.floating.resize(nb);
  std::vector<int> first_body_of_vertex(nv, -1);
  for (size_t b = 0; b < nb; ++b) {
    const int v = graph.VertexOf(static_cast<int>(b));
    if (first_body_of_vertex[v] < 0) first_body_of_vertex[v] = static_cast<int>(b);
  }
  for (size_t b = 0; b < nb; ++b) {
    const int v = graph.VertexOf(static_cast<int>(b));
    const int part = graph.component()[v];
    set.paths[b] = vertex_path[v];
    set.root[b] = first_body_of_vertex[root_vertex[part]];
    set.floating[b] = !graph.ground() || part != graph.component()[*graph.ground()];
  }
  return set;
}

}  // namespace constraint
