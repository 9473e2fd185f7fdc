#include "constraint/analyze/certification.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "constraint/formulate/dh_closure.h"
#include "constraint/search/newton.h"
#include "test_support.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::TwistedChain;

// Newton from the chart coordinates of q (+ offset), on the primary equations.
NewtonResult RefinedRoot(const EquationSystem& system, const std::vector<double>& q, double offset = 0.0) {
  std::vector<double> t(q.size());
  for (size_t i = 0; i < q.size(); ++i) t[i] = std::tan(q[i] / 2) + offset;
  std::vector<MultiAffinePolynomial> eqs;
  for (int j : system.primary_equations()) eqs.push_back(system.ChartPolynomial(j, 0));
  return NewtonSolve(eqs, t);
}

TEST(CertificationTest, ProvesARootOfAReachedTarget) {
  DhChain chain = TwistedChain();
  const std::vector<double> q = {0.3, -0.8, 1.2, 0.5, -0.4, 0.9};  // all within the near chart
  chain.target = ForwardKinematics(chain, q);
  const EquationSystem system = BuildDhSystem(chain);
  const NewtonResult newton = RefinedRoot(system, q, 1e-9);  // from slightly off the root
  ASSERT_TRUE(newton.converged);
  const Certificate c = CertifyRoot(system, 0, newton.x);
  ASSERT_TRUE(c.proven);
  EXPECT_TRUE(c.unique);  // a regular root: Krawczyk's test
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(c.box.lo[i], std::tan(q[i] / 2));
    EXPECT_GE(c.box.hi[i], std::tan(q[i] / 2));
    EXPECT_LT(c.box.hi[i] - c.box.lo[i], 1e-6);
  }
}

// An arm whose spherical wrist is 10⁻⁵ from its singularity (θ5 = 0): J(x) is nearly
// singular, and with its inverse as preconditioner the second derivatives' bound over
// the box leaves Krawczyk's test short at every radius; Miranda's test on the corners
// proves the root. (At θ5 = 10⁻³ Krawczyk's test holds.)
TEST(CertificationTest, ProvesANearSingularRootOnTheCorners) {
  DhChain chain;
  chain.links = {DhLink::Revolute(0.3, 0.8, -0.5), DhLink::Revolute(-0.2, -1.4, 0.7),
                 DhLink::Revolute(0.6, 2.1, 0.4), DhLink::Revolute(0.5, kPi / 2, 0.0),
                 DhLink::Revolute(0.0, kPi / 2, 0.0), DhLink::Revolute(-0.4, 0.9, 0.3)};
  const std::vector<double> q = {0.7, -1.1, 0.4, 1.3, 1e-5, -0.9};
  chain.target = ForwardKinematics(chain, q);
  const EquationSystem system = BuildDhSystem(chain);
  const NewtonResult newton = RefinedRoot(system, q);
  ASSERT_TRUE(newton.converged);
  const Certificate c = CertifyRoot(system, 0, newton.x);
  ASSERT_TRUE(c.proven);
  EXPECT_FALSE(c.unique);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(c.box.lo[i], std::tan(q[i] / 2));
    EXPECT_GE(c.box.hi[i], std::tan(q[i] / 2));
  }
  // The same arm at θ5 = 10⁻³.
  std::vector<double> regular = q;
  regular[4] = 1e-3;
  chain.target = ForwardKinematics(chain, regular);
  const EquationSystem away = BuildDhSystem(chain);
  const NewtonResult refined = RefinedRoot(away, regular);
  ASSERT_TRUE(refined.converged);
  const Certificate d = CertifyRoot(away, 0, refined.x);
  ASSERT_TRUE(d.proven);
  EXPECT_TRUE(d.unique);
}

TEST(CertificationTest, RefusesAPointThatIsNotARoot) {
  DhChain chain = TwistedChain();
  chain.target = ForwardKinematics(chain, std::vector<double>{0.3, -0.8, 1.2, 0.5, -0.4, 0.9});
  const EquationSystem system = BuildDhSystem(chain);
  // Boxes up to radius 1e-4 around a point 1e-3 away from the root cannot contain it.
  std::vector<double> t(6);
  for (int i = 0; i < 6; ++i) t[i] = std::tan((0.3 - 0.8 * i) / 2) + 1e-3;
  EXPECT_FALSE(CertifyRoot(system, 0, t).proven);
}

TEST(CertificationTest, OverdeterminedSystemsAreNotCertified) {
  DhChain chain;  // a 4R loop: six equations in four unknowns
  for (int i = 0; i < 4; ++i) chain.links.push_back(DhLink::Revolute(0, 0.5, 1));
  const EquationSystem system = BuildDhSystem(chain);
  EXPECT_FALSE(CertifyRoot(system, 0, std::vector<double>(4, 0.0)).proven);
}

}  // namespace
}  // namespace constraint
