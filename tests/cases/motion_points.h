#ifndef CONSTRAINT_TESTS_CASES_MOTION_POINTS_H_
#define CONSTRAINT_TESTS_CASES_MOTION_POINTS_H_

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/QR>

#include "constraint/analyze/solution_set.h"
#include "constraint/model/dh_chain.h"

namespace constraint::testing {

// Points of a one-dimensional motion computed without the library: for fixed θ1, Newton
// on the twelve entries of the 4×4 closure in the other angles (numerical Jacobian).
inline std::vector<std::vector<double>> MotionPoints(const DhChain& chain) {
  const int n = static_cast<int>(chain.links.size());
  std::vector<std::vector<double>> points;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi);
  auto residual = [&](const std::vector<double>& q) {
    const Eigen::Matrix4d m = ForwardKinematics(chain, q) - Eigen::Matrix4d::Identity();
    Eigen::VectorXd r(12);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 4; ++j) r(4 * i + j) = m(i, j);
    return r;
  };
  for (double theta1 : {-2.6, -1.3, -0.2, 0.5, 1.6, 2.9}) {
    for (int start = 0; start < 16; ++start) {
      std::vector<double> q(n);
      q[0] = theta1;
      for (int i = 1; i < n; ++i) q[i] = u(rng);
      for (int it = 0; it < 80; ++it) {
        const Eigen::VectorXd r = residual(q);
        Eigen::MatrixXd jac(12, n - 1);
        for (int k = 1; k < n; ++k) {
          std::vector<double> h = q;
          h[k] += 1e-7;
          jac.col(k - 1) = (residual(h) - r) / 1e-7;
        }
        const Eigen::VectorXd step = jac.colPivHouseholderQr().solve(-r);
        for (int k = 1; k < n; ++k) q[k] += step(k - 1);
      }
      if (residual(q).cwiseAbs().maxCoeff() < 1e-10) points.push_back(q);
    }
  }
  return points;
}

inline bool InJointBox(const JointBox& b, const std::vector<double>& q, double slack) {
  for (size_t i = 0; i < q.size(); ++i) {
    double offset = std::fmod(q[i] - b.lo[i] + slack, 2 * std::numbers::pi);  // angles modulo 2π
    if (offset < 0) offset += 2 * std::numbers::pi;
    if (offset > b.hi[i] - b.lo[i] + 2 * slack) return false;
  }
  return true;
}

/// Whether some box holds q (within `slack`, angles modulo 2π).
inline bool InSomeBox(const std::vector<JointBox>& boxes, const std::vector<double>& q,
                      double slack) {
  return std::any_of(boxes.begin(), boxes.end(),
                     [&](const JointBox& b) { return InJointBox(b, q, slack); });
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_CASES_MOTION_POINTS_H_
