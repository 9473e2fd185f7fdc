#include "constraint/search/newton.h"

#include <cmath>

#include <Eigen/Dense>

#include "constraint/algebra/system_jacobian.h"

namespace constraint {
namespace {

// Matrix and Vector are Eigen types, fixed-capacity for small systems so that no
// iteration allocates (WithSystemTypes).
template <typename Matrix, typename Vector>
NewtonResult Newton(std::span<const DenseMultiAffine> equations, std::vector<double> x0,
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
    EvaluateWithJacobian(equations, x, &f, &jacobian);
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

}  // namespace

NewtonResult NewtonSolve(std::span<const DenseMultiAffine> equations, std::vector<double> x0,
                         const NewtonOptions& options) {
  return WithSystemTypes(static_cast<int>(equations.size()), static_cast<int>(x0.size()),
                         [&]<typename Matrix, typename Vector>() {
                           return Newton<Matrix, Vector>(equations, std::move(x0), options);
                         });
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
  Eigen::VectorXd f;
  Eigen::MatrixXd jacobian;
  EvaluateWithJacobian(equations, point, &f, &jacobian);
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
