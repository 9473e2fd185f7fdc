// The LP pruner on CoinOR Clp (thesis §3.2.1).
//
// Soundness does not rest on Clp's tolerances. The program is posed with exactly
// representable data (0/±1 coefficients, corner values scaled by powers of two) that
// we keep, and every conclusion is drawn from a dual vector y by weak duality,
// evaluated with a rigorous bound on its rounding error (Neumaier & Shcherbina, "Safe
// bounds in linear and mixed-integer programming", 2004). With every column z_k in
// [0, 1] and row activities (Az)_r in [rl_r, ru_r], for ANY y:
//   cᵀz = yᵀAz + (c − Aᵀy)ᵀz ≥ Σ_r min(y_r rl_r, y_r ru_r) + Σ_k min(0, (c − Aᵀy)_k).
// So Clp's duals, however inaccurate, give a valid lower bound on min cᵀz, and a
// Farkas ray y (c = 0) proves infeasibility when the same bound is positive. Clp's
// 1e-7 feasibility tolerances only make these bounds a little weaker.
#include <coin/ClpSimplex.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "constraint/algebra/interval.h"
#include "constraint/lp/lp_pruner.h"

namespace constraint {
namespace {

constexpr double kTiny = std::numeric_limits<double>::denorm_min();

// A floating-point sum with a rigorous bound on its error: recursive summation errs
// by at most γ_{N} Σ|t_i| (Higham, Accuracy and Stability, §4.2), plus the errors
// the caller declares for its terms. The computed Σ|t_i| and the final subtraction
// round too; the factor 2 and the u·|sum| term cover them while N·u ≪ 1.
class BoundedSum {
 public:
  // Adds a computed term t with |t − exact term| ≤ error.
  void Add(double t, double error = 0.0) {
    sum_ += t;
    abs_sum_ += std::abs(t);
    errors_ += error;
    ++count_;
  }
  // A number ≤ the exact sum of the exact terms.
  double Lower() const { return sum_ - ErrorBound(); }

