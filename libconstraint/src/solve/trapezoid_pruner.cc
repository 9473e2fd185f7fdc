#include "constraint/solve/trapezoid_pruner.h"

#include <algorithm>
#include <array>
#include <vector>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace constraint {
namespace {

// {s ∈ [0, 1] : p + (q − p) s ≤ bound}, as [*s_lo, *s_hi]; false if empty.
bool BelowOnSegment(double p, double q, double bound, double* s_lo, double* s_hi) {
  if (p <= bound && q <= bound) return true;
  if (p > bound && q > bound) return false;
  const double s = (bound - p) / (q - p);  // the crossing; q ≠ p here
  if (p <= bound) {
    *s_hi = std::min(*s_hi, s);
  } else {
    *s_lo = std::max(*s_lo, s);
  }
  return true;
}

}  // namespace

PruneOutcome Pruner::Prune(BoxView box) const {
  for (int i = 0; i < box.num_variables(); ++i) {
    if (!(box.lo()[i] <= box.hi()[i])) {
      throw std::invalid_argument("Pruner::Prune: box with lo > hi (or NaN) on axis " +
                                  std::to_string(i));
    }
  }
  return DoPrune(box);
}

bool ClipTrapezoid(const FaceBounds& faces, double error, double* lo, double* hi) {
  const double l = *lo, u = *hi, width = u - l;
  if (!(width > 0.0)) {
    // A point interval: f ranges over [lo_min, lo_max] there.
    return faces.lo_min <= error && faces.lo_max >= -error;
  }
  double s_lo = 0.0, s_hi = 1.0;
  // Lower edge ≤ error and upper edge ≥ −error (i.e. −upper ≤ error).
  if (!BelowOnSegment(faces.lo_min, faces.hi_min, error, &s_lo, &s_hi)) return false;
  if (!BelowOnSegment(-faces.lo_max, -faces.hi_max, error, &s_lo, &s_hi)) return false;
  if (s_lo > s_hi) return false;
  // Rounding of the crossings and of l + s·width is covered by a few ulps outward.
  const double slack = 4 * std::numeric_limits<double>::epsilon() * (std::abs(l) + std::abs(u));
  if (s_lo > 0.0) *lo = std::max(l, l + s_lo * width - slack);
  if (s_hi < 1.0) *hi = std::min(u, l + s_hi * width + slack);
  return true;
}

PruneOutcome TrapezoidPruner::DoPrune(BoxView box) const {
  constexpr int kStackTable = 1 << 10;
  std::array<double, kStackTable> stack_scratch;
  std::vector<double> heap_scratch;
  std::array<FaceBounds, CornerTableLayout::kMaxTableVariables> faces;
  for (int j = 0; j < box.num_equations(); ++j) {
    box.Refresh(j);
    const CornerTable table = box.table(j);
    const double error = box.ErrorBound(j);
    const int nj = static_cast<int>(table.variables.size());
    double* scratch = stack_scratch.data();
    if (table.size() > kStackTable) {
      heap_scratch.resize(table.size());
      scratch = heap_scratch.data();
    }
    ComputeAllFaceBounds(table.values, nj, faces.data(), scratch);
    // All axes of one equation are clipped from the same table (thesis Alg. 3.2):
    // the table of a box bounds f on every sub-box too.
    for (int k = 0; k < nj; ++k) {
      const int v = table.variables[k];
      double lo = table.lo[k], hi = table.hi[k];
      if (!ClipTrapezoid(faces[k], error, &lo, &hi)) return PruneOutcome::kEmpty;
      box.lo()[v] = lo;
      box.hi()[v] = hi;
    }
  }
  return PruneOutcome::kReduced;
}

}  // namespace constraint
