// Internal to the solver: upper bounds of sums computed in double, shared by Krawczyk's
// operator (krawczyk.cc) and its contractor.
#ifndef CONSTRAINT_SRC_SEARCH_ROUNDING_BOUNDS_H_
#define CONSTRAINT_SRC_SEARCH_ROUNDING_BOUNDS_H_

#include <limits>

#include "constraint/algebra/interval.h"

namespace constraint::rounding {

// A sum of at most 2^30 non-negative products of at most 64 factors, each rounded to
// nearest, is within (2^30 + 64)u < 1.2e-7 of the exact one relatively: radii (which
// only need to be upper bounds) are scaled by this margin and the smallest normal added.
inline constexpr double kBoundMargin = 1 + 2e-7;

// x as an upper bound of a non-negative sum computed in double.
inline double Above(double x) { return x * kBoundMargin + std::numeric_limits<double>::min(); }

// γ_k = k u / (1 − k u), a little above.
inline double Gamma(double k) { return 1.01 * k * kUnitRoundoff / (1 - k * kUnitRoundoff); }

}  // namespace constraint::rounding

#endif  // CONSTRAINT_SRC_SEARCH_ROUNDING_BOUNDS_H_
