#ifndef CONSTRAINT_ALGEBRA_SYSTEM_JACOBIAN_H_
#define CONSTRAINT_ALGEBRA_SYSTEM_JACOBIAN_H_

#include <array>
#include <span>

#include <Eigen/Dense>

#include "constraint/algebra/dense_multi_affine.h"

namespace constraint {

/// The values f and the Jacobian of `equations` at x, on Eigen types (fixed, of fixed
/// capacity or dynamic; resized to m and m × n). Exact derivatives: each equation is
/// affine in each variable.
template <typename Vector, typename Matrix>
void EvaluateWithJacobian(std::span<const DenseMultiAffine> equations, const Vector& x,
                          Vector* f, Matrix* jacobian) {
  const int n = static_cast<int>(x.size());
  std::array<double, kMaxVariables> gradient;
  f->resize(static_cast<Eigen::Index>(equations.size()));
  jacobian->resize(static_cast<Eigen::Index>(equations.size()), n);
  for (size_t j = 0; j < equations.size(); ++j) {
    (*f)(j) = equations[j].EvaluateWithGradient(std::span<const double>(x.data(), n),
                                                std::span<double>(gradient.data(), n));
    for (int i = 0; i < n; ++i) (*jacobian)(j, i) = gradient[i];
  }
}

/// Runs `body.template operator()<Matrix, Vector>()` with the Eigen types that suit an
/// m × n system best, and returns its result: fixed 6 × 6 for one 6R loop (unrolled),
/// a capacity of 8 × 8 on the stack for other small systems, dynamic beyond. For loops
/// that evaluate and decompose a Jacobian per box, where allocation would dominate.
template <typename Body>
decltype(auto) WithSystemTypes(int m, int n, Body&& body) {
  constexpr int kSmall = 8;
  if (m == 6 && n == 6) {
    return body.template operator()<Eigen::Matrix<double, 6, 6>, Eigen::Matrix<double, 6, 1>>();
  }
  if (m <= kSmall && n <= kSmall) {
    return body.template operator()<
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kSmall, kSmall>,
        Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kSmall, 1>>();
  }
  return body.template operator()<Eigen::MatrixXd, Eigen::VectorXd>();
}

}  // namespace constraint

#endif  // CONSTRAINT_ALGEBRA_SYSTEM_JACOBIAN_H_
