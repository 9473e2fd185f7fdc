#ifndef CONSTRAINT_SEARCH_COUPLING_CONTRACTOR_H_
#define CONSTRAINT_SEARCH_COUPLING_CONTRACTOR_H_

#include <memory>
#include <string>
#include <vector>

#include "constraint/search/contractor.h"
#include "constraint/system/coupling_equation.h"
#include "constraint/system/equation_system.h"

namespace constraint {

/// Options of CouplingContractor; the defaults are the sound contractor.
struct CouplingContractorOptions {
  /// Test hook for the mutation test only: moves every bound the contractor computes this
  /// many ulps inward, which breaks its outward rounding (a root on a bound is lost).
  int inward_ulps = 0;
};

/// Contracts a box by one coupling q_b = ratio · q_a + offset (docs/ARCHITECTURE.md,
/// "Couplings"): θ = 2 atan(t) is monotone in each chart, so the angles of a box side are
/// an interval, and the coupling maps the interval of one side onto the other exactly,
/// in outward-rounded interval arithmetic, in both directions (b from a, a from b).
/// Turns are accounted for: an angle q_b is taken modulo 2π (an image a turn wide or more
/// contracts nothing), and the values of q_a within its turn may be two intervals; the
/// hull of the pieces is kept, so no root is lost.
class CouplingContractor final : public Contractor {
 public:
  /// @throws std::invalid_argument if `coupling` is not an index of system.couplings().
  CouplingContractor(const EquationSystem& system, int coupling,
                     CouplingContractorOptions options = {});
  Monomial variables() const override { return mask_; }
  std::string name() const override { return "coupling"; }

  /// The contraction on plain bounds (chart coordinates; angles in `far_charts` in the far
  /// chart): returns false if no point of the box satisfies the coupling.
  bool ContractBounds(double* lo, double* hi, Monomial far_charts) const;

 private:
  PruneOutcome DoContract(BoxView box, Monomial changed) const override;

  CouplingEquation equation_;
  double scale_b_ = 1.0;
  Monomial mask_ = 0;
  CouplingContractorOptions options_;
};

/// One CouplingContractor per coupling of `system`.
std::vector<std::unique_ptr<Contractor>> CouplingContractors(const EquationSystem& system,
                                                             CouplingContractorOptions options = {});

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_COUPLING_CONTRACTOR_H_
