// Planted-root cases, shared by tests/cases/planted_roots_test.cc and bench/planted_roots.cc.
//
// A case is a DH chain posed at joint values chosen beforehand (the planted root): its
// target is the product of plain 4×4 DH matrices Rz(θ) Tz(d) Rx(α) Tx(a) computed here,
// not the library's forward kinematics. CheckPlantedCase solves the chain with the
// library's whole pipeline (SolveMechanism) and looks for the planted values among the
// results: a listed solution within kMatchTolerance (angles modulo 2π), certified where a
// proof is possible, or, for a singular root, a solution box that contains them. Every
// certified solution is also checked against this file's own closure product, so a false
// certificate is found too. Every generator is deterministic in its seed.
#ifndef CONSTRAINT_TESTS_CASES_PLANTED_ROOTS_H_
#define CONSTRAINT_TESTS_CASES_PLANTED_ROOTS_H_

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "constraint/pipeline/solve_mechanism.h"

namespace constraint::planted {

inline constexpr double kPi = std::numbers::pi;
/// A listed solution matches the planted root when every joint is this close (angles
/// modulo 2π; lengths relative to the chain's length scale).
inline constexpr double kMatchTolerance = 1e-6;
/// A certified solution whose own 4×4 closure residual exceeds this (translations
/// divided by the chain's length scale) is spurious.
inline constexpr double kSpuriousResidual = 1e-8;
/// A root whose closure Jacobian has σ_min / σ_max below this is treated as singular:
/// a solution box that contains it is enough.
inline constexpr double kSingularRatio = 1e-7;
/// Default cap on the boxes of one case's search (the planner's race included).
inline constexpr std::int64_t kDefaultMaxBoxes = 200000;

/// What a case must achieve to pass.
enum class Expect {
  kCertified,  ///< A listed solution at the root, certified.
  kListed,     ///< A listed solution at the root; no proof is possible (the root is on
               ///< a range end, or the system is not square).
  kInBox,      ///< Singular: a listed solution at the root or a solution box around it.
};

inline const char* ExpectName(Expect e) {
  switch (e) {
    case Expect::kCertified: return "certified";
    case Expect::kListed: return "listed";
    case Expect::kInBox: return "in a box";
  }
  return "?";
}

/// One planted case: the chain with its target and the root, in the order of
/// DhChain::VariableNames.
struct PlantedCase {
  std::string family;
  std::string label;
  DhChain chain;
  std::vector<double> root;
  Expect expect = Expect::kCertified;
  /// The search's resolution: the library's default, or the thesis's 1e-2 where the
  /// solution set is (or nearly is) a curve, which σ = 1e-4 would cover with 10⁵ boxes.
  double sigma = 1e-4;
  std::string note;  ///< Why the expectation is weaker than kCertified, if it is.
};

// ---- Deterministic random numbers (SplitMix64; no library distribution, whose output
// differs between standard libraries).

class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(Next() >> 11) * 0x1.0p-53;
  }
  int Int(int lo, int hi) {  // in [lo, hi]
    return lo + static_cast<int>(Next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  bool Chance(double p) { return Uniform(0, 1) < p; }
  template <class T>
  T Pick(const std::vector<T>& v) {
    return v[Next() % v.size()];
  }

 private:
  std::uint64_t state_;
};

/// The seed of case `index` of a family: independent streams per family and case.
inline std::uint64_t CaseSeed(std::uint64_t seed, const std::string& family, int index) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a of the family name
  for (char c : family) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  Random r(seed ^ h ^ (0x632be59bd9b4e019ULL * static_cast<std::uint64_t>(index + 1)));
  return r.Next();
}

// ---- The independent kinematics: plain 4×4 products of elementary matrices.

