#include "constraint/search/newton.h"

#include <cmath>

#include <Eigen/Dense>

#include "constraint/algebra/system_jacobian.h"

namespace constraint {
namespace {

// The iteration every form shares: minimum-norm Newton steps from `start` on m residuals.
// `linearize(x, f, J)` fills the residuals and the Jacobian at x, `residuals(x, f)` the
// residuals alone (for the final one). Matrix and Vector are Eigen types, fixed-capacity
// for small systems so that no iteration allocates (WithSystemTypes).
template <typename Matrix, typename Vector, typename Linearize, typename Residuals>
NewtonResult Iterate(const Vector& start, int m, Linearize&& linearize, Residuals&& residuals,
                     const NewtonOptions& options) {
  const int n = static_cast<int>(start.size());
  NewtonResult result;
  Vector x = start;
  Vector f(m);
  Matrix jacobian(m, n);
  Eigen::CompleteOrthogonalDecomposition<Matrix> cod(m, n);
  cod.setThreshold(1e-8);
  Vector step(n);
  double previous = INFINITY;
  bool stagnated = false;
  for (int it = 0; it < options.max_iterations; ++it) {
    linearize(x, &f, &jacobian);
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
    const double size = step.cwiseAbs().maxCoeff(), scale = 1 + x.cwiseAbs().maxCoeff();
    if (size <= options.step_tolerance * scale) {
      result.converged = true;
      break;
    }
    // An ill-conditioned root: the steps stop shrinking at the rounding floor, J⁻¹
    // times the rounding of f, which can lie above step_tolerance.
    if (it > 0 && size > 0.5 * previous && size <= options.stagnation_tolerance * scale) {
      stagnated = true;
      break;
    }
    previous = size;
  }
  if (x.allFinite()) {
    residuals(x, &f);
    result.residual = m ? f.cwiseAbs().maxCoeff() : 0.0;
    if (stagnated) result.converged = result.residual <= options.stagnation_residual;
  } else {
    result.converged = false;
  }
  result.x.assign(x.data(), x.data() + n);
  return result;
}

template <typename Matrix, typename Vector>
NewtonResult Newton(std::span<const DenseMultiAffine> equations, std::vector<double> x0,
                    const NewtonOptions& options) {
  const int n = static_cast<int>(x0.size());
  const int m = static_cast<int>(equations.size());
  const Vector start = Eigen::Map<const Eigen::VectorXd>(x0.data(), n);
  return Iterate<Matrix, Vector>(
      start, m,
      [&](const Vector& x, Vector* f, Matrix* jacobian) { EvaluateWithJacobian(equations, x, f, jacobian); },
      [&](const Vector& x, Vector* f) {
        for (int j = 0; j < m; ++j) (*f)(j) = equations[j].Evaluate(std::span<const double>(x.data(), n));
      },
      options);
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

NewtonResult NewtonSolve(std::span<const DenseMultiAffine> equations, const EquationSystem& system,
                         Monomial far_charts, std::vector<double> x0, const NewtonOptions& options) {
  const std::vector<CouplingEquation>& couplings = system.couplings();
  if (couplings.empty()) return NewtonSolve(equations, std::move(x0), options);
  const int n = static_cast<int>(x0.size());
  const int m0 = static_cast<int>(equations.size());
  const int m = m0 + static_cast<int>(couplings.size());
  const Eigen::VectorXd start = Eigen::Map<const Eigen::VectorXd>(x0.data(), n);
  Eigen::VectorXd f0;
  Eigen::MatrixXd j0;
  auto linearize = [&](const Eigen::VectorXd& x, Eigen::VectorXd* f, Eigen::MatrixXd* jacobian) {
    EvaluateWithJacobian(equations, x, &f0, &j0);
    jacobian->setZero();
    f->head(m0) = f0;
    jacobian->topRows(m0) = j0;
    for (size_t c = 0; c < couplings.size(); ++c) {
      const CouplingEquation& e = couplings[c];
      double da = 0.0, db = 0.0;
      const int row = m0 + static_cast<int>(c);
      (*f)(row) = CouplingResidualAt(e, system.variables(), far_charts,
                                     std::span<const double>(x.data(), static_cast<size_t>(n)), &da, &db);
      if (e.a >= 0) (*jacobian)(row, e.a) += da;
      if (e.b >= 0) (*jacobian)(row, e.b) += db;
    }
  };
  Eigen::MatrixXd unused(m, n);
  return Iterate<Eigen::MatrixXd, Eigen::VectorXd>(
      start, m, linearize, [&](const Eigen::VectorXd& x, Eigen::VectorXd* f) { linearize(x, f, &unused); },
      options);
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
