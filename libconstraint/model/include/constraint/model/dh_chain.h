#ifndef CONSTRAINT_MODEL_DH_CHAIN_H_
#define CONSTRAINT_MODEL_DH_CHAIN_H_

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "constraint/algebra/range.h"

namespace constraint {

/// Which DH parameters of a link are joint variables.
enum class DhJoint {
  kRevolute,     ///< θ varies ("R").
  kPrismatic,    ///< d varies ("P").
  kCylindrical,  ///< θ and d vary ("C").
};

/// One link of a Denavit–Hartenberg chain: Rz(θ) Tz(d) Rx(α) Tx(a) (thesis §2.3).
/// The fields θ and d hold the constant values when they are not variables.
struct DhLink {
  DhJoint joint = DhJoint::kRevolute;
  double theta = 0.0;
  double d = 0.0;
  double alpha = 0.0;
  double a = 0.0;
  std::optional<Range> theta_range;  ///< Joint limits of θ (radians), if θ varies.
  std::optional<Range> d_range;      ///< Bounds of d (length units), if d varies.

  /// A revolute link (θ varies) with the given constant d, α, a.
  static DhLink Revolute(double d, double alpha, double a) {
    DhLink l;
    l.d = d;
    l.alpha = alpha;
    l.a = a;
    return l;
  }
  /// A prismatic link (d varies within `d_range`) with the given constant θ, α, a.
  static DhLink Prismatic(double theta, double alpha, double a, Range d_range) {
    DhLink l;
    l.joint = DhJoint::kPrismatic;
    l.theta = theta;
    l.alpha = alpha;
    l.a = a;
    l.d_range = d_range;
    return l;
  }

  bool theta_varies() const { return joint != DhJoint::kPrismatic; }
  bool d_varies() const { return joint != DhJoint::kRevolute; }
};

/// A serial DH chain that must reach `target` (inverse kinematics) or close on itself
/// (`target` empty: the identity, a closed loop). Copyable value type.
struct DhChain {
  std::vector<DhLink> links;
  std::optional<Eigen::Matrix4d> target;

  /// Names of the joint variables in order: theta<i> and d<i>, links counted from 1.
  std::vector<std::string> VariableNames() const;
  Eigen::Matrix4d TargetOrIdentity() const;
};

/// Rz(θ) Tz(d) Rx(α) Tx(a) as a 4×4 homogeneous matrix.
Eigen::Matrix4d DhMatrix(double theta, double d, double alpha, double a);

/// The product of the chain's link matrices with the variables set to `values`
/// (ordered as DhChain::VariableNames). @throws std::invalid_argument on a size mismatch.
Eigen::Matrix4d ForwardKinematics(const DhChain& chain, std::span<const double> values);

/// Largest absolute entry of ForwardKinematics(values) − target: the closure residual
/// computed with plain 4×4 matrices, independent of the dual-quaternion formulation.
double ClosureResidual(const DhChain& chain, std::span<const double> values);

}  // namespace constraint

#endif  // CONSTRAINT_MODEL_DH_CHAIN_H_