inline Eigen::Matrix4d RotZ(double t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = std::cos(t), m(0, 1) = -std::sin(t);
  m(1, 0) = std::sin(t), m(1, 1) = std::cos(t);
  return m;
}
inline Eigen::Matrix4d RotX(double t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(1, 1) = std::cos(t), m(1, 2) = -std::sin(t);
  m(2, 1) = std::sin(t), m(2, 2) = std::cos(t);
  return m;
}
inline Eigen::Matrix4d TransZ(double d) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(2, 3) = d;
  return m;
}
inline Eigen::Matrix4d TransX(double a) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 3) = a;
  return m;
}
// Derivatives of RotZ(t) and TransZ(d) in their argument.
inline Eigen::Matrix4d RotZPrime(double t) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = -std::sin(t), m(0, 1) = -std::cos(t);
  m(1, 0) = std::cos(t), m(1, 1) = -std::sin(t);
  return m;
}
inline Eigen::Matrix4d TransZPrime() {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(2, 3) = 1;
  return m;
}

/// Each link's (θ, d) at the joint values q (ordered as DhChain::VariableNames).
inline std::vector<std::array<double, 2>> LinkValues(const DhChain& chain,
                                                     const std::vector<double>& q) {
  std::vector<std::array<double, 2>> out;
  size_t k = 0;
  for (const DhLink& l : chain.links) {
    const double theta = l.theta_varies() ? q.at(k++) : l.theta;
    const double d = l.d_varies() ? q.at(k++) : l.d;
    out.push_back({theta, d});
  }
  return out;
}

inline Eigen::Matrix4d Pose(const DhChain& chain, const std::vector<double>& q) {
  const auto v = LinkValues(chain, q);
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (size_t i = 0; i < chain.links.size(); ++i) {
    const DhLink& l = chain.links[i];
    t = t * RotZ(v[i][0]) * TransZ(v[i][1]) * RotX(l.alpha) * TransX(l.a);
  }
  return t;
}

/// The chain's length scale: the largest |d|, |a| or d-range end, at least a tiny floor.
inline double LengthScale(const DhChain& chain) {
  double s = 0;
  for (const DhLink& l : chain.links) {
    s = std::max({s, std::abs(l.a), l.d_varies() ? 0.0 : std::abs(l.d)});
    if (l.d_range) s = std::max({s, std::abs(l.d_range->lo), std::abs(l.d_range->hi)});
  }
  return s > 0 ? s : 1.0;
}

/// Largest entry of Pose(q) − target, translations divided by the length scale.
inline double RelativeResidual(const DhChain& chain, const std::vector<double>& q) {
  const Eigen::Matrix4d diff = Pose(chain, q) - chain.TargetOrIdentity();
  const double scale = LengthScale(chain);
  double r = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r = std::max(r, std::abs(diff(i, j)));
    r = std::max(r, std::abs(diff(i, 3)) / scale);
  }
  return r;
}

/// σ_min / σ_max of the closure's Jacobian at q: the derivatives of the 12 entries of
/// [R | p/scale] in each joint variable, by the product rule on the 4×4 factors.
inline double JacobianRatio(const DhChain& chain, const std::vector<double>& q) {
  const auto v = LinkValues(chain, q);
  const double scale = LengthScale(chain);
  Eigen::MatrixXd jacobian(12, static_cast<Eigen::Index>(q.size()));
  Eigen::Index column = 0;
  for (size_t i = 0; i < chain.links.size(); ++i) {
    for (int which = 0; which < 2; ++which) {
      const DhLink& li = chain.links[i];
      if ((which == 0 && !li.theta_varies()) || (which == 1 && !li.d_varies())) continue;
      Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
      for (size_t k = 0; k < chain.links.size(); ++k) {
        const DhLink& l = chain.links[k];
        const bool here = k == i;
        t = t * (here && which == 0 ? RotZPrime(v[k][0]) : RotZ(v[k][0])) *
            (here && which == 1 ? TransZPrime() : TransZ(v[k][1])) * RotX(l.alpha) *
            TransX(l.a);
      }
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) jacobian(3 * r + c, column) = t(r, c);
        jacobian(9 + r, column) = t(r, 3) / scale;
      }
      ++column;
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian);
  const Eigen::VectorXd s = svd.singularValues();
  return s(0) > 0 ? s(s.size() - 1) / s(0) : 0.0;
}

// ---- Cases as mechanism files (the reproduction of a failure).

