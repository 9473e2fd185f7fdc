// The coupling contractor (search/coupling_contractor.h), its composition with the
// trapezoid pruner, and the Krawczyk certificate of a system with couplings. Expected
// values come from long-double arithmetic on the coupling itself (θ = 2 atan t), never
// from the code under test.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "constraint/analyze/certification.h"
#include "constraint/analyze/solution_set.h"
#include "constraint/formulate/assembly_closure.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/search/composed_pruner.h"
#include "constraint/search/coupling_contractor.h"
#include "constraint/search/krawczyk.h"
#include "constraint/search/trapezoid_pruner.h"

namespace constraint {
namespace {

constexpr long double kPiL = 3.141592653589793238462643383279502884L;
constexpr double kPi = std::numbers::pi;

// A system of two variables and only the coupling q_b = ratio·q_a + offset.
EquationSystem CouplingOnly(bool b_angle, double ratio, double offset, double scale = 1.0) {
  std::vector<Variable> variables = {{"a", VariableKind::kAngle, {-kPi, kPi}}};
  Variable b{"b", b_angle ? VariableKind::kAngle : VariableKind::kLength,
             b_angle ? Range{-kPi, kPi} : Range{-100, 100}};
  b.scale = scale;
  variables.push_back(b);
  CouplingEquation e;
  e.a = 0;
  e.b = 1;
  e.b_is_angle = b_angle;
  e.ratio = ratio;
  e.offset = offset;
  e.a_turn_start = -kPi;
  return WithCouplings(EquationSystem(variables, {}, {}), {e});
}

// The chart coordinate and chart of angle θ (any real), in long double.
long double ChartOfAngle(long double theta, bool* far) {
  long double w = std::remainder(theta, 2 * kPiL);  // in [−π, π]
  *far = std::abs(w) > kPiL / 2;
  if (*far) w = std::remainder(w - kPiL, 2 * kPiL);
  return std::tan(w / 2);
}

// Samples points of the coupling (t_a a double, t_b exact in long double), puts each in a
// random box (some with the point on a face, some with a point-thin side a), contracts,
// and counts the points the contraction lost. Also counts the boxes it narrowed.
struct Counts {
  int lost = 0;
  int narrowed = 0;
  int boxes = 0;
};
Counts ContractAroundPoints(CouplingContractorOptions options, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), w(0, 1);
  std::uniform_real_distribution<double> ratio_u(-3, 3);
  Counts counts;
  for (int trial = 0; trial < 3000; ++trial) {
    const bool b_angle = trial % 2 == 0;
    double ratio = ratio_u(rng);
    if (std::abs(ratio) < 0.05) ratio = 0.5;
    const double offset = 3 * u(rng);
    const double scale = b_angle ? 1.0 : 0.25;
    const EquationSystem system = CouplingOnly(b_angle, ratio, offset, scale);
    const CouplingContractor contractor(system, 0, options);
    const bool a_far = (trial / 2) % 2 == 1;
    const double ta = u(rng);
    // The exact angle of t_a, and of its turn in [−π, π).
    long double theta_a = 2 * std::atan(static_cast<long double>(ta)) + (a_far ? kPiL : 0.0L);
    if (theta_a >= kPiL) theta_a -= 2 * kPiL;
    const long double qb = static_cast<long double>(ratio) * theta_a + offset;
    bool b_far = false;
    const long double tb = b_angle ? ChartOfAngle(qb, &b_far) : qb / scale;
    double lo[2], hi[2];
    const int shape = trial % 7;
    lo[0] = shape == 0 ? ta : ta - 0.3 * w(rng);
    hi[0] = shape == 1 || shape == 0 ? ta : ta + 0.3 * w(rng);
    const double tb_d = static_cast<double>(tb);
    lo[1] = std::nextafter(tb_d, -1e300) - (shape == 2 ? 0.0 : 0.5 * w(rng));
    hi[1] = std::nextafter(tb_d, 1e300) + (shape == 3 ? 0.0 : 0.5 * w(rng));
    const double before = hi[1] - lo[1];
    const Monomial far = (a_far ? 1u : 0u) | (b_far ? 2u : 0u);
    ++counts.boxes;
    const bool kept = contractor.ContractBounds(lo, hi, far);
    const bool inside = kept && lo[0] <= ta && ta <= hi[0] && static_cast<long double>(lo[1]) <= tb &&
                        tb <= static_cast<long double>(hi[1]);
    counts.lost += !inside;
    counts.narrowed += kept && hi[1] - lo[1] < 0.5 * before;
  }
  return counts;
}

TEST(CouplingContractorTest, NeverRemovesAPointOfTheCouplingFromRandomBoxes) {
  const Counts counts = ContractAroundPoints({}, 7);
  EXPECT_EQ(counts.lost, 0) << "of " << counts.boxes;
  // And it does contract: b's side narrows in most boxes (a is narrower than b's image).
  EXPECT_GT(counts.narrowed, counts.boxes / 3);
}

TEST(CouplingContractorTest, MutationBrokenRoundingLosesRoots) {
  // The mutation test: the contractor with its bounds moved eight ulps inward (the test
  // hook) must fail the check above, so that check would catch a rounding defect.
  // The sound contractor's margin is about four ulps (atan, the products, tan each
  // rounded outward); eight inward lose about a fifth of the points.
  const Counts counts = ContractAroundPoints({.inward_ulps = 8}, 7);
  EXPECT_GT(counts.lost, 0);
}

TEST(CouplingContractorTest, ContractsBothDirectionsExactly) {
  // Gear θ_b = −2 θ_a + 0.1, a ∈ [0.2, 0.3] rad: θ_b ∈ [−0.5, −0.3].
  const EquationSystem system = CouplingOnly(true, -2, 0.1);
  const CouplingContractor contractor(system, 0);
  double lo[2] = {std::tan(0.1), -1}, hi[2] = {std::tan(0.15), 1};
  ASSERT_TRUE(contractor.ContractBounds(lo, hi, 0));
  EXPECT_NEAR(lo[1], std::tan(-0.25), 1e-14);
  EXPECT_NEAR(hi[1], std::tan(-0.15), 1e-14);
  EXPECT_LE(lo[1], std::tan(-0.25));
  EXPECT_GE(hi[1], std::tan(-0.15));
  // a from b: b ∈ θ [−0.5, −0.4] gives θ_a ∈ [0.25, 0.3] (and no other turn in the box).
  double lo2[2] = {-1, std::tan(-0.25)}, hi2[2] = {1, std::tan(-0.2)};
  ASSERT_TRUE(contractor.ContractBounds(lo2, hi2, 0));
  EXPECT_NEAR(lo2[0], std::tan(0.125), 1e-14);
  EXPECT_NEAR(hi2[0], std::tan(0.15), 1e-14);
  // No point: θ_a ∈ [0.2, 0.3] forces θ_b near −0.4, outside b's box.
  double lo3[2] = {std::tan(0.1), std::tan(0.1)}, hi3[2] = {std::tan(0.15), std::tan(0.2)};
  EXPECT_FALSE(contractor.ContractBounds(lo3, hi3, 0));
}

TEST(CouplingContractorTest, AnImageOfATurnOrMoreContractsNothingAndTurnsWrapAround) {
  // θ_b = 5 θ_a: θ_a over the whole near chart maps onto more than a turn.
  const EquationSystem system = CouplingOnly(true, 5, 0);
  const CouplingContractor contractor(system, 0);
  double lo[2] = {-1, -0.5}, hi[2] = {1, 0.5};
  ASSERT_TRUE(contractor.ContractBounds(lo, hi, 0));
  EXPECT_EQ(lo[1], -0.5);
  EXPECT_EQ(hi[1], 0.5);
  // θ_b = θ_a + π − 0.05 with θ_a ∈ [0, 0.1]: θ_b ∈ [π − 0.05, π + 0.05] wraps through π,
  // the far chart's t' = 0: in the far chart t'_b ∈ tan([−0.025, 0.025]).
  const EquationSystem shifted = CouplingOnly(true, 1, kPi - 0.05);
  const CouplingContractor wrap(shifted, 0);
  double lo2[2] = {0, -1}, hi2[2] = {std::tan(0.05), 1};
  ASSERT_TRUE(wrap.ContractBounds(lo2, hi2, 2));
  EXPECT_NEAR(lo2[1], std::tan(-0.025), 1e-12);
  EXPECT_NEAR(hi2[1], std::tan(0.025), 1e-12);
}

TEST(CouplingContractorTest, ALengthFollowsTheAngleInItsTurn) {
  // Rack d = 2 θ + 1 with θ in the far chart just past π: its turn [−π, π) reads it as
  // θ − 2π, so d ≈ 2(−π + 0.1) + 1, not 2(π + 0.1) + 1.
  const EquationSystem system = CouplingOnly(false, 2, 1);
  const CouplingContractor contractor(system, 0);
  const double t = std::tan(0.05);  // θ = π + 0.1
  double lo[2] = {t, -100}, hi[2] = {t, 100};
  ASSERT_TRUE(contractor.ContractBounds(lo, hi, 1));
  EXPECT_NEAR(lo[1], 2 * (-kPi + 0.1) + 1, 1e-12);
  EXPECT_NEAR(hi[1], 2 * (-kPi + 0.1) + 1, 1e-12);
}

// Records the masks it is told, for the composition test; narrows nothing.
class RecordingContractor final : public Contractor {
 public:
  explicit RecordingContractor(Monomial variables, std::vector<Monomial>* told)
      : variables_(variables), told_(told) {}
  Monomial variables() const override { return variables_; }
  std::string name() const override { return "recording"; }

