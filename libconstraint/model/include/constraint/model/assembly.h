#ifndef CONSTRAINT_MODEL_ASSEMBLY_H_
#define CONSTRAINT_MODEL_ASSEMBLY_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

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
/// bounded or driven, driven values within their ranges.
class Assembly {
 public:
  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<Joint>& joints() const { return joints_; }
  std::optional<int> FindBody(std::string_view name) const;
  std::optional<int> FindJoint(std::string_view name) const;
  /// Index of body_a and body_b of joint j.
  int BodyA(int j) const { return body_a_[j]; }
  int BodyB(int j) const { return body_b_[j]; }
  /// Drives variable `variable` of joint `joint` at `value`, checked as Build checks a
  /// driven value (finite, within the variable's range); on error nothing changes.
  Status Drive(int joint, size_t variable, double value);

 private:
  friend class AssemblyBuilder;
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
  std::vector<int> body_a_, body_b_;
};

/// Collects bodies and joints and validates them into an Assembly. Messages are one
/// line naming the item and the field: "joint 'pin2': body_b: no body named 'crank'".
class AssemblyBuilder {
 public:
  AssemblyBuilder& AddBody(Body body);
  AssemblyBuilder& AddJoint(Joint joint);
  StatusOr<Assembly> Build() const;

 private:
  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
};

/// Names of a joint's variables in results: "<joint>.<suffix>" ("pin2.theta").
std::string JointVariableName(const Joint& joint, size_t index);

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_ASSEMBLY_H_
