#ifndef CONSTRAINT_SYSTEM_BOX_H_
#define CONSTRAINT_SYSTEM_BOX_H_

#include <vector>

#include "constraint/algebra/multi_affine_polynomial.h"

namespace constraint {

/// An axis-aligned box in chart coordinates (t for angles, d for lengths), with the
/// chart of every angle variable. Copyable value type.
struct Box {
  std::vector<double> lo;
  std::vector<double> hi;
  Monomial far_charts = 0;  ///< Angle variables searched in their far chart.

  int size() const { return static_cast<int>(lo.size()); }
  double MaxWidth() const;
  std::vector<double> Center() const;
  bool Contains(const std::vector<double>& x, double tolerance = 0.0) const;
};

/// A box the search could not reduce below σ without finding it empty.
struct SolutionBox {
  Box box;
  bool verified = false;  ///< Miranda's test or Newton from the centre (thesis §3.3).
  bool miranda = false;   ///< Miranda's test held (with rounding accounted for).
  /// Newton from the centre (primary equations): its limit when it converged near
  /// the box, for the analysis to refine and cluster without iterating again.
  bool refined = false;
  std::vector<double> refined_point;
  int jacobian_rank = 0;  ///< At refined_point.
  double refined_residual = 0.0;
  /// Krawczyk's test proved that this box holds exactly one root of the primary
  /// equations, near refined_point, and the box is within 10⁻¹¹ (1 + |x|) of it (a
  /// phase-2 box settled without a search): the analysis takes it as the certificate.
  bool unique_root = false;
};

}  // namespace constraint

#endif  // CONSTRAINT_SYSTEM_BOX_H_