 private:
  PruneOutcome DoContract(BoxView, Monomial changed) const override {
    told_->push_back(changed);
    return PruneOutcome::kReduced;
  }
  Monomial variables_;
  std::vector<Monomial>* told_;
};

TEST(ComposedPrunerTest, RunsContractorsAfterThePrunerUntilTheyNarrowNothing) {
  const EquationSystem system = CouplingOnly(true, -2, 0.1);
  std::vector<Monomial> told;
  std::vector<std::unique_ptr<Contractor>> parts = CouplingContractors(system);
  parts.push_back(std::make_unique<RecordingContractor>(Monomial{2}, &told));
  const ComposedPruner pruner(std::make_unique<TrapezoidPruner>(), std::move(parts));
  EXPECT_EQ(pruner.name(), "trapezoid+coupling+recording");
  const CornerTableLayout layout(system);
  std::vector<double> block(static_cast<size_t>(layout.block_size()));
  BoxView box(layout, block.data());
  box.lo()[0] = std::tan(0.1);
  box.hi()[0] = std::tan(0.15);
  box.lo()[1] = -1;
  box.hi()[1] = 1;
  InitializeTables(system, box);
  ASSERT_EQ(pruner.Prune(box), PruneOutcome::kReduced);
  EXPECT_NEAR(box.lo()[1], std::tan(-0.25), 1e-14);
  // First pass: every variable is news; the coupling then narrowed b, so a second pass
  // tells the recorder only b; the third finds nothing new and stops.
  ASSERT_GE(told.size(), 1u);
  EXPECT_EQ(told[0], ~Monomial{0});
  if (told.size() > 1) {
    EXPECT_EQ(told[1], Monomial{2});
  }
  EXPECT_LE(told.size(), 2u);
}

// A planar four-bar (ground pivots (0,0), (g,0); crank c, coupler l, rocker r) whose crank
// and rocker are coupled θ_D = ratio·θ_A + offset, offset so that the configuration at crank
// angle phi (the +1 circle intersection) satisfies it. Returns the formulation and the
// joint values of that configuration.
struct CoupledFourBar {
  std::optional<AssemblyFormulation> formulation;
  std::vector<double> values;  // A, B, C, D angles
};
CoupledFourBar MakeCoupledFourBar(double ratio, double phi) {
  const double c = 1.0, l = 3.0, r = 2.5, g = 3.5;
  const Eigen::Vector2d a(0, 0), d(g, 0);
  const Eigen::Vector2d b = a + c * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  const double dist = (d - b).norm();
  const double along = (l * l - r * r + dist * dist) / (2 * dist);
  const double h = std::sqrt(l * l - along * along);
  const Eigen::Vector2d u = (d - b) / dist, n(-u.y(), u.x());
  const Eigen::Vector2d p = b + along * u + h * n;
  auto angle = [](const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); };
  const double coupler = angle(p - b), rocker = angle(p - d);
  // Joint angles: A = phi; B = coupler − phi; C = rocker − coupler; D = rocker.
  const std::vector<double> values = {phi, std::remainder(coupler - phi, 2 * kPi),
                                      std::remainder(rocker - coupler, 2 * kPi), rocker};
  auto at = [](double x) {
    Frame f;
    f.origin = {x, 0, 0};
    return f;
  };
  AssemblyBuilder builder;
  builder.AddBody({"ground", true}).AddBody({"crank"}).AddBody({"coupler"}).AddBody({"rocker"});
  builder.AddJoint({"A", JointType::kRevolute, "ground", at(0), "crank", at(0), {}});
  builder.AddJoint({"B", JointType::kRevolute, "crank", at(c), "coupler", at(0), {}});
  builder.AddJoint({"C", JointType::kRevolute, "coupler", at(l), "rocker", at(r), {}});
  builder.AddJoint({"D", JointType::kRevolute, "ground", at(g), "rocker", at(0), {}});
  builder.AddCoupling({"gear", CouplingKind::kGear, "A", 0, "D", 0, ratio, rocker - ratio * phi});
  StatusOr<Assembly> built = builder.Build();
  EXPECT_TRUE(built.ok()) << built.status().message();
  CoupledFourBar result;
  result.formulation.emplace(std::move(built).value());
  result.values = values;
  return result;
}

