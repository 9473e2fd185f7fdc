#ifndef CONSTRAINT_TESTS_SOLVE_RANDOM_SYSTEMS_H_
#define CONSTRAINT_TESTS_SOLVE_RANDOM_SYSTEMS_H_

#include <random>
#include <vector>

#include "constraint/algebra/multi_affine_polynomial.h"
#include "constraint/system/loop_closure.h"
#include "constraint/system/equation_system.h"

namespace constraint::testing {

/// A random dense multi-affine polynomial in variables 0..n-1.
inline MultiAffinePolynomial RandomPolynomial(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1, 1);
  MultiAffinePolynomial p;
  for (Monomial m = 0; m < (Monomial{1} << n); ++m) {
    MultiAffinePolynomial term(u(rng));
    for (int i = 0; i < n; ++i) {
      if (m >> i & 1) term *= MultiAffinePolynomial::Variable(i);
    }
    p += term;
  }
  return p;
}

/// A system of m random multi-affine equations in n length variables on [-1, 1]^n
/// with a planted root: f_j(x) = g_j(x) − g_j(root). The equations are not loop
/// components, so the system carries one trivial loop for bookkeeping; pruning and
/// the corner tables only use the polynomials.
inline EquationSystem PlantedSystem(std::mt19937& rng, int m, int n,
                                    const std::vector<double>& root) {
  std::vector<Variable> variables;
  for (int i = 0; i < n; ++i) {
    variables.push_back({"x" + std::to_string(i), VariableKind::kLength, {-1.0, 1.0}});
  }
  std::vector<Equation> equations;
  for (int j = 0; j < m; ++j) {
    MultiAffinePolynomial g = RandomPolynomial(rng, n);
    g -= MultiAffinePolynomial(g.Evaluate(root));
    equations.push_back({g, g.Abs(), 0, 1, false});
  }
  return EquationSystem(std::move(variables), {LoopClosure()}, std::move(equations));
}

}  // namespace constraint::testing

#endif  // CONSTRAINT_TESTS_SOLVE_RANDOM_SYSTEMS_H_