inline nlohmann::json LinkJson(const DhLink& l) {
  nlohmann::json j;
  j["joint"] = l.joint == DhJoint::kRevolute ? "R" : l.joint == DhJoint::kPrismatic ? "P" : "C";
  if (l.joint == DhJoint::kRevolute) j["d"] = l.d;
  if (l.joint == DhJoint::kPrismatic) j["theta"] = l.theta;
  j["alpha"] = l.alpha;
  j["a"] = l.a;
  if (l.joint == DhJoint::kPrismatic) {
    j["range"] = {l.d_range->lo, l.d_range->hi};
  } else {
    if (l.theta_range) j["range"] = {l.theta_range->lo, l.theta_range->hi};
    if (l.joint == DhJoint::kCylindrical) j["d_range"] = {l.d_range->lo, l.d_range->hi};
  }
  return j;
}

/// The case as a complete mechanism file (constraint-mechanism/1); the planted root is
/// in its description.
inline std::string MechanismJson(const PlantedCase& c, std::int64_t max_boxes) {
  nlohmann::json file;
  file["format"] = "constraint-mechanism/1";
  file["name"] = c.label;
  std::string root;
  const std::vector<std::string> names = c.chain.VariableNames();
  for (size_t i = 0; i < c.root.size(); ++i) {
    root += fmt::format("{}{} = {:.17g}", i ? ", " : "", names[i], c.root[i]);
  }
  file["description"] = "planted root: " + root;
  nlohmann::json links = nlohmann::json::array();
  for (const DhLink& l : c.chain.links) links.push_back(LinkJson(l));
  file["dh_chain"]["links"] = links;
  const Eigen::Matrix4d t = c.chain.TargetOrIdentity();
  nlohmann::json target = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) target.push_back({t(i, 0), t(i, 1), t(i, 2), t(i, 3)});
  file["dh_chain"]["target"] = target;
  file["options"]["max_boxes"] = max_boxes;
  file["options"]["sigma"] = c.sigma;
  return file.dump();
}

// ---- Checking one case.

enum class Outcome {
  kCertified,     ///< Listed and certified.
  kUnproven,      ///< Listed, not certified.
  kInBox,         ///< Not listed, but inside a solution box.
  kMissed,        ///< Nowhere in the result.
  kCapped,        ///< The search stopped at the box limit.
  kError,         ///< The pipeline returned an error.
};

inline const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kCertified: return "certified";
    case Outcome::kUnproven: return "listed, unproven";
    case Outcome::kInBox: return "in a box only";
    case Outcome::kMissed: return "MISSED";
    case Outcome::kCapped: return "CAPPED";
    case Outcome::kError: return "ERROR";
  }
  return "?";
}

struct CaseResult {
  Outcome outcome = Outcome::kMissed;
  Expect expect = Expect::kCertified;  ///< After the Jacobian check (may be weaker).
  bool passed = false;
  int spurious = 0;           ///< Certified solutions that do not close the loop.
  double worst_spurious = 0;  ///< Their largest relative residual.
  double jacobian_ratio = 0;
  int solutions = 0;
  int certified = 0;
  int dimension = -1;
  std::int64_t boxes = 0;
  double seconds = 0;
  std::string reason;  ///< Why it failed, in one line.
};

/// Angle difference modulo 2π, in [-π, π].
inline double AngleDistance(double x, double y) { return std::abs(std::remainder(x - y, 2 * kPi)); }

inline bool IsAngle(const DhChain& chain, size_t variable) {
  size_t k = 0;
  for (const DhLink& l : chain.links) {
    if (l.theta_varies() && k++ == variable) return true;
    if (l.d_varies() && k++ == variable) return false;
  }
  return false;
}

inline double Distance(const DhChain& chain, const std::vector<double>& x,
                       const std::vector<double>& y) {
  const double scale = LengthScale(chain);
  double d = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    d = std::max(d, IsAngle(chain, i) ? AngleDistance(x[i], y[i]) : std::abs(x[i] - y[i]) / scale);
  }
  return d;
}

