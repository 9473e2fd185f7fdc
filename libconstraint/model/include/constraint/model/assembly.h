#ifndef CONSTRAINT_MODEL_ASSEMBLY_H_
#define CONSTRAINT_MODEL_ASSEMBLY_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "constraint/model/coupling.h"
#include "constraint/model/joint.h"
#include "constraint/status.h"

namespace constraint {

/// A rigid body. All fixed bodies together are the ground.
struct Body {
  std::string name;
  bool fixed = false;
};

/// Bodies and the joints between them, validated (AssemblyBuilder) and immutable but for
/// driven values (Drive), which a host changes as it moves a joint.
///
/// Invariants: names are unique and non-empty; every joint joins two distinct known
/// bodies; frames are orthonormal (stored normalized); each joint has one setting per
/// variable, ranges with lo ≤ hi (an angle range of a turn or more is the whole circle), every length variable
/// bounded or driven, driven values within their ranges; every coupling names known
/// joints and variables of the kinds its kind joins, with a finite non-zero ratio.
class Assembly {
 public:
  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<Joint>& joints() const { return joints_; }
  /// Relations between joint variables beside the joints (model/coupling.h).
  const std::vector<Coupling>& couplings() const { return couplings_; }
  std::optional<int> FindBody(std::string_view name) const;
  std::optional<int> FindJoint(std::string_view name) const;
  /// Index of body_a and body_b of joint j.
  int BodyA(int j) const { return body_a_[j]; }
  int BodyB(int j) const { return body_b_[j]; }
  /// Drives variable `variable` of joint `joint` at `value`, checked as Build checks a
  /// driven value (finite, within the variable's range); on error nothing changes.
  Status Drive(int joint, size_t variable, double value);
  /// Index of joint_a and joint_b of coupling c.
  int CouplingJointA(int c) const { return coupling_a_[static_cast<size_t>(c)]; }
  int CouplingJointB(int c) const { return coupling_b_[static_cast<size_t>(c)]; }

 private:
  friend class AssemblyBuilder;
  friend Assembly SubstituteDrivenCouplings(Assembly assembly);
  friend Assembly WithCouplingOffsets(Assembly assembly, const std::vector<double>& joint_values,
                                      const std::vector<int>& first_variable);
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
  std::vector<int> body_a_, body_b_;
  std::vector<Coupling> couplings_;
  std::vector<int> coupling_a_, coupling_b_;
};

/// Collects bodies and joints and validates them into an Assembly. Messages are one
/// line naming the item and the field: "joint 'pin2': body_b: no body named 'crank'".
class AssemblyBuilder {
 public:
  AssemblyBuilder& AddBody(Body body);
  AssemblyBuilder& AddJoint(Joint joint);
  /// Couplings are checked after the joints: "coupling 'g1': joint_b: no joint named 'x'".
  AssemblyBuilder& AddCoupling(Coupling coupling);
  StatusOr<Assembly> Build() const;

 private:
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
  std::vector<Coupling> couplings_;
};

/// The value of joint `joint`'s variable `index` as the driving side of a coupling reads
/// it: an angle moved by whole turns into [lo, lo + 2π) of its range (the default range
/// when it has none); a length as it is.
double CouplingDriverValue(const Joint& joint, int index, double value);

/// `assembly` with every coupling that has no offset given the one that makes
/// `joint_values` (joint order, `first_variable` per joint as FirstJointVariables) satisfy
/// it: offset = q_b − ratio · q_a, q_a as CouplingDriverValue. Couplings with an offset
/// keep it.
Assembly WithCouplingOffsets(Assembly assembly, const std::vector<double>& joint_values,
                             const std::vector<int>& first_variable);

/// `assembly` with each coupling whose driving side is driven substituted away: its
/// driven side becomes driven at ratio · q_a + offset (an angle moved by whole turns into
/// its range). A driven length q_b drives q_a = (q_b − offset) / ratio the same way (a
/// driven angle q_b does not: q_a would have a value per turn of q_b). Repeated through
/// chains of couplings; a coupling without an offset, or whose value would leave the
/// range, stays. The substituted couplings are dropped.
Assembly SubstituteDrivenCouplings(Assembly assembly);

/// The residual of coupling c at joint values `joint_values` (as WithCouplingOffsets):
/// q_b − ratio · q_a − offset, an angle q_b's reduced into (−π, π]; 0 offset when absent.
double CouplingResidual(const Assembly& assembly, int c, const std::vector<double>& joint_values,
                        const std::vector<int>& first_variable);

/// Names of a joint's variables in results: "<joint>.<suffix>" ("pin2.theta").
std::string JointVariableName(const Joint& joint, size_t index);

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_ASSEMBLY_H_
