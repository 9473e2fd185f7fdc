#include "constraint/solve/newton.h"

#include <cmath>

#include <Eigen/Dense>

namespace constraint {
namespace {

void EvaluateSystem(std::span<const MultiAffinePolynomial> equations, const Eigen::VectorXd& x,
                    Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
  const int n = static_cast<int>(x.size());
  std::vector<double> gradient(n);
  for (size_t j = 0; j < equations.size(); ++j) {
    (*f)(j) = equations[j].EvaluateWithGradient(std::span<const double>(x.data(), n), gradient);
    for (int i = 0; i < n; ++i) (*jacobian)(j, i) = gradient[i];
  }
}


}  // namespace

NewtonResult NewtonSolve(std::span<const MultiAffinePolynomial> equations, std::vector<double> x0,
                         const NewtonOptions& options) {
  const int n = static_cast<int>(x0.size());
  const int m = static_cast<int>(equations.size());
  NewtonResult result;
  const Eigen::VectorXd start = Eigen::Map<const Eigen::VectorXd>(x0.data(), n);
  Eigen::VectorXd x = start;
  Eigen::VectorXd f(m);
  Eigen::MatrixXd jacobian(m, n);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(m, n);
  cod.setThreshold(1e-8);
  for (int it = 0; it < options.max_iterations; ++it) {
    EvaluateSystem(equations, x, &f, &jacobian);
    cod.compute(jacobian);
    const Eigen::VectorXd step = cod.solve(-f);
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

std::vector<double> StepAlongSolutionSet(std::span<const MultiAffinePolynomial> equations,
                                         std::span<const double> x, std::span<const double> target) {
  const int n = static_cast<int>(x.size());
  const Eigen::Map<const Eigen::VectorXd> point(x.data(), n);
  Eigen::VectorXd f(equations.size());
  Eigen::MatrixXd jacobian(equations.size(), n);
  EvaluateSystem(equations, point, &f, &jacobian);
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
