#include "constraint/search/miranda.h"

#include <vector>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/max_cardinality_matching.hpp>

namespace constraint {

bool HasMirandaPairing(int m, int n, std::span<const FaceSigns> signs) {
  if (n == 0) return true;
  if (m < n) return false;
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  Graph graph(m + n);  // vertices 0..m-1 equations, m..m+n-1 variables
  for (int k = 0; k < n; ++k) {
    bool any = false;
    for (int j = 0; j < m; ++j) {
      if (signs[j * n + k] != FaceSigns::kNone) {
        boost::add_edge(j, m + k, graph);
        any = true;
      }
    }
    if (!any) return false;  // cheap exit: a variable no equation changes sign across
  }
  std::vector<boost::graph_traits<Graph>::vertex_descriptor> mate(m + n);
  boost::edmonds_maximum_cardinality_matching(graph, &mate[0]);
  return static_cast<int>(boost::matching_size(graph, &mate[0])) == n;
}

}  // namespace constraint