/// Whether a joint-space box holds q (angles modulo 2π), with a rounding slack.
inline bool BoxHolds(const DhChain& chain, const JointBox& box, const std::vector<double>& q) {
  const double scale = LengthScale(chain);
  for (size_t i = 0; i < q.size(); ++i) {
    if (IsAngle(chain, i)) {
      const double slack = 1e-9;
      double past = std::fmod(q[i] - box.lo[i], 2 * kPi);
      if (past < 0) past += 2 * kPi;
      if (past > box.hi[i] - box.lo[i] + slack && 2 * kPi - past > slack) return false;
    } else {
      const double slack = 1e-9 * scale;
      if (q[i] < box.lo[i] - slack || q[i] > box.hi[i] + slack) return false;
    }
  }
  return true;
}

/// Solves the case (SolveMechanism with the library's defaults, at most `max_boxes`
/// boxes) and classifies where its planted root is.
inline CaseResult CheckPlantedCase(const PlantedCase& c, std::int64_t max_boxes = kDefaultMaxBoxes) {
  CaseResult result;
  result.expect = c.expect;
  result.jacobian_ratio = JacobianRatio(c.chain, c.root);
  if (result.jacobian_ratio < kSingularRatio) result.expect = Expect::kInBox;
  Problem mechanism;
  mechanism.path = c.label;
  mechanism.name = c.label;
  mechanism.chain = c.chain;
  SolverOptions options = mechanism.solver;
  options.max_boxes = max_boxes;
  options.sigma = c.sigma;
  const auto start = std::chrono::steady_clock::now();
  const StatusOr<SolveReport> report = SolveMechanism(mechanism, options);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!report.ok()) {
    result.outcome = Outcome::kError;
    result.reason = report.status().message();
    return result;
  }
  const SolutionSet& set = report->solutions;
  result.boxes = report->summary.processed_boxes + report->reduced_summary.processed_boxes +
                 report->planner_boxes;
  result.solutions = static_cast<int>(set.solutions.size());
  result.certified = set.certified();
  result.dimension = set.dimension;
  for (const Solution& s : set.solutions) {
    if (!s.certified) continue;
    const double r = RelativeResidual(c.chain, s.values);
    if (r > kSpuriousResidual) {
      ++result.spurious;
      result.worst_spurious = std::max(result.worst_spurious, r);
    }
  }
  const bool complete = report->summary.complete() &&
                        (!report->two_phase() || report->reduced_summary.complete());
  bool listed = false, certified = false, in_box = false;
  for (const Solution& s : set.solutions) {
    if (Distance(c.chain, s.values, c.root) < kMatchTolerance) {
      listed = true;
      certified = certified || s.certified;
    }
  }
  for (const JointBox& b : set.boxes) in_box = in_box || BoxHolds(c.chain, b, c.root);
  if (certified) {
    result.outcome = Outcome::kCertified;
  } else if (listed) {
    result.outcome = Outcome::kUnproven;
  } else if (in_box) {
    result.outcome = Outcome::kInBox;
  } else {
    result.outcome = complete ? Outcome::kMissed : Outcome::kCapped;
  }
  switch (result.expect) {
    case Expect::kCertified: result.passed = certified; break;
    case Expect::kListed: result.passed = listed; break;
    case Expect::kInBox: result.passed = listed || in_box; break;
  }
  if (!complete) result.passed = false;  // a capped search fails whatever it found
  result.passed = result.passed && result.spurious == 0;

  const std::string stats =
      fmt::format("{} solutions ({} certified), dimension {}, {} solution boxes, {} boxes, {:.2f} s",
                  result.solutions, result.certified, result.dimension, set.boxes.size(),
                  result.boxes, result.seconds);
  if (!complete) {
    result.reason = fmt::format("the search stopped at the box limit ({} boxes); {}", max_boxes, stats);
  } else if (!result.passed && result.spurious == 0) {
    result.reason = fmt::format("expected {}, got {}; {}", ExpectName(result.expect),
                                OutcomeName(result.outcome), stats);
  } else if (result.spurious > 0) {
    result.reason = fmt::format("{} certified solution(s) with a 4x4 closure residual up to {:.1e}; {}",
                                result.spurious, result.worst_spurious, stats);
  }
  return result;
}

// ---- Generators, one per family.

inline double RandomAngle(Random& r) { return r.Uniform(-kPi, kPi); }

inline void SetTarget(PlantedCase* c) { c->chain.target = Pose(c->chain, c->root); }

