#ifndef CONSTRAINT_FORMULATE_ASSEMBLY_CLOSURE_H_
#define CONSTRAINT_FORMULATE_ASSEMBLY_CLOSURE_H_

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraint/formulate/cyclic_permutation.h"
#include "constraint/graph/loop_set.h"
#include "constraint/model/assembly.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// Formulation choices for an assembly (thesis ch. 5).
struct AssemblyFormulationOptions {
  bool redundant_equation = true;  ///< The ε component of each loop (§5.1).
  bool redundant_loops = false;    ///< Compositions of overlapping loops (§5.3).
  CyclicPermutations cyclic_permutations = CyclicPermutations::kNone;  ///< §5.2.
};

/// What a joint variable is in a formulation.
enum class VariableRole {
  kUnknown,  ///< On a loop: a variable of the equation system.
  kDriven,   ///< Given a value: enters the loops as a constant.
  kFree,     ///< On no loop (a branch hanging off the loops): unconstrained, not searched.
};

/// One variable of one joint, in joint order.
struct JointVariableInfo {
  std::string name;  ///< "<joint>.<suffix>".
  int joint = -1;
  int index = 0;     ///< Within JointVariables(type).
  VariableKind kind = VariableKind::kAngle;
  VariableRole role = VariableRole::kUnknown;
  int unknown = -1;  ///< Index in the equation system, for kUnknown.
  /// For kDriven the given value; for kFree the value poses are reported at (0, or
  /// the nearest end of the range when 0 — modulo 2π for an angle — is outside it).
  double value = 0.0;
};

/// The closure equations of every loop of an assembly over the joint variables they
/// share, and the way back from a solution of them to joint values and body poses.
///
/// Each joint step of a loop contributes F_a · M(q) · F_b⁻¹ (or its inverse when the loop
/// runs against the joint): frames as constant dual quaternions, and every elementary
/// motion as r_z or t_z conjugated by a constant rotation that takes z to its axis
/// (a rotation by π about x reverses it, for the inverse), so each variable occurs in
/// exactly one factor and the equations stay multi-affine.
class AssemblyFormulation {
 public:
  /// @throws std::invalid_argument if there are more than 64 unknowns.
  AssemblyFormulation(Assembly assembly, const AssemblyFormulationOptions& options = {});

  const Assembly& assembly() const { return assembly_; }
  const ConstraintGraph& graph() const { return graph_; }
  const LoopSet& loops() const { return loops_; }
  const EquationSystem& system() const { return system_; }
  const std::vector<JointVariableInfo>& joint_variables() const { return variables_; }
  /// Where joint j's variables start in joint_variables() (and in joint-value vectors).
  int first_variable(int joint) const { return first_variable_[static_cast<size_t>(joint)]; }
  /// How many loop products the system holds (independent, redundant, permuted), in that
  /// order: system().loops()[l] is the product of loops().loops[l] for every loop of the
  /// LoopSet, and the cyclic permutations follow.
  int num_loop_products() const { return static_cast<int>(system_.loops().size()); }

  /// Every joint variable's value (joint order) at a solution of the system.
  std::vector<double> JointValues(std::span<const double> unknowns) const;
  /// Each body's pose in the world (its part's root for a free-floating part) as a
  /// 4×4 matrix, computed with plain matrix products along the spanning tree.
  std::vector<Eigen::Matrix4d> BodyPoses(std::span<const double> unknowns) const;
  /// The same from every joint variable's value (joint order), e.g. with the free
  /// joints where a host shows them.
  std::vector<Eigen::Matrix4d> PosesAtJointValues(std::span<const double> joint_values) const;
  /// Largest entry of Π(step transforms) − I over the independent loops, with plain 4×4
  /// matrices: a check independent of the dual-quaternion equations.
  double ClosureResidual(std::span<const double> unknowns) const;

 private:
  Eigen::Matrix4d StepTransform(const JointStep& step, std::span<const double> all) const;

  Assembly assembly_;
  ConstraintGraph graph_;
  LoopSet loops_;
  std::vector<int> first_variable_;  // Per joint: its first entry in variables_ (set with it).
  std::vector<JointVariableInfo> variables_;
  EquationSystem system_;
};

}  // namespace constraint

#endif  // CONSTRAINT_FORMULATE_ASSEMBLY_CLOSURE_H_
