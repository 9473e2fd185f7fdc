#include "constraint/graph/constraint_graph.h"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/connected_components.hpp>

namespace constraint {

ConstraintGraph::ConstraintGraph(const Assembly& assembly) {
  const std::vector<Body>& bodies = assembly.bodies();
  vertex_of_body_.assign(bodies.size(), -1);
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (!bodies[b].fixed) continue;
    if (!ground_) ground_ = num_vertices_++;
    vertex_of_body_[b] = *ground_;
  }
  for (size_t b = 0; b < bodies.size(); ++b) {
    if (vertex_of_body_[b] < 0) vertex_of_body_[b] = num_vertices_++;
  }
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  Graph graph(num_vertices_);
  for (size_t j = 0; j < assembly.joints().size(); ++j) {
    const int a = vertex_of_body_[assembly.BodyA(static_cast<int>(j))];
    const int b = vertex_of_body_[assembly.BodyB(static_cast<int>(j))];
    edge_ends_.emplace_back(a, b);
    boost::add_edge(a, b, graph);
  }
  std::vector<int> raw(num_vertices_);
  num_components_ = static_cast<int>(boost::connected_components(graph, raw.data()));
  // Number the parts by first appearance, so the ground's part (vertex 0) is part 0.
  std::vector<int> renumber(num_components_, -1);
  int next = 0;
  component_.resize(num_vertices_);
  for (int v = 0; v < num_vertices_; ++v) {
    if (renumber[raw[v]] < 0) renumber[raw[v]] = next++;
    component_[v] = renumber[raw[v]];
  }
}

}  // namespace constraint
