#include "constraint/solve/newton.h"

#include <array>
#include <cmath>

#include <Eigen/Dense>

namespace constraint {
namespace {

template <typename Equation, typename Matrix, typename Vector>
void EvaluateSystem(std::span<const Equation> equations, const Vector& x, Vector* f,
                    Matrix* jacobian) {
  const int n = static_cast<int>(x.size());
  std::array<double, kMaxVariables> gradient;
  for (size_t j = 0; j < equations.size(); ++j) {
    (*f)(j) = equations[j].EvaluateWithGradient(std::span<const double>(x.data(), n),
                                                std::span<double>(gradient.data(), n));
    for (int i = 0; i < n; ++i) (*jacobian)(j, i) = gradient[i];
  }
}

// Matrix and Vector are Eigen types, fixed-capacity for small systems so that no
// iteration allocates.
template <typename Matrix, typename Vector, typename Equation>
NewtonResult Newton(std::span<const Equation> equations, std::vector<double> x0,
                    const NewtonOptions& options) {
  const int n = static_cast<int>(x0.size());
  const int m = static_cast<int>(equations.size());
  NewtonResult result;
  const Vector start = Eigen::Map<const Eigen::VectorXd>(x0.data(), n);
  Vector x = start;
  Vector f(m);
  Matrix jacobian(m, n);
  Eigen::CompleteOrthogonalDecomposition<Matrix> cod(m, n);
  cod.setThreshold(1e-8);
  Vector step(n);
  for (int it = 0; it < options.max_iterations; ++it) {
    EvaluateSystem(equations, x, &f, &jacobian);
    cod.compute(jacobian);
    f = -f;
    step = cod.solve(f);
    if (!step.allFinite()) break;
    x += step;
    result.iterations = it + 1;
    result.jacobian_rank = static_cast<int>(cod.rank());
    if (!x.allFinite() || x.cwiseAbs().maxCoeff() > options.divergence_bound ||
        (x - start).cwiseAbs().maxCoeff() > options.max_distance) {
      break;
    }
    if (step.cwiseAbs().maxCoeff() <= options.step_tolerance * (1 + x.cwiseAbs().maxCoeff())) {
      result.converged = true;
      break;
    }
  }
  if (x.allFinite()) {
    for (int j = 0; j < m; ++j) {
      f(j) = equations[j].Evaluate(std::span<const double>(x.data(), n));
    }
    result.residual = m ? f.cwiseAbs().maxCoeff() : 0.0;
  } else {
    result.converged = false;
  }
  result.x.assign(x.data(), x.data() + n);
  return result;
}

constexpr int kSmall = 8;  // systems up to kSmall × kSmall run on the stack
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kSmall, kSmall>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kSmall, 1>;

}  // namespace

NewtonResult NewtonSolve(std::span<const DenseMultiAffine> equations, std::vector<double> x0,
                         const NewtonOptions& options) {
  if (equations.size() == 6 && x0.size() == 6) {  // one 6R loop: fixed size, unrolled
    return Newton<Eigen::Matrix<double, 6, 6>, Eigen::Matrix<double, 6, 1>>(equations,
                                                                          std::move(x0), options);
  }
  if (equations.size() <= kSmall && x0.size() <= kSmall) {
    return Newton<SmallMatrix, SmallVector>(equations, std::move(x0), options);
  }
  return Newton<Eigen::MatrixXd, Eigen::VectorXd>(equations, std::move(x0), options);
}

NewtonResult NewtonSolve(std::span<const MultiAffinePolynomial> equations, std::vector<double> x0,
                         const NewtonOptions& options) {
  const std::vector<DenseMultiAffine> dense(equations.begin(), equations.end());
  return NewtonSolve(dense, std::move(x0), options);
}

std::vector<double> StepAlongSolutionSet(std::span<const DenseMultiAffine> equations,
                                         std::span<const double> x, std::span<const double> target) {
  const int n = static_cast<int>(x.size());
  const Eigen::VectorXd point = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  Eigen::VectorXd f(equations.size());
  Eigen::MatrixXd jacobian(equations.size(), n);
  EvaluateSystem<DenseMultiAffine>(equations, point, &f, &jacobian);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeFullV);
  const auto& s = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) rank += s(i) > 1e-8 * s(0);
  const Eigen::MatrixXd null = svd.matrixV().rightCols(n - rank);
  const Eigen::VectorXd towards = Eigen::Map<const Eigen::VectorXd>(target.data(), n) - point;
  const Eigen::VectorXd moved = point + null * (null.transpose() * towards);
  return std::vector<double>(moved.data(), moved.data() + n);
}


}  // namespace constraint
