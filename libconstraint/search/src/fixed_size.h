// Internal to the solver: Eigen's fixed-size matrices for the sizes a search meets most.
#ifndef CONSTRAINT_SRC_SEARCH_FIXED_SIZE_H_
#define CONSTRAINT_SRC_SEARCH_FIXED_SIZE_H_

#include <type_traits>

#include <Eigen/Core>

namespace constraint {

// f(std::integral_constant<int, n>{}) for n from 2 to 6 (a 4R loop's reduced pair, a
// wrist's reduced 3 unknowns, a general 6R arm's 4 after a pair, a 5R or 6R loop), else
// f(std::integral_constant<int, Eigen::Dynamic>{}). Eigen's dynamic-size Cholesky, LU
// and triangular solves cost several times more than the fixed-size ones on matrices
// this small (a tenth of a general 6R arm's IK target went to a dynamic 4 × 4 one).
template <typename F>
decltype(auto) WithFixedSize(int n, F&& f) {
  switch (n) {
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    default: return f(std::integral_constant<int, Eigen::Dynamic>{});
  }
}

}  // namespace constraint

#endif  // CONSTRAINT_SRC_SEARCH_FIXED_SIZE_H_
