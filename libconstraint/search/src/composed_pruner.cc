#include "constraint/search/composed_pruner.h"

#include <span>
#include <stdexcept>

#include <boost/container/small_vector.hpp>

namespace constraint {
namespace {

// The variables whose bounds differ from old_lo, old_hi.
Monomial ChangedMask(const double* lo, const double* hi, std::span<const double> old_lo,
                     std::span<const double> old_hi) {
  Monomial changed = 0;
  for (size_t i = 0; i < old_lo.size(); ++i) {
    if (lo[i] != old_lo[i] || hi[i] != old_hi[i]) changed |= Monomial{1} << i;
  }
  return changed;
}

}  // namespace

ComposedPruner::ComposedPruner(std::unique_ptr<Pruner> base,
                               std::vector<std::unique_ptr<Contractor>> contractors, int max_rounds)
    : base_(std::move(base)), contractors_(std::move(contractors)), max_rounds_(max_rounds) {
  if (!base_) throw std::invalid_argument("ComposedPruner: base pruner is null");
  for (const auto& c : contractors_) {
    if (!c) throw std::invalid_argument("ComposedPruner: a contractor is null");
  }
  if (max_rounds_ < 1) throw std::invalid_argument("ComposedPruner: max_rounds must be at least 1");
}

std::string ComposedPruner::name() const {
  std::string name = base_->name();
  for (const auto& c : contractors_) name += "+" + c->name();
  return name;
}

PruneOutcome ComposedPruner::DoPrune(BoxView box) const {
  const int n = box.num_variables();
  // On the stack for the usual sizes: this runs on every box of a search.
  boost::container::small_vector<double, 16> lo(static_cast<size_t>(n)), hi(static_cast<size_t>(n));
  // Per contractor, the variables changed since it last ran: on entry every one (the box
  // may have been bisected). A contractor's own narrowing does not call it again: it
  // runs to its own fixpoint (Krawczyk's operator while a pass halves the box), and the
  // second calls on the box it left narrowed nothing most of the time.
  boost::container::small_vector<Monomial, 8> pending(contractors_.size(), ~Monomial{0});
  for (int round = 0; round < max_rounds_; ++round) {
    lo.assign(box.lo(), box.lo() + n);
    hi.assign(box.hi(), box.hi() + n);
    if (base_->Prune(box) == PruneOutcome::kEmpty) return PruneOutcome::kEmpty;
    const Monomial by_base = ChangedMask(box.lo(), box.hi(), {lo.data(), lo.size()}, {hi.data(), hi.size()});
    for (Monomial& p : pending) p |= by_base;
    Monomial by_contractors = 0;
    for (size_t k = 0; k < contractors_.size(); ++k) {
      const Contractor& c = *contractors_[k];
      if ((c.variables() & pending[k]) == 0) continue;
      lo.assign(box.lo(), box.lo() + n);
      hi.assign(box.hi(), box.hi() + n);
      if (c.Contract(box, pending[k]) == PruneOutcome::kEmpty) return PruneOutcome::kEmpty;
      const Monomial now = ChangedMask(box.lo(), box.hi(), {lo.data(), lo.size()}, {hi.data(), hi.size()});
      pending[k] = 0;
      for (size_t other = 0; other < pending.size(); ++other) {
        if (other != k) pending[other] |= now;
      }
      by_contractors |= now;
    }
    // The base pruner has seen every bound but those the contractors just moved.
    if (by_contractors == 0) break;
  }
  return PruneOutcome::kReduced;
}

}  // namespace constraint
