// KrawczykContractor: on random 6R arms posed by forward kinematics (a planted root), a
// box around the planted configuration shrinks onto it and keeps it, in the full system
// and in the reduced one that elimination leaves; a box beside it is shown empty. Each
// test runs with the equations folded densely (the default) and term by term (what
// equations of more than DenseMultiAffine::kMaxDenseVariables variables get).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "constraint/analyze/solution_set.h"
#include "constraint/formulate/dh_closure.h"
#include "constraint/formulate/elimination.h"
#include "constraint/search/krawczyk_contractor.h"

namespace constraint {
namespace {

// A random 6R arm posed at random joint values: its system and the planted root's
// search coordinates (in the charts `far`).
struct Planted {
  EquationSystem full;
  std::vector<double> x;
  Monomial far = 0;
};

Planted RandomArm(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  DhChain chain;
  std::vector<double> q;
  for (int i = 0; i < 6; ++i) chain.links.push_back(DhLink::Revolute(u(rng), 3 * u(rng), u(rng)));
  for (int i = 0; i < 6; ++i) q.push_back(3 * u(rng));
  chain.target = ForwardKinematics(chain, q);
  Planted p{BuildDhSystem(chain), {}, 0};
  p.x = SearchCoordinates(p.full, q, &p.far);
  return p;
}

// A box of sides `width` holding x at a random place in each side, shifted by `offset`
// widths along every axis (0: x inside).
Box BoxAround(const std::vector<double>& x, Monomial far, double width, double offset, std::mt19937& rng) {
  std::uniform_real_distribution<double> place(0.05, 0.95);
  Box box;
  box.far_charts = far;
  for (double xi : x) {
    const double lo = xi - place(rng) * width + offset * width;
    box.lo.push_back(lo);
    box.hi.push_back(lo + width);
  }
  return box;
}

std::vector<double> Kept(const std::vector<double>& x, const std::vector<int>& kept, Monomial far,
                         Monomial* kept_far) {
  std::vector<double> out;
  *kept_far = 0;
  for (size_t k = 0; k < kept.size(); ++k) {
    out.push_back(x[static_cast<size_t>(kept[k])]);
    if (far >> kept[k] & 1) *kept_far |= Monomial{1} << k;
  }
  return out;
}

// The two evaluations of the equations: folded (up to 10 variables) or term by term.
class KrawczykContractorTest : public ::testing::TestWithParam<int> {
 protected:
  KrawczykContractor Contractor(const EquationSystem& system) const {
    return KrawczykContractor(system, std::numeric_limits<double>::infinity(), GetParam());
  }
};

INSTANTIATE_TEST_SUITE_P(Evaluations, KrawczykContractorTest, ::testing::Values(10, 0),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return info.param > 0 ? std::string("Folded") : std::string("TermByTerm");
                         });

TEST_P(KrawczykContractorTest, ShrinksOntoAPlantedRootAndKeepsIt) {
  std::mt19937 rng(11);
  int narrow_full = 0, narrow_reduced = 0;
  constexpr int kArms = 20;
  for (int trial = 0; trial < kArms; ++trial) {
    const Planted p = RandomArm(rng);
    for (double width : {1e-2, 1e-4}) {
      Box box = BoxAround(p.x, p.far, width, 0.0, rng);
      const Contraction c = Contractor(p.full).Contract(&box);
      ASSERT_NE(c, Contraction::kEmpty) << "trial " << trial << " width " << width;
      EXPECT_TRUE(box.Contains(p.x)) << "trial " << trial << " width " << width;
      if (width < 1e-3 && c == Contraction::kNarrowed && box.MaxWidth() < 1e-8) ++narrow_full;
    }
    // The reduced system of θ1 and θ6 eliminated: the planted θ2..θ5 are its root.
    StatusOr<EliminatedSystem> e = EliminateVariables(p.full, 0, Monomial{1} | Monomial{1} << 5);
    ASSERT_TRUE(e.ok()) << e.status().message();
    Monomial kept_far = 0;
    const std::vector<double> kx = Kept(p.x, e->kept, p.far, &kept_far);
    Box box = BoxAround(kx, kept_far, 1e-4, 0.0, rng);
    const Contraction c = Contractor(e->reduced).Contract(&box);
    ASSERT_NE(c, Contraction::kEmpty) << "trial " << trial;
    EXPECT_TRUE(box.Contains(kx)) << "trial " << trial;
    if (c == Contraction::kNarrowed && box.MaxWidth() < 2e-5) ++narrow_reduced;
  }
  // Generic arms have simple roots: nearly every σ-sized box shrinks towards the rounding
  // floor (about 1e-10 in the full system; elimination's bounds are wider).
  EXPECT_GE(narrow_full, kArms - 1);
  EXPECT_GE(narrow_reduced, kArms - 2);
}

TEST_P(KrawczykContractorTest, ABoxBesideTheRootIsEmpty) {
  std::mt19937 rng(12);
  int empty = 0;
  constexpr int kArms = 20;
  for (int trial = 0; trial < kArms; ++trial) {
    const Planted p = RandomArm(rng);
    Box box = BoxAround(p.x, p.far, 1e-4, 3.0, rng);
    const Box before = box;
    const Contraction c = Contractor(p.full).Contract(&box);
    if (c == Contraction::kEmpty) {
      ++empty;
    } else {  // a narrowed box stays inside the one it came from
      for (int i = 0; i < box.size(); ++i) {
        EXPECT_GE(box.lo[i], before.lo[i]);
        EXPECT_LE(box.hi[i], before.hi[i]);
      }
    }
  }
  EXPECT_GE(empty, kArms - 2);
}

// The Jacobian's enclosure is what keeps the root: with a box whose centre is far from
// the root (a whole side of 0.2), K(X) still holds it whenever it is not proven empty.
TEST_P(KrawczykContractorTest, WideBoxesNeverLoseTheRoot) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 40; ++trial) {
    const Planted p = RandomArm(rng);
    Box box = BoxAround(p.x, p.far, 0.2, 0.0, rng);
    const Contraction c = Contractor(p.full).Contract(&box);
    ASSERT_NE(c, Contraction::kEmpty) << "trial " << trial;
    EXPECT_TRUE(box.Contains(p.x)) << "trial " << trial;
  }
}

}  // namespace
}  // namespace constraint
