#include "constraint/model/coupled_values.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace constraint {
namespace {

// Where each joint's variables start in joint order.
std::vector<int> FirstVariables(const Assembly& assembly) {
  std::vector<int> first;
  int at = 0;
  for (const Joint& joint : assembly.joints()) {
    first.push_back(at);
    at += static_cast<int>(JointVariables(joint.type).size());
  }
  return first;
}

}  // namespace

std::optional<CoupledValues> FollowCouplings(const Assembly& part, const std::vector<double>& near) {
  constexpr double kTurn = 2 * std::numbers::pi;
  const std::vector<int> first = FirstVariables(part);
  std::vector<double> q = near;
  std::vector<bool> driven(q.size(), false);
  for (size_t j = 0; j < part.joints().size(); ++j) {
    const Joint& joint = part.joints()[j];
    for (size_t v = 0; v < JointVariables(joint.type).size(); ++v) {
      if (const std::optional<double> value = joint.setting(v).value) {
        q[static_cast<size_t>(first[j]) + v] = *value;
        driven[static_cast<size_t>(first[j]) + v] = true;
      }
    }
  }
  Assembly check = part;  // Drive checks a followed value against its range
  const size_t count = part.couplings().size();
  std::vector<std::pair<int, int>> followed;  // joint, variable
  std::vector<bool> follows(q.size(), false);
  // Chains of couplings settle in as many passes as there are couplings.
  for (size_t pass = 0; pass <= count; ++pass) {
    followed.clear();
    for (size_t c = 0; c < count; ++c) {
      const Coupling& k = part.couplings()[c];
      const int ja = part.CouplingJointA(static_cast<int>(c)), jb = part.CouplingJointB(static_cast<int>(c));
      const Joint& joint_a = part.joints()[static_cast<size_t>(ja)];
      const Joint& joint_b = part.joints()[static_cast<size_t>(jb)];
      const size_t ia = static_cast<size_t>(first[static_cast<size_t>(ja)] + k.variable_a);
      const size_t ib = static_cast<size_t>(first[static_cast<size_t>(jb)] + k.variable_b);
      const double offset = k.offset.value_or(0.0);
      const bool b_angle =
          JointVariables(joint_b.type)[static_cast<size_t>(k.variable_b)].kind == VariableKind::kAngle;
      if (!driven[ib]) {
        double qb = k.ratio * CouplingDriverValue(joint_a, k.variable_a, q[ia]) + offset;
        if (b_angle) qb = CouplingDriverValue(joint_b, k.variable_b, qb);
        q[ib] = qb;
        follows[ib] = true;
        followed.emplace_back(jb, k.variable_b);
      } else if (!driven[ia]) {
        // q_a is an angle for every kind; read within its turn, as the coupling reads it.
        const double lo = joint_a.setting(static_cast<size_t>(k.variable_a))
                              .range.value_or(DefaultJointRange(joint_a.type, static_cast<size_t>(k.variable_a)))
                              .lo;
        const double base = CouplingDriverValue(joint_a, k.variable_a, (q[ib] - offset) / k.ratio);
        const double period = b_angle ? kTurn / std::abs(k.ratio) : kTurn;
        std::optional<double> best;
        for (double qa = base - period * std::floor((base - lo) / period); qa < lo + kTurn; qa += period) {
          if (!check.Drive(ja, static_cast<size_t>(k.variable_a), qa).ok()) continue;
          const double d = std::abs(std::remainder(qa - near[ia], kTurn));
          if (!best || d < std::abs(std::remainder(*best - near[ia], kTurn))) best = qa;
          if (!b_angle) break;  // a length q_b has one q_a
        }
        if (!best) return std::nullopt;
        q[ia] = *best;
        follows[ia] = true;
        followed.emplace_back(ja, k.variable_a);
      }
    }
  }
  for (const auto& [j, v] : followed) {
    if (!check.Drive(j, static_cast<size_t>(v), q[static_cast<size_t>(first[static_cast<size_t>(j)] + v)]).ok()) {
      return std::nullopt;
    }
  }
  for (size_t c = 0; c < count; ++c) {
    const Coupling& k = part.couplings()[c];
    const double qb = q[static_cast<size_t>(first[static_cast<size_t>(part.CouplingJointB(static_cast<int>(c)))] + k.variable_b)];
    if (std::abs(CouplingResidual(part, static_cast<int>(c), q, first)) > 1e-9 * std::max(1.0, std::abs(qb))) {
      return std::nullopt;  // both sides driven, and they disagree
    }
  }
  return CoupledValues{std::move(q), std::move(follows)};
}

}  // namespace constraint
