#include "constraint/host/diagnostics.h"

#include <algorithm>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <fmt/format.h>

#include "constraint/model/rigid_transform.h"

namespace constraint {
namespace {

// A small motion along one of the six twist directions (rotations about x, y, z, then
// translations along them).
Eigen::Matrix4d Twist(int direction, double h) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (direction < 3) {
    m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(direction)).toRotationMatrix();
  } else {
    m(direction - 3, 3) = h;
  }
  return m;
}

// The closure of every independent loop as one vector (the top 3×4 of Π − I per loop),
// with joint `released` (if ≥ 0) given the extra motion `extra` after its own.
class Closure {
 public:
  explicit Closure(const AssemblyFormulation& f) : f_(f) {}
  Eigen::VectorXd operator()(const std::vector<double>& all, int released = -1,
                             const Eigen::Matrix4d& extra = Eigen::Matrix4d::Identity()) const {
    const LoopSet& loops = f_.loops();
    Eigen::VectorXd r(12 * loops.independent);
    for (int l = 0; l < loops.independent; ++l) {
      Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
      for (const JointStep& s : loops.loops[l].steps) {
        const Joint& joint = f_.assembly().joints()[s.joint];
        const size_t n = JointVariables(joint.type).size();
        const std::span<const double> q(all.data() + f_.first_variable(s.joint), n);
        Eigen::Matrix4d m = joint.frame_a.Transform() * JointMotionMatrix(joint.type, q);
        if (s.joint == released) m = m * extra;
        m = m * RigidInverse(joint.frame_b.Transform());
        p = p * (s.forward ? m : RigidInverse(m));
      }
      for (int i = 0; i < 3; ++i) {
        for (int c = 0; c < 4; ++c) r(12 * l + 4 * i + c) = p(i, c) - (i == c ? 1.0 : 0.0);
      }
    }
    return r;
  }

 private:
  const AssemblyFormulation& f_;
};

int Rank(const Eigen::MatrixXd& m) {
  if (m.cols() == 0 || m.rows() == 0) return 0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd s = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) rank += s(i) > 1e-7 * std::max(1.0, s(0));
  return rank;
}

}  // namespace

