#ifndef CONSTRAINT_SYSTEM_ANGLE_CHART_H_
#define CONSTRAINT_SYSTEM_ANGLE_CHART_H_

#include <numbers>
#include <vector>

#include "constraint/algebra/range.h"

namespace constraint {

/// The two charts of an angle (docs/ARCHITECTURE.md, "Variables and charts"). In the near chart
/// θ = 2 atan(t); in the far chart θ = 2 atan(t') + π, which multiplies the joint's
/// rotation r_z(t') by the constant k. With t, t' ∈ [-1, 1] the two cover the circle.
enum class AngleChart { kNear = 0, kFar = 1 };

/// One interval of the chart variable that, with its chart, covers part of a range.
struct ChartPiece {
  AngleChart chart = AngleChart::kNear;
  double t_lo = -1.0;
  double t_hi = 1.0;
};

/// Pieces whose union covers the angles of `range` (radians, taken modulo 2π; a
/// range of width ≥ 2π is the whole circle). Bounds are rounded outward, so the
/// cover never misses an angle of the range. A non-degenerate range yields no
/// degenerate piece; a degenerate range (lo = hi) yields one point piece.
std::vector<ChartPiece> ChartPieces(const Range& range);

/// The angle in (-π, π] of chart coordinate t.
double AngleFromChart(AngleChart chart, double t);

/// The angle of chart coordinate t without wrapping: in [-π/2, π/2] for the near
/// chart and [π/2, 3π/2] for the far one (so intervals map to intervals).
double UnwrappedAngleFromChart(AngleChart chart, double t);

/// θ wrapped into (-π, π].
double WrapAngle(double theta);

}  // namespace constraint

#endif  // CONSTRAINT_SYSTEM_ANGLE_CHART_H_