TEST(CouplingCertificationTest, APlantedRootOfACoupledFourBarIsCertifiedAndFound) {
  for (const double phi : {0.4, 1.3, -2.2}) {
    CoupledFourBar bar = MakeCoupledFourBar(-0.5, phi);
    const EquationSystem& system = bar.formulation->system();
    ASSERT_EQ(system.couplings().size(), 1u);
    ASSERT_EQ(system.num_certified_equations(), system.num_variables());
    Monomial far = 0;
    const std::vector<double> x = SearchCoordinates(system, bar.values, &far);
    const Certificate certificate = CertifyRoot(system, far, x);
    ASSERT_TRUE(certificate.proven) << "phi " << phi;
    EXPECT_TRUE(certificate.box.Contains(x));
    // A point of the loop's motion beside the root satisfies the loops but not the
    // coupling: nothing may be proven around it.
    CoupledFourBar moved = MakeCoupledFourBar(-0.5, phi + 1e-3);
    const std::vector<double> beside = SearchCoordinates(system, moved.values, &far);
    EXPECT_FALSE(CertifyRoot(system, far, beside).proven);
    // The search finds the root in a verified solution box.
    SolverOptions options;
    options.sigma = 1e-8;
    const SearchResult result = Solve(system, options);
    ASSERT_TRUE(result.summary.complete());
    bool found = false;
    for (const SolutionBox& s : result.solution_boxes) {
      if (s.box.far_charts == far && s.box.Contains(x, 1e-12)) found = found || s.verified;
    }
    EXPECT_TRUE(found) << "phi " << phi;
  }
}

