#include "constraint/formulate/elimination.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdlib>
#include <cmath>
#include <map>
#include <optional>

#include <Eigen/QR>
#include <Eigen/Dense>
#include <fmt/format.h>

#include "constraint/algebra/interval.h"

namespace constraint {
namespace {


// The conjugate of a factor product, as a loop product: conj(ab) = conj(b) conj(a), and
// conj(1 + t k) = 1 − t k = Rx(π) (1 + t k) Rx(π)⁻¹ (likewise for t_z), so each variable
// still occurs in one factor.
std::vector<LoopFactor> Conjugated(const std::vector<LoopFactor>& factors) {
  const DualQuaternion<double> flip{{0, 1, 0, 0}, {0, 0, 0, 0}};
  std::vector<LoopFactor> out;
  for (auto it = factors.rbegin(); it != factors.rend(); ++it) {
    if (it->kind == LoopFactor::Kind::kConstant) {
      out.push_back({LoopFactor::Kind::kConstant, it->constant.Conjugate(), -1, it->radius});
    } else {
      out.push_back({LoopFactor::Kind::kConstant, flip, -1});
      out.push_back(*it);
      out.push_back({LoopFactor::Kind::kConstant, flip.Conjugate(), -1});
    }
  }
  return out;
}

LoopClosure Renamed(const LoopClosure& loop, const std::vector<int>& index) {
  std::vector<LoopFactor> factors = loop.factors();
  for (LoopFactor& f : factors) {
    if (f.kind != LoopFactor::Kind::kConstant) f.variable = index[f.variable];
  }
  return LoopClosure(std::move(factors));
}

}  // namespace

namespace {

// A loop cut for an elimination: its left side L (the kept part) and right side R (the
// eliminated run), with each left factor's index in the loop.
struct LoopSplit {
  std::vector<LoopFactor> left, right;
  std::vector<int> left_index;
  Monomial right_vars = 0;
};

StatusOr<LoopSplit> SplitLoop(const EquationSystem& full, const LoopElimination& elimination) {
  const int loop = elimination.loop;
  const Monomial variables = elimination.variables;
  const EliminationSplit split = elimination.split;
  if (loop < 0 || loop >= static_cast<int>(full.loops().size())) {
    return Status::Error("elimination: no such loop");
  }
  const std::vector<LoopFactor>& factors = full.loops()[loop].factors();
  const int n = static_cast<int>(factors.size());
  if ((full.loops()[loop].variables() & variables) != variables || variables == 0) {
    return Status::Error("elimination: the variables are not all in the loop");
  }
  // The eliminated variable factors must be consecutive around the loop: find the run
  // that starts at an eliminated factor preceded (cyclically) by a kept one.
  auto eliminated = [&](int i) {
    const LoopFactor& f = factors[static_cast<size_t>((i % n + n) % n)];
    return f.kind != LoopFactor::Kind::kConstant && (variables >> f.variable & 1);
  };
  auto kept_variable = [&](int i) {
    const LoopFactor& f = factors[static_cast<size_t>((i % n + n) % n)];
    return f.kind != LoopFactor::Kind::kConstant && !(variables >> f.variable & 1);
  };
  int first = -1;
  for (int i = 0; i < n && first < 0; ++i) {
    if (!eliminated(i)) continue;
    int back = i - 1;
    while (!eliminated(back) && !kept_variable(back)) --back;  // skip constants
    if (kept_variable(back)) first = i;
  }
  if (first < 0) return Status::Error("elimination: every variable of the loop would be eliminated");
  int last = first;
  int count = 0;
  for (int i = first; i < first + n; ++i) {
    if (kept_variable(i)) break;
    if (eliminated(i)) last = i, ++count;
  }
  if (count != std::popcount(variables)) {
    return Status::Error("elimination: the eliminated variables must be consecutive in the loop");
  }
  // Right side: factors first..last; left side: the rest, from last + 1 around to
  // first − 1 (a cyclic permutation of the loop, which still equals c).
  // The constants beside the run can join the right side (Eq. 6.6 keeps the one after
  // the last eliminated joint there). The conditions are the same; their linear
  // combinations, and so the trapezoid method's pruning, differ a lot (thesis §6.2.1).
  auto is_constant = [&](int i) {
    return factors[static_cast<size_t>((i % n + n) % n)].kind == LoopFactor::Kind::kConstant;
  };
  const bool leading = split == EliminationSplit::kWithLeadingConstant ||
                       split == EliminationSplit::kWithBothConstants;
  const bool trailing = split == EliminationSplit::kWithTrailingConstant ||
                        split == EliminationSplit::kWithBothConstants;
  if (trailing && is_constant(last + 1) && last + 1 < first + n - 1) last += 1;
  if (leading && is_constant(first - 1) && first - 1 > last - n + 1) first -= 1;
  if (first < 0) first += n, last += n;
  LoopSplit out;
  for (int i = first; i <= last; ++i) out.right.push_back(factors[static_cast<size_t>(i % n)]);
  for (int i = last + 1; i < first + n; ++i) {
    out.left.push_back(factors[static_cast<size_t>(i % n)]);
    out.left_index.push_back(i % n);
  }
  Monomial left_vars = 0;
  for (const LoopFactor& f : out.left) {
    if (f.kind != LoopFactor::Kind::kConstant) left_vars |= Monomial{1} << f.variable;
  }
  for (const LoopFactor& f : out.right) {
    if (f.kind != LoopFactor::Kind::kConstant) out.right_vars |= Monomial{1} << f.variable;
  }
  if (left_vars == 0 || out.right_vars == 0) {
    return Status::Error("elimination: each side needs a variable");
  }
  for (const LoopFactor& f : out.right) {
    if (f.kind == LoopFactor::Kind::kTranslationZ) {
      return Status::Error("elimination: only angles can be eliminated (a length's monomials "
                           "are not bounded by 1)");
    }
    if (f.kind == LoopFactor::Kind::kConstant &&
        std::abs(f.constant.real.w * f.constant.real.w + f.constant.real.x * f.constant.real.x +
                 f.constant.real.y * f.constant.real.y + f.constant.real.z * f.constant.real.z -
                 1.0) > 1e-12) {
      return Status::Error("elimination: a constant factor is not a unit dual quaternion");
    }
  }
  for (size_t l = 0; l < full.loops().size(); ++l) {
    if (static_cast<int>(l) != loop && (full.loops()[l].variables() & out.right_vars)) {
      return Status::Error("elimination: another loop shares the eliminated variables");
    }
  }
  return out;
}

// What the right side decides: the rows Q₂ᵀ (each a weight per component), the residue
// each leaves in units of the unit roundoff, and Eq. 6.20's recovery when it applies
// (its left side not yet set).
struct RightSideReduction {
  std::vector<std::array<double, 8>> rows;
  std::vector<double> eta;  // per row
  std::optional<PairRecovery> recovery;
  std::optional<TripleRecovery> triple_recovery;
};

// A constant as intervals that hold the exact one (its radius).
DualQuaternion<Interval> Enclosure(const LoopFactor& f) {
  DualQuaternion<Interval> out;
  for (int c = 0; c < 8; ++c) {
    const double e = f.radius.component(c);
    out.component(c) = Interval(f.constant.component(c)) + Interval(-e, e);
  }
  return out;
}

// The right side of three angles as TripleRecovery takes it (its left side not yet set).
TripleRecovery TripleRecoveryOf(const std::vector<LoopFactor>& right) {
  TripleRecovery out;
  const DualQuaternion<Interval> one{{Interval(1.0), Interval(0.0), Interval(0.0), Interval(0.0)}, {}};
  DualQuaternion<Interval> between = one;
  size_t angle = 0;
  for (const LoopFactor& f : right) {
    if (f.kind == LoopFactor::Kind::kConstant) {
      between = between * Enclosure(f);
    } else {
      out.constants[angle] = between;
      out.angles[angle++] = f.variable;
      between = one;
    }
  }
  out.constants[3] = between;
  auto turns_about_z = [](const DualQuaternion<Interval>& c) {
    return c.real.x.IsExactZero() && c.real.y.IsExactZero();
  };
  out.parallel_axes = turns_about_z(out.constants[1]) && turns_about_z(out.constants[2]);
  return out;
}

// The rank of C_r (as below: threshold 1e-12) from the loop's values at the corners of
// {0, 1}ᵏ in its k variables (EvaluateCorners): over each axis in turn, (f(0), f(1))
// becomes (f₀, f₁) of f₀ + f₁ t, which leaves the coefficient of every monomial.
template <typename Matrix>
int RankOfCorners(const std::vector<DualQuaternion<double>>& corners, int variables) {
  Matrix c(8, static_cast<Eigen::Index>(corners.size()));
  for (size_t corner = 0; corner < corners.size(); ++corner) {
    for (int r = 0; r < 8; ++r) c(r, static_cast<Eigen::Index>(corner)) = corners[corner].component(r);
  }
  for (int a = 0; a < variables; ++a) {
    for (Eigen::Index corner = 0; corner < c.cols(); ++corner) {
      if ((corner >> a) & 1) c.col(corner) -= c.col(corner ^ (Eigen::Index{1} << a));
    }
  }
  Eigen::ColPivHouseholderQR<Matrix> qr(c);
  qr.setThreshold(1e-12);
  return static_cast<int>(qr.rank());
}

int NumericRank(const LoopClosure& loop) {
  const Monomial vars = loop.variables();
  const size_t size = vars == 0 ? 0 : static_cast<size_t>(64 - std::countl_zero(vars));
  const std::vector<double> lo(size, 0.0), hi(size, 1.0);
  const std::vector<DualQuaternion<double>> corners = loop.EvaluateCorners<double>(lo, hi, 0);
  // A pair's or a triple's 4 or 8 corners on the stack (the planner refuses most
  // triples here).
  if (corners.size() <= 8) {
    return RankOfCorners<Eigen::Matrix<double, 8, Eigen::Dynamic, 0, 8, 8>>(corners, std::popcount(vars));
  }
  return RankOfCorners<Eigen::MatrixXd>(corners, std::popcount(vars));
}

StatusOr<RightSideReduction> ReduceRightSide(const std::vector<LoopFactor>& right, Monomial right_vars) {
  // The right side's constants are known within their radii, so the exact C_r lies
  // within δC_r of the computed one (the growth of its magnitudes when each constant is
  // widened by its radius), which adds Σ|Q₂ᵀ|·δC_r to the residue.
  std::vector<LoopFactor> bare = Conjugated(right), widened = bare;
  for (size_t i = 0; i < bare.size(); ++i) {
    if (bare[i].kind != LoopFactor::Kind::kConstant) continue;
    for (int c = 0; c < 8; ++c) {
      widened[i].constant.component(c) = std::abs(bare[i].constant.component(c)) + bare[i].radius.component(c);
    }
    bare[i].radius = widened[i].radius = {};
  }
  const LoopClosure bare_loop(bare), widened_loop(widened);
  // Most right sides the planner tries are refused (three axes that do not meet: every
  // triple of a general 6R loop, five of PUMA's six): C_r's rank from the product's
  // values at the corners t ∈ {0, 1}ᵏ, which determine its multi-affine coefficients,
  // refuses them before the symbolic expansion below (230k instructions per triple on
  // PUMA 560, most of a one-off solve's planner).
  if (NumericRank(bare_loop) >= 8) {
    return Status::Error("elimination: the right side spans every component");
  }
  // C_r: the eight components of R̄ over the monomials of the right-hand variables
  // (with those the radii reach, which the magnitudes show).
  const DualQuaternion<MultiAffinePolynomial> r = LoopClosure(Conjugated(right)).Expand();
  std::map<Monomial, int> columns;
  for (int c = 0; c < 8; ++c) {
    for (const auto& term : r.component(c).terms()) columns.emplace(term.monomial, 0);
  }
  // The magnitudes' expansions are most of a refused right side's cost (three axes that
  // do not meet): where R̄ has every monomial of its variables already they add no
  // column, so they wait until the rank has not refused it.
  std::optional<DualQuaternion<MultiAffinePolynomial>> r_hi;
  if (columns.size() < (size_t{1} << std::popcount(right_vars))) {
    r_hi = widened_loop.ExpandMagnitudes();
    for (int c = 0; c < 8; ++c) {
      for (const auto& term : r_hi->component(c).terms()) columns.emplace(term.monomial, 0);
    }
  }
  int next = 0;
  for (auto& [m, col] : columns) col = next++;
  Eigen::MatrixXd cr = Eigen::MatrixXd::Zero(8, next);
  for (int c = 0; c < 8; ++c) {
    for (const auto& term : r.component(c).terms()) cr(c, columns[term.monomial]) = term.coefficient;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(cr);
  qr.setThreshold(1e-12);
  const int rank = static_cast<int>(qr.rank());
  if (rank >= 8) return Status::Error("elimination: the right side spans every component");
  if (!r_hi) r_hi = widened_loop.ExpandMagnitudes();
  const DualQuaternion<MultiAffinePolynomial> r_lo = bare_loop.ExpandMagnitudes();
  Eigen::MatrixXd cr_delta = Eigen::MatrixXd::Zero(8, next);
  const double gamma = widened_loop.ExpansionRounding();
  for (int c = 0; c < 8; ++c) {
    for (const auto& term : r_hi->component(c).terms()) {
      const double grown = term.coefficient - r_lo.component(c).Coefficient(term.monomial);
      cr_delta(c, columns[term.monomial]) = std::max(0.0, grown) + 2 * gamma * term.coefficient;
    }
  }
  RightSideReduction out;
  if (std::popcount(right_vars) == 2 && next == 4 && rank == 4) {
    // Eq. 6.20 with C_r⁺ for R⁻¹Q₁ᵀ; the columns are the monomials 1, t_a, t_b, t_a t_b.
    const Eigen::MatrixXd pinv = cr.completeOrthogonalDecomposition().pseudoInverse();
    const Eigen::MatrixXd defect = pinv * cr - Eigen::MatrixXd::Identity(4, 4);
    const double rounding = 1e-13 * (pinv.cwiseAbs() * cr.cwiseAbs()).rowwise().sum().maxCoeff();
    // The radii of the right side's constants (δC_r) add |C_r⁺|·δC_r.
    const double error = defect.cwiseAbs().rowwise().sum().maxCoeff() + rounding +
                         (pinv.cwiseAbs() * cr_delta).rowwise().sum().maxCoeff();
    if (pinv.allFinite() && error < 0.25) {
      PairRecovery recovery;
      recovery.a = std::countr_zero(right_vars);
      recovery.b = 63 - std::countl_zero(right_vars);
      for (int i = 0; i < 4; ++i) {
        for (int c = 0; c < 8; ++c) recovery.pseudo_inverse[static_cast<size_t>(8 * i + c)] = pinv(i, c);
      }
      recovery.inverse_error = error;
      out.recovery = std::move(recovery);
    }
  }
  // SplitLoop has refused lengths, so three variables are three angles.
  if (std::popcount(right_vars) == 3) out.triple_recovery = TripleRecoveryOf(right);
  const Eigen::MatrixXd q = qr.householderQ();
  const Eigen::MatrixXd q2 = q.rightCols(8 - rank);
  // At a solution, Q₂ᵀ L = c′ Q₂ᵀ C_r t_r, which vanishes only in exact arithmetic. Its
  // size is at most Σ|Q₂ᵀC_r| · |c′ t_r|, and |c′ t_r| ≤ |L|: every right-hand monomial
  // is at most 1 in a chart (|t| ≤ 1) and |c′| = |L₀|/|R₀| ≤ |L₀| for unit constants (the
  // rotation parts' norms; |1 + t k| ≥ 1). That residue, a row's sum over the monomials,
  // and the roundings of the combination enter its bound as multiples of the unit
  // roundoff.
  const Eigen::MatrixXd residue = (q2.transpose() * cr).cwiseAbs() + q2.transpose().cwiseAbs() * cr_delta;
  for (int row = 0; row < 8 - rank; ++row) {
    std::array<double, 8> w{};
    for (int c = 0; c < 8; ++c) w[static_cast<size_t>(c)] = q2(c, row);
    out.rows.push_back(w);
    out.eta.push_back(residue.row(row).sum() / kUnitRoundoff + 32.0);
  }
  return out;
}

// The reduced equations Q₂ᵀ L = 0 (`rows`, with residues `eta`) from the left side's
// expansion `l`, its magnitudes and its rounding bound.
StatusOr<std::vector<Equation>> ReducedEquations(const DualQuaternion<MultiAffinePolynomial>& l,
                                                 const DualQuaternion<MultiAffinePolynomial>& l_mag,
                                                 double left_gamma, const std::vector<std::array<double, 8>>& rows,
                                                 const std::vector<double>& eta) {
  std::vector<Equation> equations;
  // The rows' sums on dense coefficients over the monomials of L's components: each
  // coefficient is summed in component order, as the sums of scaled polynomials did
  // (a missing term adds nothing, a zero sum is dropped at the end), so the result is
  // the same, bit for bit, without a polynomial allocated per term of the sum.
  std::vector<Monomial> monomials;
  for (int c = 0; c < 8; ++c) {
    for (const auto& t : l.component(c).terms()) monomials.push_back(t.monomial);
    for (const auto& t : l_mag.component(c).terms()) monomials.push_back(t.monomial);
  }
  std::sort(monomials.begin(), monomials.end());
  monomials.erase(std::unique(monomials.begin(), monomials.end()), monomials.end());
  const auto position = [&](Monomial m) {
    return static_cast<size_t>(std::lower_bound(monomials.begin(), monomials.end(), m) - monomials.begin());
  };
  std::array<std::vector<std::pair<size_t, double>>, 8> at, at_mag;  // per component: (position, coefficient)
  for (int c = 0; c < 8; ++c) {
    for (const auto& t : l.component(c).terms()) at[c].push_back({position(t.monomial), t.coefficient});
    for (const auto& t : l_mag.component(c).terms()) at_mag[c].push_back({position(t.monomial), t.coefficient});
  }
  const auto sparse = [&](const std::vector<double>& dense) {
    std::vector<MultiAffinePolynomial::Term> terms;
    for (size_t k = 0; k < dense.size(); ++k) {
      if (dense[k] != 0.0) terms.push_back({monomials[k], dense[k]});
    }
    return MultiAffinePolynomial::FromSortedTerms(std::move(terms));
  };
  std::vector<double> sum(monomials.size()), sum_mag(monomials.size());
  // The bound is left_gamma · mag: a row's residue (eta unit roundoffs per unit of |L|)
  // enters mag divided by left_gamma / u, so that the bound counts it once
  // (docs/ARCHITECTURE.md, "Rounding").
  for (size_t row = 0; row < rows.size(); ++row) {
    const std::array<double, 8>& w = rows[row];
    const double residue_weight = eta[row] * kUnitRoundoff / left_gamma;
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(sum_mag.begin(), sum_mag.end(), 0.0);
    for (int c = 0; c < 8; ++c) {
      const double weight = w[static_cast<size_t>(c)];
      if (weight != 0.0) {
        for (const auto& [k, coefficient] : at[c]) sum[k] += coefficient * weight;
      }
      const double weight_mag = std::abs(weight) + residue_weight;
      if (weight_mag != 0.0) {
        for (const auto& [k, coefficient] : at_mag[c]) sum_mag[k] += coefficient * weight_mag;
      }
    }
    const MultiAffinePolynomial p = sparse(sum), mag = sparse(sum_mag);
    // A combination that is zero within its own rounding bound vanishes identically.
    if (VanishesWithinRounding(p, mag, left_gamma)) continue;
    equations.push_back({p, mag, 0, -1, false});
  }
  if (equations.empty()) return Status::Error("elimination: no equation is left");
  return equations;
}

}  // namespace

StatusOr<LoopReduction> ReduceLoop(const EquationSystem& full, const LoopElimination& elimination) {
  StatusOr<LoopSplit> split = SplitLoop(full, elimination);
  if (!split.ok()) return split.status();
  StatusOr<RightSideReduction> right = ReduceRightSide(split->right, split->right_vars);
  if (!right.ok()) return right.status();
  // The left side is expanded only now: a right side that spans every component (three
  // axes that do not meet) is refused before the larger expansion.
  LoopReduction result{elimination, LoopClosure(split->left), {}, std::move(right->recovery),
                       std::move(right->triple_recovery)};
  if (result.recovery) result.recovery->left = result.left;
  if (result.triple_recovery) result.triple_recovery->left = result.left;
  StatusOr<std::vector<Equation>> equations = ReducedEquations(
      result.left.Expand(), result.left.ExpandMagnitudes(), result.left.ExpansionRounding(), right->rows, right->eta);
  if (!equations.ok()) return equations.status();
  result.equations = std::move(equations).value();
  return result;
}

StatusOr<SlottedLoopReduction> SlottedLoopReduction::Create(const EquationSystem& full,
                                                           const LoopElimination& elimination, int slot) {
  StatusOr<LoopSplit> split = SplitLoop(full, elimination);
  if (!split.ok()) return split.status();
  const auto at = std::find(split->left_index.begin(), split->left_index.end(), slot);
  if (at == split->left_index.end()) {
    return Status::Error("elimination: the slot is on the eliminated side");
  }
  StatusOr<RightSideReduction> right = ReduceRightSide(split->right, split->right_vars);
  if (!right.ok()) return right.status();
  SlottedLoopReduction out;
  out.elimination_ = elimination;
  out.left_ = ConstantSlotExpansion(split->left, static_cast<int>(at - split->left_index.begin()));
  out.rows_ = std::move(right->rows);
  out.eta_ = right->eta;
  out.recovery_ = std::move(right->recovery);
  out.triple_recovery_ = std::move(right->triple_recovery);
  return out;
}

StatusOr<LoopReduction> SlottedLoopReduction::Fill(const DualQuaternion<double>& value,
                                                  const DualQuaternion<double>& radius) const {
  LoopReduction result{elimination_, left_.Loop(value, radius), {}, recovery_, triple_recovery_};
  if (result.recovery) result.recovery->left = result.left;
  if (result.triple_recovery) result.triple_recovery->left = result.left;
  StatusOr<std::vector<Equation>> equations = ReducedEquations(
      left_.Expand(value), left_.ExpandMagnitudes(value, radius), left_.ExpansionRounding(), rows_, eta_);
  if (!equations.ok()) return equations.status();
  result.equations = std::move(equations).value();
  return result;
}

StatusOr<EliminatedSystem> EliminateVariables(const EquationSystem& full,
                                              const std::vector<LoopElimination>& eliminations) {
  if (eliminations.empty()) return Status::Error("elimination: nothing to eliminate");
  const int loops = static_cast<int>(full.loops().size());
  std::vector<bool> named(static_cast<size_t>(loops), false);
  std::vector<LoopReduction> reductions;
  for (const LoopElimination& e : eliminations) {
    if (e.loop < 0 || e.loop >= loops) return Status::Error("elimination: no such loop");
    if (named[e.loop]) return Status::Error("elimination: a loop is named twice");
    StatusOr<LoopReduction> r = ReduceLoop(full, e);
    if (!r.ok()) return r.status();
    named[e.loop] = true;
    reductions.push_back(std::move(r).value());
  }
  return AssembleElimination(full, reductions);
}

StatusOr<EliminatedSystem> AssembleElimination(const EquationSystem& full,
                                               const std::vector<LoopReduction>& reductions) {
  if (reductions.empty()) return Status::Error("elimination: nothing to eliminate");
  const int loops = static_cast<int>(full.loops().size());
  std::vector<const LoopReduction*> reduced(static_cast<size_t>(loops), nullptr);
  Monomial eliminated = 0;
  std::vector<LoopElimination> eliminations;
  for (const LoopReduction& r : reductions) {
    const int loop = r.elimination.loop;
    if (loop < 0 || loop >= loops) return Status::Error("elimination: no such loop");
    if (reduced[loop]) return Status::Error("elimination: a loop is named twice");
    eliminated |= r.elimination.variables;
    reduced[loop] = &r;
    eliminations.push_back(r.elimination);
  }
  // Reduced numbering: the kept variables in order.
  EliminatedSystem result{EquationSystem({}, {}, {}), {}, eliminated, std::move(eliminations), {}, {}};
  for (const LoopReduction& r : reductions) {
    result.recoveries.push_back(r.recovery);
    result.triple_recoveries.push_back(r.triple_recovery);
  }
  std::vector<int> index(static_cast<size_t>(full.num_variables()), -1);
  std::vector<Variable> kept_variables;
  for (int i = 0; i < full.num_variables(); ++i) {
    if (eliminated >> i & 1) continue;
    index[i] = static_cast<int>(result.kept.size());
    result.kept.push_back(i);
    kept_variables.push_back(full.variables()[i]);
  }
  // Each eliminated loop becomes its left side and reduced equations; the other loops
  // and their equations stay as they are.
  std::vector<LoopClosure> closures;
  std::vector<Equation> equations;
  for (int l = 0; l < loops; ++l) {
    const int at = static_cast<int>(closures.size());
    if (reduced[l]) {
      closures.push_back(Renamed(reduced[l]->left, index));
      for (const Equation& e : reduced[l]->equations) {
        equations.push_back({e.polynomial.RenameVariables(index), e.magnitudes.RenameVariables(index), at, -1,
                             e.redundant});
      }
    } else {
      closures.push_back(Renamed(full.loops()[l], index));
      for (const Equation& e : full.equations()) {
        if (e.loop != l) continue;
        equations.push_back({e.polynomial.RenameVariables(index), e.magnitudes.RenameVariables(index), at,
                             e.component, e.redundant});
      }
    }
  }
  result.reduced = EquationSystem(std::move(kept_variables), std::move(closures), std::move(equations),
                                  full.length_unit());
  return result;
}

StatusOr<EliminatedSystem> EliminatePairsRedundantly(const EquationSystem& full,
                                                     const std::vector<LoopElimination>& pairs) {
  if (pairs.empty()) return Status::Error("elimination: no pair given");
  std::vector<LoopReduction> reductions;
  for (const LoopElimination& p : pairs) {
    if (p.loop != pairs.front().loop) return Status::Error("elimination: the pairs are not all in one loop");
    StatusOr<LoopReduction> r = ReduceLoop(full, p);
    if (!r.ok()) return r.status();
    reductions.push_back(std::move(r).value());
  }
  return AssembleRedundantPairs(full, reductions);
}

StatusOr<EliminatedSystem> AssembleRedundantPairs(const EquationSystem& full,
                                                  const std::vector<LoopReduction>& pairs) {
  if (pairs.empty()) return Status::Error("elimination: no pair given");
  const int loop = pairs.front().elimination.loop;
  if (loop < 0 || loop >= static_cast<int>(full.loops().size())) {
    return Status::Error("elimination: no such loop");
  }
  std::vector<LoopClosure> closures = full.loops();
  std::vector<Equation> equations;
  for (const Equation& e : full.equations()) {
    if (e.loop != loop) equations.push_back(e);
  }
  Monomial covered = 0;
  for (const LoopReduction& p : pairs) {
    if (p.elimination.loop != loop) return Status::Error("elimination: the pairs are not all in one loop");
    const int at = static_cast<int>(closures.size());
    closures.push_back(p.left);
    for (const Equation& reduced : p.equations) {
      Equation e = reduced;
      e.loop = at;
      covered |= e.polynomial.variables();
      equations.push_back(std::move(e));
    }
  }
  if ((full.loops()[loop].variables() & ~covered) != 0) {
    return Status::Error("elimination: a variable of the loop is in no reduced equation");
  }
  EliminatedSystem result{EquationSystem(full.variables(), std::move(closures), std::move(equations),
                                         full.length_unit()),
                          {}, 0, {}, {}, {}};
  for (int i = 0; i < full.num_variables(); ++i) result.kept.push_back(i);
  return result;
}

StatusOr<EliminatedSystem> EliminateVariables(const EquationSystem& full, int loop,
                                              Monomial variables, EliminationSplit split) {
  return EliminateVariables(full, std::vector<LoopElimination>{{loop, variables, split}});
}

}  // namespace constraint
