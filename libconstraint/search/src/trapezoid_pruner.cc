#include "constraint/search/trapezoid_pruner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "corner_kernels.h"

namespace constraint {
namespace {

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
  return kernels::Clip(faces, error, lo, hi);
}

namespace {

// The whole reduction pass in one function, so its kernels inline into one AVX2 clone.
CONSTRAINT_HOT_CLONES
PruneOutcome ReduceAllEquations(BoxView box) {
  constexpr int kStackTable = 1 << 10;
  std::array<double, kStackTable> stack_scratch;
  std::vector<double> heap_scratch;
  std::array<FaceBounds, CornerTableLayout::kMaxTableVariables> faces;
  double* lo = box.lo();
  double* hi = box.hi();
  for (int j = 0; j < box.num_equations(); ++j) {
    const CornerTable table = box.table(j);
    *table.updates += kernels::RefreshTable(table, lo, hi);
    const double error = box.ErrorBound(j);
    const int nj = static_cast<int>(table.variables.size());
    double* scratch = stack_scratch.data();
    if (table.size() > kStackTable) {
      heap_scratch.resize(table.size());
      scratch = heap_scratch.data();
    }
    kernels::AllFaceBounds(table.values, nj, faces.data(), scratch);
    // All axes of one equation are clipped from the same table (thesis Alg. 3.2):
    // the table of a box bounds f on every sub-box too.
    for (int k = 0; k < nj; ++k) {
      const int v = table.variables[k];
      if (!kernels::Clip(faces[k], error, &lo[v], &hi[v])) return PruneOutcome::kEmpty;
    }
  }
  return PruneOutcome::kReduced;
}

}  // namespace

PruneOutcome TrapezoidPruner::DoPrune(BoxView box) const { return ReduceAllEquations(box); }

}  // namespace constraint
