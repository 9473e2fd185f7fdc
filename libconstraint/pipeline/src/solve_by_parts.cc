#include "constraint/pipeline/solve_by_parts.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "constraint/algebra/dense_multi_affine.h"
#include "constraint/algebra/system_jacobian.h"
#include "constraint/analyze/placement.h"
#include "constraint/formulate/assembly_closure.h"
#include "constraint/graph/assembly_parts.h"
#include "constraint/graph/constraint_graph.h"
#include "constraint/graph/loop_set.h"
#include "constraint/graph/tree_poses.h"
#include "constraint/model/coupled_values.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/search/newton.h"

namespace constraint {
namespace {

// Rank decisions on the Jacobian at the projected placement (relative to its largest
// pivot), as Newton's own (newton.h).
constexpr double kRankThreshold = 1e-8;
// Largest equation residual of a point taken to be on a part's closure.
constexpr double kOnClosure = 1e-9;
// The resolution of the coarse search that finds the motion when the placement is far
// from it (the thesis's σ for motion sets).
constexpr double kCoarseSigma = 1e-2;

// The assembly of just these joints (in this order) and the bodies they join.
Assembly SubAssembly(const Assembly& assembly, const std::vector<int>& joints,
                     const std::vector<std::pair<int, double>>& held_values,
                     const std::vector<int>& first) {
  std::vector<bool> used(assembly.bodies().size(), false);
  for (int j : joints) {
    used[static_cast<size_t>(assembly.BodyA(j))] = true;
    used[static_cast<size_t>(assembly.BodyB(j))] = true;
  }
  AssemblyBuilder builder;
  for (size_t b = 0; b < used.size(); ++b) {
    if (used[b]) builder.AddBody(assembly.bodies()[b]);
  }
  for (int j : joints) {
    Joint copy = assembly.joints()[static_cast<size_t>(j)];
    const size_t n = JointVariables(copy.type).size();
    for (const auto& [index, value] : held_values) {
      if (index < first[j] || index >= first[j] + static_cast<int>(n)) continue;
      copy.variables.resize(n);
      copy.variables[static_cast<size_t>(index - first[j])].value = value;
    }
    builder.AddJoint(std::move(copy));
  }
  for (size_t c = 0; c < assembly.couplings().size(); ++c) {
    const int ci = static_cast<int>(c);
    if (std::find(joints.begin(), joints.end(), assembly.CouplingJointA(ci)) != joints.end() &&
        std::find(joints.begin(), joints.end(), assembly.CouplingJointB(ci)) != joints.end()) {
      builder.AddCoupling(assembly.couplings()[c]);
    }
  }
  StatusOr<Assembly> built = builder.Build();
  if (!built.ok()) throw std::invalid_argument(built.status().message());
  return std::move(built).value();
}

// Newton with minimum-norm steps on the primary equations from the unknowns `start`
// (joint values): the nearest point of the closure, as unknowns' joint values, with the
// Jacobian there in search coordinates.
struct Projection {
  std::vector<double> unknowns;
  Eigen::MatrixXd jacobian;
};
std::optional<Projection> Project(const EquationSystem& system, std::span<const double> start) {
  Monomial far = 0;
  const std::vector<double> x = SearchCoordinates(system, start, &far);
  std::vector<DenseMultiAffine> equations;
  for (int e : system.primary_equations()) equations.emplace_back(system.ChartPolynomial(e, far));
  const NewtonResult newton = NewtonSolve(equations, system, far, x, {.max_iterations = 50});
  // Converged onto the closure, not to a least-squares point beside it (the equations
  // are in length units of order 1).
  if (!newton.converged || !(newton.residual <= kOnClosure)) return std::nullopt;
  Projection p;
  p.unknowns = JointValues(system, far, newton.x);
  Eigen::VectorXd f;
  const Eigen::VectorXd at = Eigen::Map<const Eigen::VectorXd>(newton.x.data(), static_cast<Eigen::Index>(newton.x.size()));
  Eigen::MatrixXd loops;
  EvaluateWithJacobian(equations, at, &f, &loops);
  // A coupling is one equation more: its row joins the rank decision of what to hold.
  const Eigen::Index m = loops.rows(), k = static_cast<Eigen::Index>(system.couplings().size());
  p.jacobian = Eigen::MatrixXd::Zero(m + k, loops.cols());
  p.jacobian.topRows(m) = loops;
  for (Eigen::Index c = 0; c < k; ++c) {
    const CouplingEquation& e = system.couplings()[static_cast<size_t>(c)];
    double da = 0.0, db = 0.0;
    CouplingResidualAt(e, system.variables(), far, newton.x, &da, &db);
    if (e.a >= 0) p.jacobian(m + c, e.a) += da;
    if (e.b >= 0) p.jacobian(m + c, e.b) += db;
  }
  return p;
}

StatusOr<SolveReport> SolveByParts(const Problem& problem, const SolverOptions& options,
                                   const SolveStrategy& strategy, bool diagnose);

struct PartContext {
  bool diagnose;  // name the smallest set of joints that conflict when a part cannot close
  const Problem& problem;
  const SolverOptions& options;
  const SolveStrategy& strategy;
  const Assembly& assembly;
  const LoopSet& loops;
  const std::vector<int>& first;
  const std::vector<Eigen::Matrix4d>& placement;
  double length_scale;
};

// The part's bodies' world poses at the part's joint values (sub-assembly order of
// joints), floating roots at their placement.
double PartDistance(const PartContext& c, const AssemblyFormulation& f,
                    const std::vector<int>& sub_bodies, std::span<const double> sub_values) {
  const std::vector<Eigen::Matrix4d> relative = f.PosesAtJointValues(sub_values);
  std::vector<Eigen::Matrix4d> world, target;
  for (size_t b = 0; b < relative.size(); ++b) {
    const int body = sub_bodies[b];
    const Eigen::Matrix4d root = f.loops().floating[b]
                                     ? c.placement[static_cast<size_t>(sub_bodies[static_cast<size_t>(f.loops().root[b])])]
                                     : Eigen::Matrix4d::Identity();
    world.push_back(root * relative[b]);
    target.push_back(c.placement[static_cast<size_t>(body)]);
  }
  return PlacementDistance(world, target, c.length_scale);
}

// The part of the problem made of `joints` and the bodies they join (placement and
// settings kept), as a problem of its own.
Problem SubProblem(const PartContext& c, const std::vector<int>& joints) {
  Problem sub;
  sub.name = c.problem.name;
  sub.assembly = SubAssembly(c.assembly, joints, {}, c.first);
  sub.assembly_formulation = c.problem.assembly_formulation;
  sub.strategy = c.problem.strategy;
  sub.motion_set = false;
  for (const Body& b : sub.assembly->bodies()) {
    for (size_t k = 0; k < c.assembly.bodies().size(); ++k) {
      if (c.assembly.bodies()[k].name == b.name) sub.placement.push_back(c.placement[k]);
    }
  }
  return sub;
}

// A smallest set of the part's joints that cannot all hold (each of them needed: without
// any one the rest assembles), by deletion: a joint is left out for good when the others
// still cannot close. Nothing when a check is not conclusive (an incomplete search).
std::optional<std::vector<int>> MinimalConflict(const PartContext& c, const std::vector<int>& joints) {
  std::vector<int> conflict = joints;
  for (int j : joints) {
    std::vector<int> without;
    for (int k : conflict) {
      if (k != j) without.push_back(k);
    }
    if (without.empty()) continue;
    StatusOr<SolveReport> r = SolveByParts(SubProblem(c, without), c.options, c.strategy, false);
    if (!r.ok() || !r->summary.complete()) return std::nullopt;
    if (r->solutions.dimension < 0) conflict = std::move(without);
  }
  return conflict;
}

// Solves one loop part at the placement; fills `part` and the part's entries of `all`
// (joint-order values of the whole assembly) with its nearest mode.
// `sub` is SubAssembly of `joints`.
Status SolveLoopPart(const PartContext& c, const SolverOptions& options, const std::vector<int>& joints,
                     const Assembly& sub, std::vector<double>* all, PartReport* part,
                     SolverSummary* total) {
  std::vector<int> sub_bodies;  // sub body → assembly body
  for (const Body& b : sub.bodies()) {
    for (size_t k = 0; k < c.assembly.bodies().size(); ++k) {
      if (c.assembly.bodies()[k].name == b.name) sub_bodies.push_back(static_cast<int>(k));
    }
  }
  // Joint-order values of the sub-assembly ↔ of the whole one.
  std::vector<int> sub_index;
  for (int j : joints) {
    const size_t n = JointVariables(c.assembly.joints()[static_cast<size_t>(j)].type).size();
    for (size_t v = 0; v < n; ++v) sub_index.push_back(c.first[j] + static_cast<int>(v));
  }
  std::vector<double> near(sub_index.size());
  for (size_t i = 0; i < near.size(); ++i) near[i] = (*all)[static_cast<size_t>(sub_index[i])];

  const AssemblyFormulation f(sub, c.problem.assembly_formulation);
  const std::vector<JointVariableInfo>& vars = f.joint_variables();
  for (const JointVariableInfo& v : vars) {
    if (v.role != VariableRole::kDriven) part->variables.push_back(v.name);
  }
  std::vector<int> loop_ids;  // the part's loops, in the whole assembly's LoopSet
  for (int l = 0; l < c.loops.independent; ++l) {
    const std::vector<JointStep>& steps = c.loops.loops[l].steps;
    if (std::all_of(steps.begin(), steps.end(), [&](const JointStep& s) {
          return std::binary_search(joints.begin(), joints.end(), s.joint);
        })) {
      loop_ids.push_back(l);
    }
  }
  std::vector<std::string> joint_names;
  for (int j : joints) joint_names.push_back(c.assembly.joints()[static_cast<size_t>(j)].name);

  const EquationSystem& system = f.system();
  if (system.num_variables() == 0) {  // every joint fixed or driven: closes or not
    const double residual = f.ClosureResidual({});
    const double tolerance = 1e-9 * std::max(1.0, c.length_scale);
    if (residual <= tolerance) {
      part->dimension = 0;
      part->modes.push_back({{}, false, PartDistance(c, f, sub_bodies, near), residual});
      part->message = fmt::format("closes as given (residual {:.1e}; nothing to find)", residual);
    } else {
      part->dimension = -1;
      part->message = fmt::format("inconsistent: the joints {} cannot all hold as given (closure "
                                  "error {:.3g}); remove or change one of them",
                                  fmt::join(joint_names, ", "), residual);
    }
    part->summary.termination = Termination::kComplete;
    return Status::Ok();
  }

  std::vector<double> start;
  for (size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].role == VariableRole::kUnknown) start.push_back(near[i]);
  }
  // Hold the freedoms the projected placement shows; the rest is rigid.
  std::vector<std::pair<int, double>> held;  // sub joint-order index, value
  std::optional<Projection> p = Project(system, start);
  if (!p) {
    // The placement is far from the closure: a coarse search of the part's motion, and
    // the projection from its box nearest the placement.
    Problem coarse;
    coarse.name = c.problem.name;
    coarse.assembly = sub;
    coarse.assembly_formulation = c.problem.assembly_formulation;
    coarse.strategy = c.problem.strategy;
    coarse.motion_set = true;
    SolverOptions coarse_options = options;
    coarse_options.sigma = std::max(options.sigma, kCoarseSigma);
    coarse_options.progress = nullptr;
    StatusOr<SolveReport> motion = SolveMechanism(coarse, coarse_options, c.strategy);
    if (!motion.ok()) return motion.status();
    double best = 1e300;
    std::vector<double> centre;
    for (const JointBox& b : motion->solutions.boxes) {
      double d = 0.0;
      std::vector<double> mid(b.lo.size());
      for (size_t i = 0; i < mid.size(); ++i) {
        mid[i] = (b.lo[i] + b.hi[i]) / 2;
        const double diff = system.variables()[i].kind == VariableKind::kAngle
                                ? std::remainder(mid[i] - start[i], 2 * std::numbers::pi)
                                : mid[i] - start[i];
        d = std::max(d, std::abs(diff));
      }
      if (d < best) best = d, centre = std::move(mid);
    }
    if (!centre.empty()) p = Project(system, centre);
  }
  if (p) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(p->jacobian);
    qr.setThreshold(kRankThreshold);
    const Eigen::Index rank = qr.rank();
    for (Eigen::Index k = rank; k < p->jacobian.cols(); ++k) {
      const int unknown = qr.colsPermutation().indices()(k);
      for (size_t i = 0; i < vars.size(); ++i) {
        if (vars[i].role == VariableRole::kUnknown && vars[i].unknown == unknown) {
          held.emplace_back(static_cast<int>(i), p->unknowns[static_cast<size_t>(unknown)]);
        }
      }
    }
  }
  std::sort(held.begin(), held.end());
  for (const auto& [i, value] : held) part->held.push_back(vars[static_cast<size_t>(i)].name);

  // Sub-assembly joint order is the part's; the held variables become driven.
  std::vector<int> sub_first;
  int unused = 0;
  sub_first = FirstJointVariables(sub, &unused);
  std::vector<int> in_sub(joints.size());
  for (size_t k = 0; k < joints.size(); ++k) in_sub[k] = static_cast<int>(k);
  const Assembly rigid = SubAssembly(sub, in_sub, held, sub_first);
  Problem rigid_problem;
  rigid_problem.name = fmt::format("part ({})", fmt::join(joint_names, ", "));
  rigid_problem.assembly = rigid;
  rigid_problem.assembly_formulation = c.problem.assembly_formulation;
  rigid_problem.strategy = c.problem.strategy;
  rigid_problem.motion_set = true;
  StatusOr<SolveReport> solved = SolveMechanism(rigid_problem, options, c.strategy);
  if (!solved.ok()) return solved.status();  // cancelled, or an error with its code
  const SolveReport& r = *solved;
  part->summary = r.summary;
  total->AddCounts(r.summary);
  total->time_s += r.summary.time_s;
  if (r.solutions.dimension > 0) {
    part->dimension = static_cast<int>(held.size()) + r.solutions.dimension;
    part->message = fmt::format("still moves with {} held ({} more freedoms): listed as a motion "
                                "set only with --motion-set",
                                held.size(), r.solutions.dimension);
  } else {
    part->dimension = r.solutions.dimension < 0 ? -1 : static_cast<int>(held.size());
  }
  // Its modes (isolated configurations of what is left), nearest the placement first.
  for (size_t s = 0; r.assembly && s < r.assembly->configurations.size() && s < r.solutions.solutions.size(); ++s) {
    const std::vector<double>& q = r.assembly->configurations[s].joint_values;
    PartReport::Mode mode;
    for (size_t i = 0; i < vars.size(); ++i) {
      if (vars[i].role != VariableRole::kDriven) mode.values.push_back(q[i]);
    }
    mode.certified = r.solutions.solutions[s].certified;
    mode.distance = PartDistance(c, f, sub_bodies, q);
    mode.residual = LoopResidual(c.assembly, c.loops, loop_ids, [&] {
      std::vector<double> whole = *all;
      for (size_t i = 0; i < q.size(); ++i) whole[static_cast<size_t>(sub_index[i])] = q[i];
      return whole;
    }());
    part->modes.push_back(std::move(mode));
  }
  std::stable_sort(part->modes.begin(), part->modes.end(),
                   [](const PartReport::Mode& a, const PartReport::Mode& b) { return a.distance < b.distance; });
  if (part->modes.empty()) {
    if (r.summary.complete() && r.solutions.dimension < 0) {
      part->dimension = -1;
      if (c.diagnose) {
        if (const std::optional<std::vector<int>> conflict = MinimalConflict(c, joints)) {
          std::vector<std::string> names;
          for (int j : *conflict) names.push_back(c.assembly.joints()[static_cast<size_t>(j)].name);
          part->message = fmt::format("cannot close: the joints {} conflict (no configuration "
                                      "satisfies them all{}; proven): remove or change one of them",
                                      fmt::join(names, ", "),
                                      held.empty() ? "" : fmt::format(" with {} held", fmt::join(part->held, ", ")));
          return Status::Ok();
        }
      }
      part->message = held.empty()
                          ? fmt::format("cannot close: no configuration of the joints {} exists (proven)",
                                        fmt::join(joint_names, ", "))
                          : fmt::format("cannot close with {} held where the placement shows them "
                                        "(proven); the joints: {}",
                                        fmt::join(part->held, ", "), fmt::join(joint_names, ", "));
    }
    return Status::Ok();
  }
  if (part->message.empty()) {
    part->message = fmt::format("{} mode{}{}", part->modes.size(), part->modes.size() == 1 ? "" : "s",
                                held.empty() ? "" : fmt::format(" with {} held", fmt::join(part->held, ", ")));
  }
  // The nearest mode into the whole assembly's values.
  const PartReport::Mode& nearest = part->modes.front();
  size_t at = 0;
  for (size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].role != VariableRole::kDriven) (*all)[static_cast<size_t>(sub_index[i])] = nearest.values[at++];
  }
  return Status::Ok();
}

