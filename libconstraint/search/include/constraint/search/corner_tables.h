#ifndef CONSTRAINT_SEARCH_CORNER_TABLES_H_
#define CONSTRAINT_SEARCH_CORNER_TABLES_H_

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "constraint/algebra/multi_affine_polynomial.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// Where each part of a box's search state sits in one flat block of doubles, so a
/// box is copied with one memcpy and the search stack is a contiguous arena.
///
/// Block: [chart mask][share][lo × n][hi × n], then per equation j over its n_j
/// variables: [table lo × n_j][table hi × n_j][updates][initial error][scale]
/// [corner values × 2^n_j]. Corner c holds f at the corner whose k-th variable is at
/// its upper bound iff bit k of c is set (the Bernstein control points, Eq. 3.9).
class CornerTableLayout {
 public:
  /// @throws std::invalid_argument if an equation has more than kMaxTableVariables.
  explicit CornerTableLayout(const EquationSystem& system);

  static constexpr int kMaxTableVariables = 20;

  int num_variables() const { return n_; }
  int num_equations() const { return static_cast<int>(variables_.size()); }
  int block_size() const { return block_size_; }
  /// The variables of equation j, in table-axis order.
  std::span<const int> variables(int j) const { return variables_[j]; }
  int offset(int j) const { return offsets_[j]; }
  /// Equation j's near-chart coefficients over its table's axes, densely (entry Σ 2^a
  /// holds the coefficient of the monomial of axes a), and those of its magnitude bound:
  /// formed once here, so that each root box only copies them into its charts.
  std::span<const double> coefficients(int j) const { return coefficients_[j]; }
  std::span<const double> magnitudes(int j) const { return magnitudes_[j]; }

 private:
  int n_ = 0;
  int block_size_ = 0;
  std::vector<std::vector<int>> variables_;
  std::vector<int> offsets_;
  std::vector<std::vector<double>> coefficients_, magnitudes_;
};

/// The corner table of one equation inside a box block.
struct CornerTable {
  std::span<const int> variables;  ///< System variable of each axis.
  double* lo;                      ///< Bounds the values are for, per axis.
  double* hi;
  double* updates;        ///< Number of interpolations applied since the exact values.
  double* initial_error;  ///< Bound on the error of the exact-evaluation values.
  double* scale;          ///< Bound on |f| over the root box, for the update error.
  double* values;         ///< 2^n_j corner values.
  int size() const { return 1 << variables.size(); }
};

/// A mutable view of one box block. Cheap to copy; does not own the block.
class BoxView {
 public:
  BoxView(const CornerTableLayout& layout, double* block) : layout_(&layout), block_(block) {}

  const CornerTableLayout& layout() const { return *layout_; }
  int num_variables() const { return layout_->num_variables(); }
  int num_equations() const { return layout_->num_equations(); }
  Monomial far_charts() const;
  void set_far_charts(Monomial mask);
  /// Share of the whole search volume this box stands for (for progress reports).
  double& share() { return block_[1]; }
  double* lo() { return block_ + 2; }
  double* hi() { return block_ + 2 + num_variables(); }
  const double* lo() const { return block_ + 2; }
  const double* hi() const { return block_ + 2 + num_variables(); }
  double MaxWidth() const;

  CornerTable table(int j) const {
    const std::span<const int> vars = layout_->variables(j);
    double* p = block_ + layout_->offset(j);
    const int nj = static_cast<int>(vars.size());
    return {vars, p, p + nj, p + 2 * nj, p + 2 * nj + 1, p + 2 * nj + 2, p + 2 * nj + 3};
  }
  /// Brings table j to the box's current bounds by interpolating along each axis
  /// that changed (docs/ARCHITECTURE.md, "Corner tables"): O(2^n_j) per changed axis.
  void Refresh(int j);
  /// A bound on |computed − exact| for every corner value of table j.
  double ErrorBound(int j) const {
    const double* p = block_ + layout_->offset(j) + 2 * layout_->variables(j).size();
    return p[1] + p[0] * kUpdateErrorFactor * p[2];  // initial + updates · factor · scale
  }

  /// Error added by one interpolation step, relative to the scale of the values:
  /// f_lo + s (f_hi − f_lo) costs three roundings (≤ 4u·scale), and the rounding of s
  /// moves the interpolated corner off the stored bound by ≤ 2u·width (≤ 4u·scale
  /// more). Twice their sum leaves a margin.
  static constexpr double kUpdateErrorFactor = 8 * std::numeric_limits<double>::epsilon();

 private:
  const CornerTableLayout* layout_;
  double* block_;
};

/// Updates `values` (2^n entries) from the axis-k interval [lo, hi] to [new_lo, new_hi]
/// ⊆ [lo, hi]: f_lo' = (1−s_l) f_lo + s_l f_hi, f_hi' = (1−s_u) f_lo + s_u f_hi.
void InterpolateAxis(double* values, int n, int k, double lo, double hi, double new_lo,
                     double new_hi);

/// Minimum and maximum of the corner values on the two faces of axis k (Eqs. 3.23–3.26).
struct FaceBounds {
  double lo_min, lo_max, hi_min, hi_max;
};
FaceBounds ComputeFaceBounds(const double* values, int n, int k);

/// The face bounds of every axis at once, in about 4·2^n operations instead of
/// n·2^(n+1): the faces of the last axis are the two halves of the table, and the
/// faces of the others are those of the element-wise min (max) of the halves.
/// `scratch` must hold 2^n doubles.
void ComputeAllFaceBounds(const double* values, int n, FaceBounds* out, double* scratch);

/// Equation j's coefficients over layout.variables(j), densely as
/// CornerTableLayout::coefficients, put in the charts `far_charts` (as
/// EquationSystem::ChartPolynomial). `layout` must be `system`'s.
std::vector<double> ChartCoefficients(const EquationSystem& system, const CornerTableLayout& layout, int j,
                                      Monomial far_charts);

/// Fills the tables of a root box from the system's near-chart equations, put in the
/// box's charts on the layout's dense coefficients (as EquationSystem::ChartPolynomial,
/// with no polynomial built); `box`'s layout must be `system`'s. Values are computed in
/// floating point and given a rigorous error bound from the magnitude polynomials
/// (error ≤ γ_K Σ|a_m||x^m|, K from the number of loop factors).
void InitializeTables(const EquationSystem& system, BoxView box);

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_CORNER_TABLES_H_
