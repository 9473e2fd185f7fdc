#ifndef CONSTRAINT_GRAPH_ASSEMBLY_PARTS_H_
#define CONSTRAINT_GRAPH_ASSEMBLY_PARTS_H_

#include <vector>

#include "constraint/graph/loop_set.h"
#include "constraint/model/assembly.h"

namespace constraint {

/// An assembly split into independent parts (docs/ARCHITECTURE.md, "Assembly
/// decomposition"): sets of joints whose unknown variables no other part shares, so
/// that each part's configurations can be found on their own and the assembly's are
/// every combination of them.
///
/// A loop part is the loops that share an unknown (a variable that is not driven; a
/// fixed joint or a driven variable is a constant and couples nothing), with every joint
/// on them. A tree part is one joint on no loop with a variable that is not driven: it
/// closes nothing, so any value of it is a configuration and no search is needed.
/// A coupling joins the parts of its two joints into one (a joint of no part, every
/// variable driven, joins none): parts of loops and their coupling equations, or tree
/// joints whose coupled values follow by substitution.
struct AssemblyParts {
  struct Part {
    std::vector<int> joints;  ///< Sorted joint indices.
    bool on_loops = false;    ///< A loop part (else joints on no loop: one, or coupled ones).
    std::vector<int> couplings;  ///< Indices of the couplings within the part, sorted.
  };
  std::vector<Part> parts;         ///< Loop parts first (in order of their first loop or joint).
  /// Per joint: its part, or -1 (on no loop, nothing to find). A constant joint on loops
  /// of several parts is in each part's `joints`, and here the first one's.
  std::vector<int> part_of_joint;
};

/// Splits by the independent loops of `loops` (FindLoops on the assembly's graph).
AssemblyParts SplitIntoParts(const Assembly& assembly, const LoopSet& loops);

}  // namespace constraint

#endif  // CONSTRAINT_GRAPH_ASSEMBLY_PARTS_H_
