#ifndef CONSTRAINT_SEARCH_MIRANDA_H_
#define CONSTRAINT_SEARCH_MIRANDA_H_

#include <span>

namespace constraint {

/// The sign pattern of equation f_j across variable x_k on a box.
enum class FaceSigns : signed char {
  kNone = 0,        ///< f_j takes both signs (or zero) on a face of x_k.
  kIncreasing = 1,  ///< f_j < 0 on the face x_k = lo and f_j > 0 on x_k = hi.
  kDecreasing = -1, ///< f_j > 0 on x_k = lo and f_j < 0 on x_k = hi.
};

/// Miranda's condition (thesis §3.3.1): true if each of the n variables
/// can be paired with a distinct one of the m equations whose signs are opposite and
/// strict on its two faces. `signs` is m×n, row-major. The pairing is a maximum
/// bipartite matching (Boost.Graph). With m = n and strict signs proven, the box
/// contains a root of the m equations.
bool HasMirandaPairing(int m, int n, std::span<const FaceSigns> signs);

}  // namespace constraint

#endif  // CONSTRAINT_SEARCH_MIRANDA_H_
