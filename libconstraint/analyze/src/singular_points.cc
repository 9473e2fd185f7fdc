#include "constraint/analyze/singular_points.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <Eigen/Dense>

#ifdef CONSTRAINT_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

#include "constraint/algebra/dense_multi_affine.h"
#include "constraint/algebra/system_jacobian.h"
#include "constraint/system/angle_chart.h"

namespace constraint {
namespace {

constexpr int kMaxCandidates = 256;
constexpr double kNeighbourhood = 0.15;   // radians (or length units) between candidates
constexpr double kExactRatio = 1e-8;      // σ_r / σ_1 of an exact rank drop
constexpr double kExactResidual = 1e-10;  // max |f| at an accepted point

// σ_r / σ_1 of the Jacobian, and its numerical rank.
double Ratio(const Eigen::MatrixXd& jacobian, int r, int* rank) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian);
  const auto& s = svd.singularValues();
  if (rank) {
    *rank = 0;
    for (int i = 0; i < s.size(); ++i) *rank += s(i) > 1e-8 * s(0);
  }
  if (s.size() < r || s(0) == 0.0) return 0.0;
  return s(r - 1) / s(0);
}

// σ_r / σ_1 at the centre of every solution box, with its index, to rank the boxes.
// It runs once per solution box, so the singular values come from the eigenvalues of
// the Gram matrix J Jᵀ (a fifth of the cost of an SVD here); they lose accuracy only
// below about 1e-8 σ_1, where every box is a candidate anyway. Matrix and Vector are
// Eigen types (WithSystemTypes).
template <typename Matrix, typename Vector, typename Equations>
std::vector<std::pair<double, int>> CentreRatios(const SearchResult& search, int r,
                                                 Equations&& equations, int threads) {
  std::vector<std::pair<double, int>> ratios(search.solution_boxes.size());
  using Gram = Eigen::Matrix<double, Matrix::RowsAtCompileTime, Matrix::RowsAtCompileTime, 0,
                             Matrix::MaxRowsAtCompileTime, Matrix::MaxRowsAtCompileTime>;
  // Each range with its own scratch, writing only its own entries.
  auto rank = [&](size_t begin, size_t end) {
    Vector f;
    Matrix jacobian;
    Eigen::SelfAdjointEigenSolver<Gram> eigen;
    for (size_t b = begin; b < end; ++b) {
      const Box& box = search.solution_boxes[b].box;
      const std::vector<double> centre = box.Center();
      EvaluateWithJacobian<Vector>(equations(box.far_charts),
                                   Eigen::Map<const Eigen::VectorXd>(centre.data(), box.size()), &f,
                                   &jacobian);
      // The rows' Gram matrix has the squared singular values of J (plus zeros if m > n).
      const Gram gram = jacobian * jacobian.transpose();
      eigen.compute(gram, Eigen::EigenvaluesOnly);
      const auto& lambda = eigen.eigenvalues();  // increasing
      const int count = static_cast<int>(std::min(jacobian.rows(), jacobian.cols()));
      const int size = static_cast<int>(lambda.size());
      double ratio = 0.0;
      if (count >= r && lambda(size - 1) > 0.0) {
        ratio = std::sqrt(std::max(0.0, lambda(size - r)) / lambda(size - 1));
      }
      ratios[b] = {ratio, static_cast<int>(b)};
    }
  };
#ifdef CONSTRAINT_HAVE_TBB
  if (threads > 1) {
    tbb::task_arena(threads).execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, ratios.size(), 256),
                        [&](const tbb::blocked_range<size_t>& range) { rank(range.begin(), range.end()); });
    });
    return ratios;
  }
#endif
  (void)threads;
  rank(0, ratios.size());
  return ratios;
}

// Gauss–Newton on H(x, V) = [F(x); vec(J(x) V); upper(VᵀV − I)], numerical derivatives.
bool Refine(const std::vector<DenseMultiAffine>& eqs, int k, Eigen::VectorXd* x) {
  const int n = static_cast<int>(x->size());
  Eigen::VectorXd f;
  Eigen::MatrixXd jacobian;
  EvaluateWithJacobian(eqs, *x, &f, &jacobian);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeFullV);
  Eigen::MatrixXd v = svd.matrixV().rightCols(k);
  const int m = static_cast<int>(eqs.size());
  auto residual = [&](const Eigen::VectorXd& z) {
    const Eigen::VectorXd xz = z.head(n);
    const Eigen::Map<const Eigen::MatrixXd> vz(z.data() + n, n, k);
    Eigen::VectorXd fz;
    Eigen::MatrixXd jz;
    EvaluateWithJacobian(eqs, xz, &fz, &jz);
    Eigen::VectorXd h(m + m * k + k * (k + 1) / 2);
    h.head(m) = fz;
    const Eigen::MatrixXd jv = jz * vz;
    h.segment(m, m * k) = Eigen::Map<const Eigen::VectorXd>(jv.data(), m * k);
    int row = m + m * k;
    const Eigen::MatrixXd gram = vz.transpose() * vz - Eigen::MatrixXd::Identity(k, k);
    for (int a = 0; a < k; ++a)
      for (int b = a; b < k; ++b) h(row++) = gram(a, b);
    return h;
  };
  Eigen::VectorXd z(n + n * k);
  z.head(n) = *x;
  z.tail(n * k) = Eigen::Map<const Eigen::VectorXd>(v.data(), n * k);
  for (int it = 0; it < 40; ++it) {
    const Eigen::VectorXd h = residual(z);
    Eigen::MatrixXd dh(h.size(), z.size());
    for (int c = 0; c < z.size(); ++c) {
      Eigen::VectorXd zc = z;
      const double step = 1e-7 * (1 + std::abs(z(c)));
      zc(c) += step;
      dh.col(c) = (residual(zc) - h) / step;
    }
    const Eigen::VectorXd delta = dh.completeOrthogonalDecomposition().solve(-h);
    if (!delta.allFinite()) return false;
    z += delta;
    if ((z.head(n) - *x).cwiseAbs().maxCoeff() > 0.5) return false;  // wandered off
    if (delta.cwiseAbs().maxCoeff() < 1e-13 * (1 + z.cwiseAbs().maxCoeff())) break;
  }
  *x = z.head(n);
  return residual(z).cwiseAbs().maxCoeff() < 1e-9;
}