StatusOr<SolveReport> SolveByParts(const Problem& problem, const SolverOptions& options,
                                   const SolveStrategy& strategy, bool diagnose) {
  const auto start = std::chrono::steady_clock::now();
  const std::string source = problem.source();
  if (!problem.assembly) return Status::Error(source + ": not an assembly");
  const Assembly& assembly = *problem.assembly;
  SolveReport report = ReportFor(problem, options);
  report.strategy = "parts";
  try {
    const ConstraintGraph graph(assembly);
    const LoopSet loops = FindLoops(assembly, graph);
    const AssemblyParts split = SplitIntoParts(assembly, loops);
    int total = 0;
    const std::vector<int> first = FirstJointVariables(assembly, &total);
    std::vector<Eigen::Matrix4d> placement = problem.placement;
    if (placement.size() != assembly.bodies().size()) {
      placement.assign(assembly.bodies().size(), Eigen::Matrix4d::Identity());
    }
    // The values the placement shows; driven variables at their values.
    std::vector<double> all = JointValuesFromPlacements(assembly, placement);
    std::vector<JointVariableInfo> info;
    for (size_t j = 0; j < assembly.joints().size(); ++j) {
      const Joint& joint = assembly.joints()[j];
      const auto specs = JointVariables(joint.type);
      for (size_t v = 0; v < specs.size(); ++v) {
        JointVariableInfo item;
        item.name = joint.name + "." + std::string(specs[v].suffix);
        item.joint = static_cast<int>(j);
        item.index = static_cast<int>(v);
        item.kind = specs[v].kind;
        const size_t i = static_cast<size_t>(first[j]) + v;
        if (const std::optional<double> value = joint.setting(v).value) {
          all[i] = *value;
          item.role = VariableRole::kDriven;
        } else {
          item.role = loops.in_loop[j] ? VariableRole::kUnknown : VariableRole::kFree;
        }
        item.value = all[i];
        info.push_back(std::move(item));
      }
    }
    // Couplings without an offset take the one the placement (and the driven values) shows.
    const Assembly coupled = assembly.couplings().empty() ? assembly : WithCouplingOffsets(assembly, all, first);
    const PartContext context{diagnose, problem, options, strategy, coupled, loops, first,
                              placement, CharacteristicLength(assembly)};
    SolverSummary summary;
    summary.termination = Termination::kComplete;
    int dimension = 0;
    bool all_certified = true;
    int loop_parts = 0, solved_parts = 0;
    for (const AssemblyParts::Part& p : split.parts) loop_parts += p.on_loops;
    for (const AssemblyParts::Part& p : split.parts) {
      PartReport part;
      part.on_loops = p.on_loops;
      for (int j : p.joints) part.joints.push_back(assembly.joints()[static_cast<size_t>(j)].name);
      if (!p.on_loops) {  // joints on no loop: held where the placement shows them
        PartReport::Mode mode;
        mode.certified = true;
        std::vector<size_t> indices;  // joint-order index of each value of the part
        for (int j : p.joints) {
          for (size_t v = 0; v < JointVariables(assembly.joints()[static_cast<size_t>(j)].type).size(); ++v) {
            const size_t i = static_cast<size_t>(first[j]) + v;
            if (info[i].role == VariableRole::kDriven) continue;
            part.variables.push_back(info[i].name);
            indices.push_back(i);
          }
        }
        // A coupled variable follows its coupling (substitution, no search); the rest
        // are held.
        std::vector<bool> follows(indices.size(), false);
        bool consistent = true;
        if (!p.couplings.empty()) {
          const Assembly sub = SubAssembly(coupled, p.joints, {}, first);
          std::vector<size_t> whole;  // sub joint-order index → the assembly's
          for (int j : p.joints) {
            for (size_t v = 0; v < JointVariables(assembly.joints()[static_cast<size_t>(j)].type).size(); ++v) {
              whole.push_back(static_cast<size_t>(first[j]) + v);
            }
          }
          std::vector<double> near;
          for (size_t i : whole) near.push_back(all[i]);
          if (const std::optional<CoupledValues> q = FollowCouplings(sub, near)) {
            for (size_t k = 0; k < whole.size(); ++k) {
              all[whole[k]] = q->values[k];
              const auto at = std::find(indices.begin(), indices.end(), whole[k]);
              if (q->follows[k] && at != indices.end()) follows[static_cast<size_t>(at - indices.begin())] = true;
            }
          } else {
            consistent = false;
          }
        }
        if (!consistent) {
          std::vector<std::string> names;
          for (int c : p.couplings) names.push_back(coupled.couplings()[static_cast<size_t>(c)].name);
          part.dimension = -1;
          part.summary.termination = Termination::kComplete;
          part.message = fmt::format("inconsistent: the couplings {} cannot hold as driven (or a coupled "
                                     "value leaves its range); change a driven value or a range",
                                     fmt::join(names, ", "));
          if (!part.complete()) summary.termination = part.summary.termination;
          dimension = -1;
          all_certified = false;
          report.parts.push_back(std::move(part));
          continue;
        }
        for (size_t s = 0; s < indices.size(); ++s) {
          mode.values.push_back(all[indices[s]]);
          if (!follows[s]) part.held.push_back(info[indices[s]].name);
        }
        part.dimension = static_cast<int>(part.held.size());
        part.summary.termination = Termination::kComplete;
        part.message = p.couplings.empty()
                           ? "on no loop: held where the placement shows it"
                           : fmt::format("on no loop: {} held where the placement shows {}, the "
                                         "coupled variables follow by substitution",
                                         fmt::join(part.held, ", "), part.held.size() == 1 ? "it" : "them");
        part.modes.push_back(std::move(mode));
      } else {
        const Assembly sub = SubAssembly(coupled, p.joints, {}, first);
        if (Status sizes = CheckLoopSizes(sub, problem.assembly_formulation); !sizes.ok()) {
          return Status::Error(source + ": " + sizes.message());
        }
        if (options.cancel.cancelled()) return Status::Cancelled(source + ": cancelled");
        // One time limit for every part's search; progress shared out over the parts.
        SolverOptions part_options = options;
        part_options.time_limit_s = RemainingTimeLimit(options.time_limit_s, start);
        part_options.progress = ProgressStage(options.progress, static_cast<double>(solved_parts) / loop_parts,
                                              static_cast<double>(solved_parts + 1) / loop_parts);
        ++solved_parts;
        if (Status s = SolveLoopPart(context, part_options, p.joints, sub, &all, &part, &summary); !s.ok()) {
          if (s.code() == StatusCode::kCancelled) return s;
          return Status::Error(s.code(), source + ": " + s.message());
        }
      }
      if (!part.complete()) summary.termination = part.summary.termination;
      if (part.dimension < 0 || dimension < 0) {
        dimension = -1;
      } else {
        dimension += part.dimension;
      }
      all_certified = all_certified && !part.modes.empty() && part.modes.front().certified;
      report.parts.push_back(std::move(part));
    }
    // A coupling whose sides are both driven is an equation of no part (no part has its
    // variables as unknowns): it holds as given, or nothing assembles. (One in a part on
    // no loop is checked there.)
    std::vector<bool> in_part_on_no_loop(coupled.couplings().size(), false);
    for (const AssemblyParts::Part& p : split.parts) {
      for (int c : p.couplings) in_part_on_no_loop[static_cast<size_t>(c)] = !p.on_loops;
    }
    for (size_t c = 0; c < coupled.couplings().size(); ++c) {
      if (in_part_on_no_loop[c]) continue;
      const Coupling& k = coupled.couplings()[c];
      const int ja = coupled.CouplingJointA(static_cast<int>(c)), jb = coupled.CouplingJointB(static_cast<int>(c));
      const size_t ia = static_cast<size_t>(first[ja] + k.variable_a), ib = static_cast<size_t>(first[jb] + k.variable_b);
      if (info[ia].role != VariableRole::kDriven || info[ib].role != VariableRole::kDriven) continue;
      const double residual = CouplingResidual(coupled, static_cast<int>(c), all, first);
      if (std::abs(residual) <= 1e-9 * std::max(1.0, std::abs(all[ib]))) continue;
      PartReport part;
      part.joints = {assembly.joints()[static_cast<size_t>(ja)].name, assembly.joints()[static_cast<size_t>(jb)].name};
      part.dimension = -1;
      part.summary.termination = Termination::kComplete;
      part.message = fmt::format("inconsistent: the coupling '{}' does not hold at the driven values "
                                 "{} = {:g} and {} = {:g} (residual {:.3g}); change one of them",
                                 k.name, info[ia].name, all[ia], info[ib].name, all[ib], residual);
      dimension = -1;
      all_certified = false;
      report.parts.push_back(std::move(part));
    }
    summary.resolved_share = summary.complete() ? 1.0 : 0.0;
    report.summary = summary;
    if (options.progress && summary.complete()) options.progress(1.0);

    // The configuration with each part at its nearest mode, and every body's pose.
    AssemblyReport a;
    for (size_t b = 0; b < assembly.bodies().size(); ++b) {
      a.bodies.push_back(assembly.bodies()[b].name);
      a.pose_reference.push_back(assembly.bodies()[static_cast<size_t>(loops.root[b])].name);
      a.floating.push_back(loops.floating[b]);
    }
    a.joint_variables = info;
    for (int l = 0; l < loops.independent; ++l) {
      std::vector<std::string> names;
      for (const JointStep& s : loops.loops[l].steps) {
        names.push_back((s.forward ? "" : "~") + assembly.joints()[static_cast<size_t>(s.joint)].name);
      }
      a.loops.push_back(std::move(names));
    }
    a.independent_loops = loops.independent;
    MobilityReport& m = a.mobility;
    m.bodies = graph.num_vertices();
    m.joints = static_cast<int>(assembly.joints().size());
    for (const JointVariableInfo& v : info) {
      ++m.joint_freedoms;
      m.driven += v.role == VariableRole::kDriven;
      m.unknowns += v.role == VariableRole::kUnknown;
      m.free_variables += v.role == VariableRole::kFree;
    }
    // Each coupling takes one freedom.
    m.grubler = 6 * (graph.num_vertices() - graph.num_components()) - (6 * m.joints - m.joint_freedoms) -
                static_cast<int>(assembly.couplings().size());
    m.loops = loops.independent;
    m.dimension = dimension;
    m.found = dimension;
    m.verdict = dimension < 0   ? "does not assemble (see the parts)"
                : dimension == 0 ? "rigid at the placement: every mode is isolated"
                                 : fmt::format("moves: {} degree{} of freedom at the placement, held there",
                                               dimension, dimension == 1 ? "" : "s");
    for (size_t b = 0; b < assembly.bodies().size(); ++b) {
      if (loops.floating[b] && loops.root[b] == static_cast<int>(b)) {
        a.warnings.push_back(fmt::format("body '{}' and those joined to it touch no fixed body: they stay "
                                         "where the placement puts them",
                                         assembly.bodies()[b].name));
      }
    }
    report.variables.clear();
    for (const JointVariableInfo& v : info) {
      if (v.role == VariableRole::kDriven) continue;
      report.variables.push_back(v.name);
      report.variable_kinds.push_back(v.kind);
    }
    report.solutions.dimension = dimension;
    if (dimension >= 0) {
      AssemblyConfiguration config;
      config.joint_values = all;
      config.poses = TreePoses(assembly, loops, all, placement);
      config.distance = problem.placement.empty()
                            ? -1.0
                            : PlacementDistance(config.poses, placement, context.length_scale);
      Solution solution;
      for (size_t i = 0; i < info.size(); ++i) {
        if (info[i].role != VariableRole::kDriven) solution.values.push_back(all[i]);
      }
      solution.certified = all_certified;
      std::vector<int> every(static_cast<size_t>(loops.independent));
      for (int l = 0; l < loops.independent; ++l) every[static_cast<size_t>(l)] = l;
      solution.residual = LoopResidual(assembly, loops, every, all);
      report.solutions.solutions.push_back(std::move(solution));
      a.configurations.push_back(std::move(config));
    }
    for (const std::string& w : a.warnings) report.warnings.push_back(w);
    report.assembly = std::move(a);
  } catch (const std::invalid_argument& e) {
    return Status::Error(source + ": " + e.what());
  }
  report.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace

StatusOr<SolveReport> SolveAssemblyByParts(const Problem& problem, const SolverOptions& options,
                                           const SolveStrategy& strategy) {
  return SolveByParts(problem, options, strategy, /*diagnose=*/true);
}

}  // namespace constraint