TEST(CouplingCertificationTest, RandomPlantedRootsAreProvenAndPointsBesideThemAreNot) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> phi_u(-3.0, 3.0), ratio_u(-2.0, 2.0);
  int proven = 0;
  for (int trial = 0; trial < 40; ++trial) {
    double ratio = ratio_u(rng);
    if (std::abs(ratio) < 0.1) ratio = 0.7;
    const double phi = phi_u(rng);
    CoupledFourBar bar = MakeCoupledFourBar(ratio, phi);
    const EquationSystem& system = bar.formulation->system();
    Monomial far = 0;
    const std::vector<double> x = SearchCoordinates(system, bar.values, &far);
    const Certificate c = CertifyRoot(system, far, x);
    if (c.proven) {
      ++proven;
      EXPECT_TRUE(c.box.Contains(x)) << "trial " << trial;
    }
    // Along the loop's motion, 1e-3 away: the loops hold, the coupling does not.
    CoupledFourBar moved = MakeCoupledFourBar(ratio, phi + 1e-3);
    Monomial far_moved = 0;
    const std::vector<double> beside = SearchCoordinates(system, moved.values, &far_moved);
    EXPECT_FALSE(CertifyRoot(system, far_moved, beside).proven) << "trial " << trial;
  }
  // Regular roots are proven (a root may be singular where the coupling is tangent to
  // the motion, or straddle the driving angle's turn, and then is not).
  EXPECT_GE(proven, 36);
}

TEST(CouplingCertificationTest, KrawczykRefusesWhatItCannotProve) {
  CoupledFourBar bar = MakeCoupledFourBar(-0.5, 0.4);
  const EquationSystem& system = bar.formulation->system();
  Monomial far = 0;
  const std::vector<double> x = SearchCoordinates(system, bar.values, &far);
  Box box;
  box.far_charts = far;
  for (double v : x) {
    box.lo.push_back(v - 1e-6);
    box.hi.push_back(v + 1e-6);
  }
  EXPECT_TRUE(KrawczykProves(system, box));
  Box thin = box;
  thin.hi[0] = thin.lo[0];  // a side of zero width proves nothing
  EXPECT_FALSE(KrawczykProves(system, thin));
  Box away = box;
  for (int i = 0; i < away.size(); ++i) {
    away.lo[i] += 1e-4;
    away.hi[i] += 1e-4;
  }
  EXPECT_FALSE(KrawczykProves(system, away));
}

}  // namespace
}  // namespace constraint