 private:
  double ErrorBound() const {
    return 2.0 * ((count_ + 2) * kUnitRoundoff * (abs_sum_ + std::abs(sum_)) + errors_) +
           (count_ + 1) * kTiny;
  }
  double sum_ = 0.0, abs_sum_ = 0.0, errors_ = 0.0;
  int count_ = 0;
};

// The relaxation of Eqs. 3.21–3.22 in box-normalised coordinates, as Clp gets it.
// Columns: x'_i = (x_i − lo_i)/(hi_i − lo_i) for i < n, then λ_{j,c} per equation;
// all in [0, 1]. Rows per equation j: Σ_c λ_{j,c} = 1; for each axis k of table j,
// Σ_{c: bit k} λ_{j,c} − x'_{var_k} = 0 (Eq. 3.21, the variables; the same as
// Σ_c λ v_c[k] = x with v_c[k] = lo or hi, since the table spans the box exactly);
// and 2^{-s_j} Σ_c λ_{j,c} f_{j,c} ∈ 2^{-s_j} [−e_j, e_j] (Eq. 3.21, the last
// coordinate, widened by the corner values' error bound e_j). A root x* of the box
// is feasible with the multilinear weights λ_c = Π_k (x'_k or 1 − x'_k), because
// f(x*) = Σ_c λ_c f̃_c = 0 for the exact corner values f̃_c, |f̃_c − f_c| ≤ e_j.
struct Relaxation {
  int num_rows = 0;
  int num_columns = 0;
  std::vector<CoinBigIndex> start;  // column-major matrix
  std::vector<int> index;
  std::vector<double> value;
  std::vector<double> row_lo, row_hi;
  std::vector<bool> in_some_equation;  // per variable
};

void AddEntry(Relaxation* lp, int row, double v) {
  lp->index.push_back(row);
  lp->value.push_back(v);
}

Relaxation BuildRelaxation(BoxView box) {
  const int n = box.num_variables();
  Relaxation lp;
  lp.in_some_equation.assign(n, false);
  // Rows first (their numbers are needed by the columns), then columns in order.
  std::vector<int> first_row(box.num_equations());
  for (int j = 0; j < box.num_equations(); ++j) {
    first_row[j] = lp.num_rows;
    lp.num_rows += static_cast<int>(box.table(j).variables.size()) + 2;
  }
  // Column-major entries of the x' columns: −1 in each bit row that names them.
  std::vector<std::vector<int>> x_rows(n);
  for (int j = 0; j < box.num_equations(); ++j) {
    const CornerTable t = box.table(j);
    for (int k = 0; k < static_cast<int>(t.variables.size()); ++k) {
      x_rows[t.variables[k]].push_back(first_row[j] + 1 + k);
      lp.in_some_equation[t.variables[k]] = true;
    }
  }
  lp.row_lo.assign(lp.num_rows, 0.0);
  lp.row_hi.assign(lp.num_rows, 0.0);
  for (int i = 0; i < n; ++i) {
    lp.start.push_back(static_cast<CoinBigIndex>(lp.index.size()));
    for (int r : x_rows[i]) AddEntry(&lp, r, -1.0);
  }
  for (int j = 0; j < box.num_equations(); ++j) {
    const CornerTable t = box.table(j);
    const int nj = static_cast<int>(t.variables.size());
    const int sum_row = first_row[j], band_row = first_row[j] + nj + 1;
    lp.row_lo[sum_row] = lp.row_hi[sum_row] = 1.0;
    // Scale the band row by a power of two (exact) so its entries are O(1) for Clp.
    const double error = box.ErrorBound(j);
    double max_abs = error;
    for (int c = 0; c < t.size(); ++c) max_abs = std::max(max_abs, std::abs(t.values[c]));
    int exponent = 0;
    if (max_abs > 0.0 && std::isfinite(max_abs)) std::frexp(max_abs, &exponent);
    // Keep the scaling exact: no scaled entry may fall into the subnormal range.
    double min_abs = std::numeric_limits<double>::infinity();
    for (int c = 0; c < t.size(); ++c) {
      if (t.values[c] != 0.0) min_abs = std::min(min_abs, std::abs(t.values[c]));
    }
    if (error > 0.0) min_abs = std::min(min_abs, error);
    if (std::isfinite(min_abs) &&
        !(std::ldexp(min_abs, -exponent) >= std::numeric_limits<double>::min())) {
      exponent = 0;
    }
    lp.row_lo[band_row] = -std::ldexp(error, -exponent);
    lp.row_hi[band_row] = std::ldexp(error, -exponent);
    for (int c = 0; c < t.size(); ++c) {
      lp.start.push_back(static_cast<CoinBigIndex>(lp.index.size()));
      AddEntry(&lp, sum_row, 1.0);
      for (int k = 0; k < nj; ++k) {
        if (c >> k & 1) AddEntry(&lp, sum_row + 1 + k, 1.0);
      }
      if (t.values[c] != 0.0) AddEntry(&lp, band_row, std::ldexp(t.values[c], -exponent));
    }
  }
  lp.num_columns = static_cast<int>(lp.start.size());
  lp.start.push_back(static_cast<CoinBigIndex>(lp.index.size()));
  return lp;
}

// A rigorous lower bound on min objᵀz over the relaxation (z ∈ [0,1]^N) from any
// dual vector y (weak duality, see the file comment); the objective is the unit
// vector ±e_column, or zero when column < 0 (a Farkas test: a positive bound proves
// infeasibility). −∞ if y is not finite.
double DualLowerBound(const Relaxation& lp, const double* y, int column, double sign) {
  BoundedSum bound;
  for (int r = 0; r < lp.num_rows; ++r) {
    if (!std::isfinite(y[r])) return -std::numeric_limits<double>::infinity();
    const double a = y[r] * lp.row_lo[r], b = y[r] * lp.row_hi[r];
    bound.Add(std::min(a, b), kUnitRoundoff * std::max(std::abs(a), std::abs(b)) + kTiny);
  }
  for (int k = 0; k < lp.num_columns; ++k) {
    BoundedSum reduced_cost;  // (obj − Aᵀy)_k
    if (k == column) reduced_cost.Add(sign);
    for (CoinBigIndex e = lp.start[k]; e < lp.start[k + 1]; ++e) {
      const double p = lp.value[e] * y[lp.index[e]];
      reduced_cost.Add(-p, kUnitRoundoff * std::abs(p) + kTiny);
    }
    // min over z_k ∈ [0, 1] of d z_k ≥ min(0, lower bound of d), exactly.
    bound.Add(std::min(0.0, reduced_cost.Lower()));
  }
  return bound.Lower();
}

// True if Clp's infeasibility ray (either sign: conventions differ) is a Farkas
// certificate by the rigorous test.
bool CertifyInfeasible(const ClpSimplex& model, const Relaxation& lp) {
  const std::unique_ptr<double[]> ray(model.infeasibilityRay());
  if (!ray) return false;
  if (DualLowerBound(lp, ray.get(), -1, 0.0) > 0.0) return true;
  std::vector<double> negated(ray.get(), ray.get() + lp.num_rows);
  for (double& v : negated) v = -v;
  return DualLowerBound(lp, negated.data(), -1, 0.0) > 0.0;
}

}  // namespace

PruneOutcome LpPruner::DoPrune(BoxView box) const {
  const int n = box.num_variables();
  for (int j = 0; j < box.num_equations(); ++j) box.Refresh(j);
  const Relaxation lp = BuildRelaxation(box);

  ClpSimplex model;
  model.setLogLevel(0);
  // The data are already O(1): 0/±1 entries and band rows scaled by a power of two.
  // Clp's automatic scaling would only cost time (it took a third of each prune).
  model.scaling(0);
  const std::vector<double> column_lo(lp.num_columns, 0.0), column_hi(lp.num_columns, 1.0);
  std::vector<double> objective(lp.num_columns, 0.0);
  model.loadProblem(lp.num_columns, lp.num_rows, lp.start.data(), lp.index.data(),
                    lp.value.data(), column_lo.data(), column_hi.data(), objective.data(),
                    lp.row_lo.data(), lp.row_hi.data());

  // Bounds on x' (normalised), from all solves; written to the box at the end, since
  // the normalisation refers to the box at the start of the pass.
  std::vector<double> lower(n, 0.0), upper(n, 1.0);
  // The extremes of x' seen in Clp's solutions so far: a solve whose bound could gain
  // at most kSkipGap (in x') is skipped. That costs a little pruning, never soundness.
  constexpr double kSkipGap = 1e-9;
  std::vector<double> seen_min(n, 1.0), seen_max(n, 0.0);
  // Keep Clp's work areas and factorisation between the solves of this pass
  // (startFinishOptions 1): it halves the time, most of which went to allocation.
  constexpr int kStartFinish = 1;
  bool first = true;
  int previous = -1;
  for (int i = 0; i < n; ++i) {
    if (!lp.in_some_equation[i] || !(box.hi()[i] > box.lo()[i])) continue;
    for (const double sign : {1.0, -1.0}) {  // min x'_i, then max x'_i = −min(−x'_i)
      if (sign > 0 ? seen_min[i] <= kSkipGap : seen_max[i] >= 1.0 - kSkipGap) continue;
      if (previous >= 0) model.setObjectiveCoefficient(previous, 0.0);
      model.setObjectiveCoefficient(i, sign);
      previous = i;
      // Dual simplex from the slack basis first (it is dual feasible for min x'_0);
      // afterwards only the objective changes, so the last basis stays primal
      // feasible and primal simplex warm-starts from it.
      if (first) {
        model.dual(0, kStartFinish);
        first = false;
      } else {
        model.primal(0, kStartFinish);
      }
      if (model.isProvenPrimalInfeasible() || model.status() == 1) {
        if (CertifyInfeasible(model, lp)) return PruneOutcome::kEmpty;
        // Not proven: try the next objective from a fresh dual solve.
        first = true;
        model.allSlackBasis(true);
        continue;
      }
      const double* z = model.primalColumnSolution();
      for (int k = 0; model.status() == 0 && k < n; ++k) {
        seen_min[k] = std::min(seen_min[k], z[k]);
        seen_max[k] = std::max(seen_max[k], z[k]);
      }
      // Valid whatever Clp's status, since any dual vector gives a bound.
      const double bound = DualLowerBound(lp, model.dualRowSolution(), i, sign);
      if (sign > 0) {
        lower[i] = std::max(lower[i], bound);
      } else {
        upper[i] = std::min(upper[i], -bound);
      }
    }
  }

  // Back to the box: x = lo + (hi − lo) x', rounded outward, then widened by the margin.
  double* lo = box.lo();
  double* hi = box.hi();
  for (int i = 0; i < n; ++i) {
    if (lower[i] <= 0.0 && upper[i] >= 1.0) continue;
    const double old_lo = lo[i], old_hi = hi[i];
    const double width = old_hi - old_lo;
    double new_lo = old_lo, new_hi = old_hi;
    if (lower[i] > 0.0) {
      const double step = width * lower[i];
      double b = old_lo + step;
      b -= 4 * kUnitRoundoff * (std::abs(old_lo) + std::abs(step)) + kTiny;
      b -= kRelativeMargin * (1.0 + std::abs(b) + width);
      new_lo = std::max(old_lo, b);
    }
    if (upper[i] < 1.0) {
      const double step = width * upper[i];
      double b = old_lo + step;
      b += 4 * kUnitRoundoff * (std::abs(old_lo) + std::abs(step)) + kTiny;
      b += kRelativeMargin * (1.0 + std::abs(b) + width);
      new_hi = std::min(old_hi, b);
    }
    // Both bounds are rigorous (and widened), so crossing bounds prove emptiness.
    if (new_lo > new_hi) return PruneOutcome::kEmpty;
    lo[i] = new_lo;
    hi[i] = new_hi;
  }
  return PruneOutcome::kReduced;
}

bool LpPrunerAvailable() { return true; }

void RegisterLpPruner(PrunerRegistry* registry) {
  registry->Register("lp", [] { return std::make_unique<LpPruner>(); });
}

}  // namespace constraint