double JointDistance(const EquationSystem& system, const std::vector<double>& a,
                     const std::vector<double>& b) {
  double d = 0.0;
  for (int i = 0; i < system.num_variables(); ++i) {
    double delta = a[i] - b[i];
    if (system.variables()[i].kind == VariableKind::kAngle) delta = WrapAngle(delta);
    d = std::max(d, std::abs(delta));
  }
  return d;
}

}  // namespace

std::vector<SingularPoint> FindSingularPoints(const EquationSystem& system,
                                              const SearchResult& search, int dimension,
                                              int threads) {
  std::vector<SingularPoint> points;
  const int n = system.num_variables();
  const int r = n - dimension;  // the generic rank; σ_r vanishes at a singular point
  if (dimension < 1 || r < 1 || search.solution_boxes.empty()) return points;
  std::map<Monomial, std::vector<DenseMultiAffine>> charts;
  auto equations = [&](Monomial far) -> const std::vector<DenseMultiAffine>& {
    auto it = charts.find(far);
    if (it != charts.end()) return it->second;
    std::vector<DenseMultiAffine> eqs;
    for (int j : system.primary_equations()) eqs.emplace_back(system.ChartPolynomial(j, far));
    return charts.emplace(far, std::move(eqs)).first->second;
  };

  // Candidates: box centres by increasing σ_r/σ_1, one per neighbourhood. Every chart's
  // equations first, so that the ranking only reads them (in parallel with threads).
  for (const SolutionBox& b : search.solution_boxes) (void)equations(b.box.far_charts);
  auto formed = [&](Monomial far) -> const std::vector<DenseMultiAffine>& { return charts.at(far); };
  const int m = static_cast<int>(system.primary_equations().size());
  std::vector<std::pair<double, int>> all =
      WithSystemTypes(m, n, [&]<typename Matrix, typename Vector>() {
        return CentreRatios<Matrix, Vector>(search, r, formed, threads);
      });
  std::sort(all.begin(), all.end());
  const double typical = all[all.size() / 2].first;
  struct Candidate {
    int box;
    std::vector<double> values;
  };
  std::vector<Candidate> chosen;
  for (const auto& [ratio, b] : all) {
    if (ratio > 0.25 * typical || static_cast<int>(chosen.size()) >= kMaxCandidates) break;
    const Box& box = search.solution_boxes[b].box;
    std::vector<double> values = JointValues(system, box.far_charts, box.Center());
    const bool near = std::any_of(chosen.begin(), chosen.end(), [&](const Candidate& o) {
      return JointDistance(system, o.values, values) < kNeighbourhood;
    });
    if (!near) chosen.push_back({b, std::move(values)});
  }

  // Each candidate refined on its own (in parallel with threads), then kept in the
  // candidates' order, so that the points do not depend on the threads.
  std::vector<std::optional<SingularPoint>> refined(chosen.size());
  auto refine = [&](size_t i) {
    const Box& box = search.solution_boxes[chosen[i].box].box;
    const std::vector<DenseMultiAffine>& eqs = formed(box.far_charts);
    const std::vector<double> centre = box.Center();
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(centre.data(), n);
    if (!Refine(eqs, dimension + 1, &x)) return;
    Eigen::VectorXd f;
    Eigen::MatrixXd jacobian;
    EvaluateWithJacobian(eqs, x, &f, &jacobian);
    SingularPoint p;
    p.singular_value_ratio = Ratio(jacobian, r, &p.rank);
    p.residual = f.cwiseAbs().maxCoeff();
    if (p.singular_value_ratio > kExactRatio || p.residual > kExactResidual) return;
    p.values = JointValues(system, box.far_charts, std::span<const double>(x.data(), n));
    refined[i] = std::move(p);
  };
#ifdef CONSTRAINT_HAVE_TBB
  if (threads > 1) {
    tbb::task_arena(threads).execute([&] { tbb::parallel_for(size_t{0}, chosen.size(), refine); });
  } else {
    for (size_t i = 0; i < chosen.size(); ++i) refine(i);
  }
#else
  for (size_t i = 0; i < chosen.size(); ++i) refine(i);
#endif
  for (std::optional<SingularPoint>& p : refined) {
    if (!p) continue;
    const bool known = std::any_of(points.begin(), points.end(), [&](const SingularPoint& q) {
      return JointDistance(system, q.values, p->values) < 1e-7;
    });
    if (!known) points.push_back(std::move(*p));
  }
  std::sort(points.begin(), points.end(),
            [](const SingularPoint& a, const SingularPoint& b) { return a.values < b.values; });
  return points;
}

}  // namespace constraint
