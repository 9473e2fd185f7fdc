#ifndef CONSTRAINT_TESTS_PIPELINE_IK_NEWTON_H_
#define CONSTRAINT_TESTS_PIPELINE_IK_NEWTON_H_

// An inverse-kinematics check independent of the library's equations: Gauss–Newton on
// the twelve entries of the forward kinematics (plain 4×4 products, ForwardKinematics)
// against the target, with a finite-difference Jacobian.

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "constraint/model/dh_chain.h"

namespace constraint::testing {

inline Eigen::VectorXd PoseError(const DhChain& arm, const Eigen::Matrix4d& target,
                                 const std::vector<double>& q) {
  const Eigen::Matrix4d t = ForwardKinematics(arm, q);
  Eigen::VectorXd e(12);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) e(4 * r + c) = t(r, c) - target(r, c);
  return e;
}

// A root near `start`, or none if Gauss–Newton does not reach a residual of 1e-13.
inline std::optional<std::vector<double>> NewtonIk(const DhChain& arm, const Eigen::Matrix4d& target,
                                                   std::vector<double> q) {
  const int n = static_cast<int>(q.size());
  for (int it = 0; it < 100; ++it) {
    const Eigen::VectorXd e = PoseError(arm, target, q);
    if (e.cwiseAbs().maxCoeff() < 1e-13) return q;
    Eigen::MatrixXd j(12, n);
    for (int k = 0; k < n; ++k) {
      const double h = 1e-7 * std::max(1.0, std::abs(q[static_cast<size_t>(k)]));
      std::vector<double> a = q, b = q;
      a[static_cast<size_t>(k)] += h, b[static_cast<size_t>(k)] -= h;
      j.col(k) = (PoseError(arm, target, a) - PoseError(arm, target, b)) / (2 * h);
    }
    Eigen::VectorXd step = j.completeOrthogonalDecomposition().solve(-e);
    const double longest = step.cwiseAbs().maxCoeff();
    if (!std::isfinite(longest)) return std::nullopt;
    if (longest > 0.5) step *= 0.5 / longest;  // damped far from a root
    for (int k = 0; k < n; ++k) q[static_cast<size_t>(k)] += step(k);
  }
  if (PoseError(arm, target, q).cwiseAbs().maxCoeff() < 1e-13) return q;
  return std::nullopt;
}

// Max-norm distance, angles (theta variables) modulo 2π.
inline double IkDistance(const DhChain& arm, const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  size_t i = 0;
  for (const DhLink& link : arm.links) {
    if (link.theta_varies()) {
      d = std::max(d, std::abs(std::remainder(a[i] - b[i], 2 * std::numbers::pi)));
      ++i;
    }
    if (link.d_varies()) {
      d = std::max(d, std::abs(a[i] - b[i]));
      ++i;
    }
  }
  return d;
}

// A general 6R arm: random twists and offsets (lengths in [-1, 1]), no limits.
inline DhChain RandomArm(std::mt19937* rng) {
  std::uniform_real_distribution<double> length(-1.0, 1.0), angle(-std::numbers::pi, std::numbers::pi);
  DhChain arm;
  for (int i = 0; i < 6; ++i) arm.links.push_back(DhLink::Revolute(length(*rng), angle(*rng), length(*rng)));
  return arm;
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_PIPELINE_IK_NEWTON_H_
