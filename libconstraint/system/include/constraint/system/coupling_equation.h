#ifndef CONSTRAINT_SYSTEM_COUPLING_EQUATION_H_
#define CONSTRAINT_SYSTEM_COUPLING_EQUATION_H_

#include <span>
#include <vector>

#include "constraint/algebra/interval.h"
#include "constraint/algebra/multi_affine_polynomial.h"
#include "constraint/system/angle_chart.h"
#include "constraint/system/variable.h"

namespace constraint {

/// A coupling as an equation of a system (docs/ARCHITECTURE.md, "Couplings"):
/// g = q_b − ratio · q_a − offset = 0, plus a whole number of turns when q_b is an angle.
/// q_a is an angle, read in [a_turn_start, a_turn_start + 2π) (its joint's range, which
/// the variable's search range lies in); q_b an angle (modulo one turn) or a length
/// (joint value = Variable::scale × search coordinate). Either side may be a constant
/// instead of a variable (a driven or held side that could not be substituted away).
/// Not multi-affine in t = tan(θ/2): the search contracts it (CouplingContractor) and
/// certifies it with the closure equations (KrawczykProves).
struct CouplingEquation {
  int a = -1;            ///< Variable of the driving side, or -1: the constant a_value.
  int b = -1;            ///< Variable of the driven side, or -1: the constant b_value.
  double a_value = 0.0;  ///< Joint value of a constant a (already within its turn).
  double b_value = 0.0;  ///< Joint value of a constant b.
  bool b_is_angle = true;
  double ratio = 1.0;
  double offset = 0.0;
  double a_turn_start = -std::numbers::pi;  ///< q_a ∈ [a_turn_start, a_turn_start + 2π).
};

/// An enclosure of the unwrapped angles 2 atan(t) (+ π in the far chart) of t ∈ [t_lo, t_hi]
/// (outward rounded: atan and π within two ulps).
Interval ChartAngleEnclosure(AngleChart chart, double t_lo, double t_hi);

/// Narrows [*t_lo, *t_hi] to the t whose unwrapped angle (as ChartAngleEnclosure) may lie in
/// `theta`: the new bounds are rounded outward (tan within two ulps) and moved a further
/// `inward_ulps` inward (0 but in the contractor's mutation test), and never leave the
/// old interval. Returns false if nothing is left.
bool NarrowChartToAngles(AngleChart chart, Interval theta, double* t_lo, double* t_hi,
                         int inward_ulps = 0);

/// 2π as an interval that contains it.
Interval TwoPiInterval();

/// The hull of ⋃ₖ (x + k·period) ∩ target over every integer k (period > 0, an interval
/// that holds the exact period), or nothing when it is empty. When x is at least one period
/// wide every k is needed: the result is the target. When more than 4096 values of k
/// would be needed the result is the target too (sound, no contraction).
/// @returns false if the union is empty.
bool PeriodicHull(Interval x, Interval period, Interval target, Interval* hull);

/// The pieces (q + 2πk) ∩ [turn_start, turn_start + 2π] of an angle interval q, each with
/// its k (at most three); the values a driving side reads (CouplingEquation::a_turn_start).
struct TurnPiece {
  Interval values;
  int turns = 0;
};
std::vector<TurnPiece> WithinTurn(Interval q, double turn_start);

/// g and its derivatives at the point x (chart coordinates, charts `far_charts`): the
/// whole number of turns subtracted when q_b is an angle is the nearest. d_a, d_b
/// (optional) receive ∂g/∂x_a and ∂g/∂x_b: −ratio · 2/(1+t_a²) and 2/(1+t_b²) for angles,
/// Variable::scale for a length.
double CouplingResidualAt(const CouplingEquation& e, const std::vector<Variable>& variables,
                          Monomial far_charts, std::span<const double> x, double* d_a = nullptr,
                          double* d_b = nullptr);

}  // namespace constraint

#endif  // CONSTRAINT_SYSTEM_COUPLING_EQUATION_H_