AssemblyDiagnostics Diagnose(const AssemblyFormulation& formulation,
                             std::span<const double> unknowns) {
  AssemblyDiagnostics d;
  const std::vector<double> all = formulation.JointValues(unknowns);
  const std::vector<JointVariableInfo>& vars = formulation.joint_variables();
  const Closure closure(formulation);
  const double h = 1e-6;
  const int rows = 12 * formulation.loops().independent;
  std::vector<int> unknown_index;
  for (size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].role == VariableRole::kUnknown) unknown_index.push_back(static_cast<int>(i));
    if (vars[i].role == VariableRole::kFree) d.free_variables.push_back(vars[i].name);
  }
  Eigen::MatrixXd jac(rows, static_cast<Eigen::Index>(unknown_index.size()));
  for (size_t c = 0; c < unknown_index.size(); ++c) {
    std::vector<double> plus = all, minus = all;
    plus[unknown_index[c]] += h;
    minus[unknown_index[c]] -= h;
    jac.col(static_cast<Eigen::Index>(c)) = (closure(plus) - closure(minus)) / (2 * h);
  }
  const int rank = Rank(jac);
  // Each coupling the formulation keeps (a driven side is substituted away) is one row
  // more, q_b − ratio·q_a, over the unknowns and the free variables it joins (README,
  // "Couplings"): a gear on a crank takes the freedom it ties.
  const Assembly& assembly = formulation.assembly();
  std::vector<int> columns = unknown_index;  // the freedoms, by joint-order variable
  int free_left = static_cast<int>(d.free_variables.size());
  auto column_of = [&](size_t i) -> Eigen::Index {
    const auto at = std::find(columns.begin(), columns.end(), static_cast<int>(i));
    if (at != columns.end()) return at - columns.begin();
    if (vars[i].role != VariableRole::kFree) return -1;  // driven: a constant
    columns.push_back(static_cast<int>(i));
    --free_left;
    return static_cast<Eigen::Index>(columns.size()) - 1;
  };
  std::vector<std::pair<Eigen::Index, Eigen::Index>> coupled;  // columns of q_a, q_b
  for (size_t c = 0; c < assembly.couplings().size(); ++c) {
    const Coupling& k = assembly.couplings()[c];
    const size_t ia = static_cast<size_t>(formulation.first_variable(assembly.CouplingJointA(static_cast<int>(c))) + k.variable_a);
    const size_t ib = static_cast<size_t>(formulation.first_variable(assembly.CouplingJointB(static_cast<int>(c))) + k.variable_b);
    const Eigen::Index a = column_of(ia);
    coupled.emplace_back(a, column_of(ib));
  }
  Eigen::MatrixXd with_couplings = Eigen::MatrixXd::Zero(rows + static_cast<Eigen::Index>(coupled.size()),
                                                         static_cast<Eigen::Index>(columns.size()));
  with_couplings.topLeftCorner(rows, jac.cols()) = jac;
  for (size_t c = 0; c < coupled.size(); ++c) {
    const Eigen::Index row = rows + static_cast<Eigen::Index>(c);
    if (coupled[c].first >= 0) with_couplings(row, coupled[c].first) = -assembly.couplings()[c].ratio;
    if (coupled[c].second >= 0) with_couplings(row, coupled[c].second) = 1.0;
  }
  const int coupled_rank = Rank(with_couplings);
  d.degrees_of_freedom = static_cast<int>(columns.size()) - coupled_rank + free_left;
  d.dependent_conditions = 6 * formulation.loops().independent - rank;
  if (with_couplings.cols() > coupled_rank) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(with_couplings, Eigen::ComputeFullV);
    const Eigen::MatrixXd null = svd.matrixV().rightCols(with_couplings.cols() - coupled_rank);
    for (Eigen::Index c = 0; c < jac.cols(); ++c) {
      if (null.row(c).norm() > 1e-6) d.moving_variables.push_back(vars[unknown_index[c]].name);
    }
  }
  for (size_t j = 0; j < formulation.assembly().joints().size(); ++j) {
    if (!formulation.loops().in_loop[j]) continue;
    Eigen::MatrixXd extended(rows, jac.cols() + 6);
    extended.leftCols(jac.cols()) = jac;
    for (int t = 0; t < 6; ++t) {
      extended.col(jac.cols() + t) = (closure(all, static_cast<int>(j), Twist(t, h)) -
                                      closure(all, static_cast<int>(j), Twist(t, -h))) / (2 * h);
    }
    // Removing the joint (replacing it by six freedoms, its own among them) changes
    // the freedom by (6 − f) − (rank_ext − rank); none means all its conditions are
    // implied by the other joints.
    const int f = static_cast<int>(JointVariables(formulation.assembly().joints()[j].type).size());
    if (Rank(extended) - rank == 6 - f) {
      d.redundant_joints.push_back(formulation.assembly().joints()[j].name);
    }
  }
  d.summary = fmt::format(
      "{} degree{} of freedom{}{}; {} dependent closure condition{}{}", d.degrees_of_freedom,
      d.degrees_of_freedom == 1 ? "" : "s",
      d.moving_variables.empty() ? "" : fmt::format(" (moving: {})", fmt::join(d.moving_variables, ", ")),
      d.free_variables.empty() ? "" : fmt::format(" (free: {})", fmt::join(d.free_variables, ", ")),
      d.dependent_conditions, d.dependent_conditions == 1 ? "" : "s",
      d.redundant_joints.empty() ? ""
                                 : fmt::format("; redundant joints: {}", fmt::join(d.redundant_joints, ", ")));
  return d;
}

}  // namespace constraint
