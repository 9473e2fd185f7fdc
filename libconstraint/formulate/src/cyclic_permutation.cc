#include "constraint/formulate/cyclic_permutation.h"

#include <algorithm>

namespace constraint {

std::string_view CyclicPermutationsName(CyclicPermutations mode) {
  switch (mode) {
    case CyclicPermutations::kNone: return "none";
    case CyclicPermutations::kVariables: return "variables";
    case CyclicPermutations::kAll: break;
  }
  return "all";
}

std::optional<CyclicPermutations> ParseCyclicPermutations(std::string_view name) {
  for (CyclicPermutations m :
       {CyclicPermutations::kNone, CyclicPermutations::kVariables, CyclicPermutations::kAll}) {
    if (CyclicPermutationsName(m) == name) return m;
  }
  return std::nullopt;
}

std::vector<LoopClosure> CyclicPermutationsOf(const LoopClosure& loop, CyclicPermutations mode) {
  std::vector<LoopClosure> result;
  if (mode == CyclicPermutations::kNone) return result;
  const std::vector<LoopFactor>& factors = loop.factors();
  for (size_t start = 1; start < factors.size(); ++start) {
    if (mode == CyclicPermutations::kVariables &&
        factors[start].kind == LoopFactor::Kind::kConstant) {
      continue;
    }
    std::vector<LoopFactor> rotated(factors.begin() + static_cast<std::ptrdiff_t>(start),
                                    factors.end());
    rotated.insert(rotated.end(), factors.begin(),
                   factors.begin() + static_cast<std::ptrdiff_t>(start));
    // Merge the two constants that now meet (the old last and first factors).
    std::vector<LoopFactor> merged;
    for (const LoopFactor& f : rotated) {
      if (f.kind == LoopFactor::Kind::kConstant) {
        AppendConstant(&merged, f.constant, f.radius);
      } else {
        merged.push_back(f);
      }
    }
    result.emplace_back(std::move(merged));
  }
  return result;
}

}  // namespace constraint