/// A general 6R: d, a in [-1, 1], twists uniform.
inline PlantedCase General6R(std::uint64_t seed) {
  Random r(seed);
  PlantedCase c;
  for (int i = 0; i < 6; ++i) {
    c.chain.links.push_back(DhLink::Revolute(r.Uniform(-1, 1), RandomAngle(r), r.Uniform(-1, 1)));
    c.root.push_back(RandomAngle(r));
  }
  SetTarget(&c);
  return c;
}

/// Twists in {0, ±π/2}, each d and a zero half of the time (never two coincident
/// axes, never four parallel ones in a row); half of the joints planted at 0, ±π/2 or π.
/// Such special geometry is often mobile (a positive-dimensional solution set through
/// every root); a draw whose closure Jacobian at the root is rank-deficient is redrawn.
inline PlantedCase Twists6R(std::uint64_t seed) {
  Random r(seed);
  const std::vector<double> twists = {0.0, kPi / 2, -kPi / 2};
  const std::vector<double> special = {0.0, kPi / 2, -kPi / 2, kPi};
  PlantedCase c;
  for (int attempt = 0; attempt < 100; ++attempt) {
    c = PlantedCase{};
    int parallel_run = 0;
    for (int i = 0; i < 6; ++i) {
      double alpha = r.Pick(twists);
      if (alpha == 0 && parallel_run >= 2) alpha = r.Chance(0.5) ? kPi / 2 : -kPi / 2;
      parallel_run = alpha == 0 ? parallel_run + 1 : 0;
      const double d = r.Chance(0.5) ? 0.0 : r.Uniform(-1, 1);
      double a = r.Chance(0.5) ? 0.0 : r.Uniform(-1, 1);
      if (alpha == 0 && a == 0) a = r.Uniform(0.2, 1) * (r.Chance(0.5) ? 1 : -1);
      c.chain.links.push_back(DhLink::Revolute(d, alpha, a));
      c.root.push_back(r.Chance(0.5) ? r.Pick(special) : RandomAngle(r));
    }
    SetTarget(&c);
    if (JacobianRatio(c.chain, c.root) > 1e-6) break;
  }
  return c;
}

/// A general 6R whose planted angles are mostly 0, ±π/2 or π, on full ranges.
inline PlantedCase SpecialAngles6R(std::uint64_t seed) {
  PlantedCase c = General6R(seed);
  Random r(seed ^ 0x5bd1e995ULL);
  const std::vector<double> special = {0.0, kPi / 2, -kPi / 2, kPi};
  for (double& q : c.root) {
    if (r.Chance(0.7)) q = r.Pick(special);
  }
  SetTarget(&c);
  return c;
}

/// A general 6R with one to three joints whose range ends at the planted angle (itself
/// random or 0, ±π/2, π). The proof box of such a root reaches outside the range, and the
/// library then does not count it as certified: it must be listed.
inline PlantedCase RangeEnds6R(std::uint64_t seed) {
  PlantedCase c = SpecialAngles6R(seed);
  Random r(seed ^ 0x27d4eb2fULL);
  const int ends = r.Int(1, 3);
  for (int k = 0; k < ends; ++k) {
    const int i = r.Int(0, 5);
    const double q = c.root[i];
    const double width = r.Uniform(0.2, 2.5);
    c.chain.links[i].theta_range = r.Chance(0.5) ? Range{q, q + width} : Range{q - width, q};
  }
  c.expect = Expect::kListed;
  c.note = "a root on a range end is listed but not certified (its proof box leaves the range)";
  return c;
}

/// A general 6R whose joints have narrow ranges [θ* − w, θ* + w] shifted by 2kπ, one k
/// per case with |k| ≤ 10 (joint ranges are taken modulo 2π). Joints left unshifted keep
/// the full turn.
inline PlantedCase ShiftedRanges6R(std::uint64_t seed) {
  PlantedCase c = General6R(seed);
  Random r(seed ^ 0x165667b1ULL);
  const int k = r.Int(-10, 10);
  for (size_t i = 0; i < 6; ++i) {
    if (r.Chance(0.25)) continue;
    const double w = r.Uniform(0.1, 0.5);
    c.chain.links[i].theta_range = Range{c.root[i] - w + 2 * kPi * k, c.root[i] + w + 2 * kPi * k};
  }
  c.note = fmt::format("ranges shifted by 2pi*{}", k);
  return c;
}

