#ifndef CONSTRAINT_GRAPH_CONSTRAINT_GRAPH_H_
#define CONSTRAINT_GRAPH_CONSTRAINT_GRAPH_H_

#include <optional>
#include <vector>

#include "constraint/model/assembly.h"

namespace constraint {

/// The constraint graph of an assembly: vertices are bodies, with all fixed bodies
/// merged into one ground vertex; edges are joints (a joint between two fixed bodies is
/// a self-loop on the ground). Built with Boost.Graph; exposes plain indices.
class ConstraintGraph {
 public:
  explicit ConstraintGraph(const Assembly& assembly);

  int num_vertices() const { return num_vertices_; }
  int num_edges() const { return static_cast<int>(edge_ends_.size()); }
  /// The vertex of a body.
  int VertexOf(int body) const { return vertex_of_body_[body]; }
  /// The ground vertex, if any body is fixed.
  std::optional<int> ground() const { return ground_; }
  /// Vertices of joint j: (vertex of body_a, vertex of body_b).
  std::pair<int, int> Ends(int j) const { return edge_ends_[j]; }
  /// Connected component of each vertex (0…num_components−1; the ground's is 0).
  const std::vector<int>& component() const { return component_; }
  int num_components() const { return num_components_; }

 private:
  int num_vertices_ = 0;
  std::vector<int> vertex_of_body_;
  std::optional<int> ground_;
  std::vector<std::pair<int, int>> edge_ends_;
  std::vector<int> component_;
  int num_components_ = 0;
};

}  // namespace constraint

#endif  // CONSTRAINT_GRAPH_CONSTRAINT_GRAPH_H_
