#ifndef CONSTRAINT_GRAPH_LOOP_SET_H_
#define CONSTRAINT_GRAPH_LOOP_SET_H_

#include <vector>

#include "constraint/graph/constraint_graph.h"
#include "constraint/model/assembly.h"

namespace constraint {

/// A joint traversed from body_a to body_b (`forward`) or back, which contributes
/// the inverse of its relative transform.
struct JointStep {
  int joint = -1;
  bool forward = true;
  bool operator==(const JointStep&) const = default;
};

/// A closed chain of joint steps whose relative transforms multiply to the identity.
struct Loop {
  std::vector<JointStep> steps;
  /// Composed of fundamental loops (thesis §5.3): implied by them, so redundant.
  bool redundant = false;
};

struct LoopOptions {
  /// Add the compositions of every two fundamental loops that share a joint, when the
  /// composition is a single cycle (thesis §5.3).
  bool redundant_loops = false;
};

/// The loops of an assembly: a breadth-first spanning tree of each connected part of
/// the constraint graph (from the ground, or from the part's first body when it has no
/// fixed body) and one fundamental cycle per joint outside the tree — the independent
/// loops (thesis §4.5); then, as options ask, redundant ones. Breadth-first search
/// keeps the fundamental cycles short, which keeps equations in few variables.
struct LoopSet {
  std::vector<Loop> loops;   ///< The independent loops first, then the redundant ones.
  int independent = 0;       ///< How many of `loops` are independent.
  /// Per body: the joint step of the spanning tree that reaches it from `parent`
  /// (joint -1 for a part's root and for every fixed body). A body's pose is its
  /// parent's times the step's transform (a root's is the identity, or its placement).
  std::vector<JointStep> tree_step;
  /// Per body: the body its tree step leads from, -1 when it has none.
  std::vector<int> parent;
  /// Every body, each after its parent (breadth-first).
  std::vector<int> tree_order;
  /// Per body: the body its pose is relative to (a fixed body for the grounded part).
  std::vector<int> root;
  /// Per body: it is in a part with no fixed body (free-floating; poses are relative).
  std::vector<bool> floating;
  /// Per joint: it lies on some loop (its variables are unknowns of the equations).
  std::vector<bool> in_loop;
  int parts = 0;  ///< Connected parts of the graph.

  /// The tree path from the part's root to `body`: the product of its steps' transforms
  /// is the body's pose relative to the root. O(depth); poses of every body are better
  /// taken along tree_order.
  std::vector<JointStep> PathTo(int body) const;
};

LoopSet FindLoops(const Assembly& assembly, const ConstraintGraph& graph,
                  const LoopOptions& options = {});

}  // namespace constraint

#endif  // CONSTRAINT_GRAPH_LOOP_SET_H_