/// A general 6R with every length (and the target's translation) multiplied by
/// s = 10^e, e an integer in [-6, 6].
inline PlantedCase Scaled6R(std::uint64_t seed) {
  PlantedCase c = General6R(seed);
  Random r(seed ^ 0x85ebca6bULL);
  const double s = std::pow(10.0, r.Int(-6, 6));
  for (DhLink& l : c.chain.links) l.d *= s, l.a *= s;
  SetTarget(&c);
  c.note = fmt::format("lengths scaled by {:g}", s);
  return c;
}

/// Six joint variables on R, P and C links (at most three sliding ones), general
/// geometry; every d has a finite range around its planted value, which is sometimes
/// one of its ends.
inline PlantedCase PrismaticCylindrical(std::uint64_t seed) {
  Random r(seed);
  PlantedCase c;
  int variables = 0, slides = 0;
  bool on_end = false;
  while (variables < 6) {
    const int left = 6 - variables;
    int kind = r.Int(0, 2);  // 0 R, 1 P, 2 C
    if (kind == 2 && left < 2) kind = r.Int(0, 1);
    if (kind != 0 && slides >= 3) kind = 0;
    auto d_range = [&](double d) {
      if (r.Chance(0.15)) {
        on_end = true;
        const double w = r.Uniform(0.3, 1.5);
        return r.Chance(0.5) ? Range{d, d + w} : Range{d - w, d};
      }
      return Range{d - r.Uniform(0.2, 1.5), d + r.Uniform(0.2, 1.5)};
    };
    const double alpha = RandomAngle(r), a = r.Uniform(-1, 1);
    if (kind == 0) {
      c.chain.links.push_back(DhLink::Revolute(r.Uniform(-1, 1), alpha, a));
      c.root.push_back(RandomAngle(r));
      variables += 1;
    } else if (kind == 1) {
      const double d = r.Uniform(-1, 1);
      c.chain.links.push_back(DhLink::Prismatic(RandomAngle(r), alpha, a, d_range(d)));
      c.root.push_back(d);
      variables += 1, slides += 1;
    } else {
      const double theta = RandomAngle(r), d = r.Uniform(-1, 1);
      DhLink l;
      l.joint = DhJoint::kCylindrical;
      l.alpha = alpha, l.a = a;
      l.d_range = d_range(d);
      c.chain.links.push_back(l);
      c.root.push_back(theta);
      c.root.push_back(d);
      variables += 2, slides += 1;
    }
  }
  if (on_end) {
    c.expect = Expect::kListed;
    c.note = "a d on a range end: listed, not certified (its proof box leaves the range)";
  }
  SetTarget(&c);
  return c;
}

/// Near-singular roots: a 6R with a spherical wrist posed at θ5 = ε (ε = 0 is the wrist
/// singularity, where θ4 + θ6 alone is fixed), or a planar 3R posed at θ2 = ε, whose
/// elbow-up and elbow-down solutions ±ε merge as ε → 0. A box around the root is enough.
inline PlantedCase NearSingular(std::uint64_t seed) {
  Random r(seed);
  PlantedCase c;
  const std::vector<double> epsilons = {0.0, 1e-7, 1e-5, 1e-3};
  const double eps = r.Pick(epsilons) * (r.Chance(0.5) ? 1 : -1);
  if (r.Chance(0.5)) {
    for (int i = 0; i < 3; ++i) {
      c.chain.links.push_back(DhLink::Revolute(r.Uniform(-1, 1), RandomAngle(r), r.Uniform(-1, 1)));
    }
    const double s4 = r.Chance(0.5) ? 1 : -1, s5 = r.Chance(0.5) ? 1 : -1;
    c.chain.links.push_back(DhLink::Revolute(r.Uniform(-1, 1), s4 * kPi / 2, 0.0));
    c.chain.links.push_back(DhLink::Revolute(0.0, s5 * kPi / 2, 0.0));
    c.chain.links.push_back(DhLink::Revolute(r.Uniform(-1, 1), RandomAngle(r), r.Uniform(-1, 1)));
    for (int i = 0; i < 6; ++i) c.root.push_back(i == 4 ? eps : RandomAngle(r));
    c.note = fmt::format("spherical wrist at theta5 = {:g}", eps);
    if (std::abs(eps) < 1e-4) c.sigma = 1e-2;  // θ4 + θ6 alone is (nearly) fixed: a curve
  } else {
    for (int i = 0; i < 3; ++i) {
      c.chain.links.push_back(DhLink::Revolute(0.0, 0.0, r.Uniform(0.3, 1) * (r.Chance(0.5) ? 1 : -1)));
    }
    c.root = {RandomAngle(r), eps, RandomAngle(r)};
    c.note = fmt::format("planar 3R at theta2 = {:g}", eps);
  }
  c.expect = Expect::kInBox;
  SetTarget(&c);
  return c;
}

/// Small chains: a planar 2R or 3R (twists 0, d = 0), a spherical 3R wrist (all
/// lengths 0), or a spatial 3R with a full pose. Only the planar 3R and the wrist give
/// square systems; the 2R and the spatial 3R are over-determined and cannot be
/// certified, so their roots must be listed.
inline PlantedCase SmallChain(std::uint64_t seed) {
  Random r(seed);
  PlantedCase c;
  const int kind = r.Int(0, 3);
  auto length = [&] { return r.Uniform(0.2, 1.2) * (r.Chance(0.5) ? 1 : -1); };
  if (kind == 0 || kind == 1) {  // planar 2R / 3R
    const int n = kind == 0 ? 2 : 3;
    for (int i = 0; i < n; ++i) c.chain.links.push_back(DhLink::Revolute(0.0, 0.0, length()));
    c.note = fmt::format("planar {}R", n);
  } else if (kind == 2) {  // spherical wrist
    const double s = r.Chance(0.5) ? 1 : -1;
    c.chain.links = {DhLink::Revolute(0.0, s * kPi / 2, 0.0), DhLink::Revolute(0.0, -s * kPi / 2, 0.0),
                     DhLink::Revolute(0.0, 0.0, 0.0)};
    c.note = "spherical wrist";
  } else {  // spatial 3R
    for (int i = 0; i < 3; ++i) {
      c.chain.links.push_back(DhLink::Revolute(r.Uniform(-1, 1), RandomAngle(r), r.Uniform(-1, 1)));
    }
    c.note = "spatial 3R, full pose";
  }
  for (size_t i = 0; i < c.chain.links.size(); ++i) {
    c.root.push_back(r.Chance(0.3) ? r.Pick(std::vector<double>{0.0, kPi / 2, -kPi / 2, kPi})
                                   : RandomAngle(r));
  }
  if (kind == 0 || kind == 3) c.expect = Expect::kListed;
  // The wrist at θ2 = 0 or π has axes 1 and 3 in line: θ1 + θ3 (or θ1 − θ3) alone is
  // fixed, a curve of solutions.
  if (kind == 2 && std::abs(std::sin(c.root[1])) < 1e-12) c.sigma = 1e-2;
  SetTarget(&c);
  return c;
}

struct Family {
  const char* name;
  PlantedCase (*make)(std::uint64_t seed);
};

inline const std::vector<Family>& Families() {
  static const std::vector<Family> families = {
      {"general-6r", General6R},       {"twists-6r", Twists6R},
      {"special-angles", SpecialAngles6R}, {"range-ends", RangeEnds6R},
      {"shifted-ranges", ShiftedRanges6R}, {"scaled-lengths", Scaled6R},
      {"prismatic-cylindrical", PrismaticCylindrical}, {"near-singular", NearSingular},
      {"small-chains", SmallChain},
  };
  return families;
}

/// Case `index` of a family under `seed`, labelled "<family>#<index>/seed <seed>".
inline PlantedCase MakeCase(const Family& family, std::uint64_t seed, int index) {
  PlantedCase c = family.make(CaseSeed(seed, family.name, index));
  c.family = family.name;
  c.label = fmt::format("{}#{}-seed{}", family.name, index, seed);
  return c;
}

}  // namespace constraint::planted

#endif  // CONSTRAINT_TESTS_CASES_PLANTED_ROOTS_H_
