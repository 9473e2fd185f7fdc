#include "constraint/host/assembly_session.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "constraint/algebra/dense_multi_affine.h"
#include "constraint/system/angle_chart.h"
#include "constraint/analyze/placement.h"
#include "constraint/search/branch_and_prune.h"
#include "constraint/search/newton.h"
#include "constraint/graph/assembly_parts.h"
#include "constraint/graph/constraint_graph.h"
#include "constraint/graph/loop_set.h"
#include "constraint/graph/tree_poses.h"
#include "constraint/model/coupled_values.h"
#include "constraint/pipeline/solve_by_parts.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
// The fastest any joint may move per unit of the dragged variable between two accepted
// steps; faster means a jump to another branch (or a turning point, where the branch ends).
constexpr double kMaxJointRate = 20.0;

// What the session needs of an assembly without formulating its equations (which a
// large assembly has more unknowns for than one system may hold): its spanning tree and
// loops, where each joint's variables start, their kinds and driven values.
struct AssemblyIndex {
  explicit AssemblyIndex(const Assembly& assembly)
      : loops(FindLoops(assembly, ConstraintGraph(assembly))),
        first(FirstJointVariables(assembly, nullptr)) {
    for (const Joint& joint : assembly.joints()) {
      const auto specs = JointVariables(joint.type);
      for (size_t v = 0; v < specs.size(); ++v) {
        kinds.push_back(specs[v].kind);
        driven.push_back(joint.setting(v).value);
      }
    }
  }
  LoopSet loops;
  std::vector<int> first;
  std::vector<VariableKind> kinds;             // per joint variable, in joint order
  std::vector<std::optional<double>> driven;   // likewise
};

// Max-norm distance in joint space, angles modulo 2π.
double JointDistance(const std::vector<VariableKind>& kinds, const std::vector<double>& a,
                     const std::vector<double>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double diff = kinds[i] == VariableKind::kAngle
                            ? std::remainder(a[i] - b[i], 2 * kPi)
                            : a[i] - b[i];
    d = std::max(d, std::abs(diff));
  }
  return d;
}

// Newton (minimum-norm steps) on the primary equations and the couplings from the
// unknowns `start`.
std::optional<std::vector<double>> NewtonFrom(const EquationSystem& system,
                                              std::span<const double> start) {
  Monomial far = 0;
  const std::vector<double> x = SearchCoordinates(system, start, &far);
  std::vector<DenseMultiAffine> equations;
  for (int e : system.primary_equations()) equations.emplace_back(system.ChartPolynomial(e, far));
  const NewtonResult newton = NewtonSolve(equations, system, far, x, {.max_iterations = 50});
  if (!newton.converged) return std::nullopt;
  return JointValues(system, far, newton.x);
}

// The point of the motion set near the joint values `near`: Newton from them, and from
// the centre of the solution box nearest them (robust where `near` is far from the set
// or at a singular configuration); the converged point nearest `near` wins.
std::optional<std::vector<double>> ProjectJointValues(const AssemblyFormulation& f,
                                                      const SolutionSet& set,
                                                      const std::vector<double>& near) {
  const EquationSystem& system = f.system();
  std::vector<double> start(static_cast<size_t>(system.num_variables()), 0.0);
  for (size_t i = 0; i < f.joint_variables().size(); ++i) {
    const JointVariableInfo& v = f.joint_variables()[i];
    if (v.role == VariableRole::kUnknown) start[v.unknown] = near[i];
  }
  auto distance = [&](const std::vector<double>& unknowns) {
    double d = 0.0;
    for (size_t i = 0; i < unknowns.size(); ++i) {
      const double diff = system.variables()[i].kind == VariableKind::kAngle
                              ? std::remainder(unknowns[i] - start[i], 2 * kPi)
                              : unknowns[i] - start[i];
      d = std::max(d, std::abs(diff));
    }
    return d;
  };
  std::vector<std::vector<double>> starts = {start};
  double best_box = 1e300;
  std::vector<double> box_centre;
  for (const JointBox& b : set.boxes) {
    std::vector<double> c(b.lo.size());
    for (size_t i = 0; i < c.size(); ++i) c[i] = (b.lo[i] + b.hi[i]) / 2;
    if (const double d = distance(c); d < best_box) best_box = d, box_centre = c;
  }
  if (!box_centre.empty()) starts.push_back(box_centre);
  std::optional<std::vector<double>> best;
  for (const std::vector<double>& s : starts) {
    std::optional<std::vector<double>> found = NewtonFrom(system, s);
    if (!found || f.ClosureResidual(*found) > 1e-9) continue;
    if (!best || distance(*found) < distance(*best)) best = found;
  }
  if (!best) return std::nullopt;
  return f.JointValues(*best);
}

// Points of the whole solution set of a part that moves: Newton from the centre of every
// box of its moving components (every k-th box when there are more than `most`), kept
// where it converges onto the set.
std::vector<std::vector<double>> MotionSetPoints(const AssemblyFormulation& f,
                                                 const SolutionSet& set, size_t most) {
  const EquationSystem& system = f.system();
  std::vector<const JointBox*> boxes;
  for (const JointBox& b : set.boxes) {
    if (b.component >= 0 && set.components[static_cast<size_t>(b.component)].dimension > 0) {
      boxes.push_back(&b);
    }
  }
  const size_t stride = std::max<size_t>(1, (boxes.size() + most - 1) / most);
  std::vector<std::vector<double>> points;
  for (size_t k = 0; k < boxes.size(); k += stride) {
    std::vector<double> centre(boxes[k]->lo.size());
    for (size_t i = 0; i < centre.size(); ++i) centre[i] = (boxes[k]->lo[i] + boxes[k]->hi[i]) / 2;
    std::optional<std::vector<double>> found = NewtonFrom(system, centre);
    if (found && f.ClosureResidual(*found) <= 1e-9) points.push_back(f.JointValues(*found));
  }
  return points;
}

// The assembly of just these joints, the bodies they join and the couplings between them
// (SplitIntoParts puts both joints of a coupling into its part).
StatusOr<Assembly> SubAssembly(const Assembly& assembly, const std::vector<int>& joints) {
  std::set<int> bodies;
  for (int j : joints) {
    bodies.insert(assembly.BodyA(j));
    bodies.insert(assembly.BodyB(j));
  }
  AssemblyBuilder builder;
  for (int b : bodies) builder.AddBody(assembly.bodies()[static_cast<size_t>(b)]);
  for (int j : joints) builder.AddJoint(assembly.joints()[static_cast<size_t>(j)]);
  const std::set<int> in_part(joints.begin(), joints.end());
  for (size_t c = 0; c < assembly.couplings().size(); ++c) {
    const int ci = static_cast<int>(c);
    if (in_part.count(assembly.CouplingJointA(ci)) && in_part.count(assembly.CouplingJointB(ci))) {
      builder.AddCoupling(assembly.couplings()[c]);
    }
  }
  return builder.Build();
}

// `assembly` with each coupling that has no offset given the one that `joint_values`
// (every joint variable, driven ones at their values) show (docs/ARCHITECTURE.md,
// "Couplings"): a session's configurations satisfy its couplings, so the offsets read
// from its current one stay what the placement set.
Assembly WithOffsetsAt(const Assembly& assembly, const std::vector<double>& joint_values) {
  if (assembly.couplings().empty()) return assembly;
  return WithCouplingOffsets(assembly, joint_values, FirstJointVariables(assembly, nullptr));
}

// The assembly with variable `index` of joint `joint` driven at `value`.
StatusOr<Assembly> WithDriven(const Assembly& assembly, int joint, int index, double value) {
  Assembly copy = assembly;
  if (Status driven = copy.Drive(joint, static_cast<size_t>(index), value); !driven.ok()) return driven;
  return copy;
}

// One independent part: its joints, the assembly of just them, and where each of its
// variables (in the sub-assembly's joint order) sits in the whole assembly's.
struct PartView {
  std::vector<int> joints;
  Assembly sub;
  std::vector<size_t> flat;

  std::vector<double> Restrict(const std::vector<double>& all) const {
    std::vector<double> part;
    for (size_t i : flat) part.push_back(all[i]);
    return part;
  }
  void Scatter(const std::vector<double>& part, std::vector<double>* all) const {
    for (size_t k = 0; k < flat.size(); ++k) (*all)[flat[k]] = part[k];
  }
};

StatusOr<PartView> ViewOfPart(const Assembly& assembly, const std::vector<int>& first,
                              std::vector<int> joints) {
  StatusOr<Assembly> sub = SubAssembly(assembly, joints);
  if (!sub.ok()) return sub.status();
  PartView view{std::move(joints), std::move(sub).value(), {}};
  for (int j : view.joints) {
    const size_t n = JointVariables(assembly.joints()[static_cast<size_t>(j)].type).size();
    for (size_t v = 0; v < n; ++v) view.flat.push_back(static_cast<size_t>(first[static_cast<size_t>(j)]) + v);
  }
  return view;
}

// What one part's solve found: its modes as the part's joint values (in the order of
// its sub-assembly), each certified or not, and the part's dimension.
struct PartModes {
  std::vector<std::vector<double>> values;
  std::vector<bool> certified;
  int dimension = -1;
  SolveReport report;
};

// Every isolated mode of the part `sub`; for a part that moves, the values `near`
// projected onto its motion (kProjection) or points along it (kWholeSet).
StatusOr<PartModes> SolvePartModes(const Assembly& sub, const std::vector<double>& near,
                                   MotionModes motion, const SessionOptions& options,
                                   const SolverOptions& solver) {
  Problem mechanism;  // as SolveAssembly, with the session's strategy
  mechanism.path = "assembly";
  mechanism.assembly = sub;
  mechanism.assembly_formulation = options.formulation;
  mechanism.strategy = options.strategy;
  StatusOr<SolveReport> report = SolveMechanism(mechanism, solver);
  if (!report.ok()) return report.status();
  PartModes out;
  out.report = std::move(report).value();
  for (SolverSummary* summary : {&out.report.summary, &out.report.reduced_summary}) {
    if (summary->termination == Termination::kTimeLimit) {  // name the session's limit
      summary->message = TimeLimitMessage(options.solver.time_limit_s);
    }
  }
  const SolveReport& r = out.report;
  out.dimension = r.solutions.dimension;
  if (out.dimension == 0 || (out.dimension > 0 && motion == MotionModes::kWholeSet)) {
    for (size_t k = 0; k < r.assembly->configurations.size(); ++k) {
      out.values.push_back(r.assembly->configurations[k].joint_values);
      out.certified.push_back(r.solutions.solutions[k].certified);
    }
  }
  if (out.dimension > 0) {
    constexpr size_t kMaxModes = 4096;
    const AssemblyFormulation f(sub, options.formulation);
    std::vector<std::vector<double>> points;
    if (motion == MotionModes::kWholeSet) points = MotionSetPoints(f, r.solutions, kMaxModes);
    if (points.empty()) {  // the projection; also when no box of the set gave a point
      if (std::optional<std::vector<double>> q = ProjectJointValues(f, r.solutions, near)) {
        points.push_back(std::move(*q));
      }
    }
    for (std::vector<double>& q : points) {
      out.values.push_back(std::move(q));
      out.certified.push_back(false);
    }
  }
  return out;
}

}  // namespace

// What a drag of one variable needs of the assembly's structure, which driving it does
// not change: kept while the host drags the same variable (README, "The CAD path").
struct AssemblySession::DragPlan {
  int joint = -1;
  int index = -1;
  std::vector<std::optional<double>> offsets;  // the couplings' offsets it was made with
  AssemblyIndex whole;  // of the assembly with the variable driven
  // Every part through the joint: its loops' part, and each part a coupling of it
  // reaches (a coupling takes its driven joint into the part of its other side). None:
  // the joint is on no loop and coupled to nothing, and just takes the value.
  struct Moving {
    PartView view;
    int sub_joint = -1;  // the joint's index in view.sub
    bool on_loops = false;  // else joints on no loop whose coupled values follow
  };
  std::vector<Moving> parts;
  // Couplings whose sides are both driven: an equation of no part, which holds or leaves
  // nothing that assembles.
  std::vector<int> both_driven;
};

std::string_view DragOutcomeName(DragOutcome outcome) {
  switch (outcome) {
    case DragOutcome::kReached: return "reached";
    case DragOutcome::kBranchEnds: return "branch ends";
    case DragOutcome::kInfeasible: break;
  }
  return "infeasible";
}

AssemblySession::AssemblySession(Assembly assembly, SessionOptions options, CancelToken cancel)
    : assembly_(std::move(assembly)),
      options_(options),
      cancel_(cancel),
      placement_(assembly_.bodies().size(), Eigen::Matrix4d::Identity()) {
  if (options_.length_scale <= 0) options_.length_scale = CharacteristicLength(assembly_);
  options_.solver.cancel = cancel_;
}

StatusOr<AssemblySession> AssemblySession::Create(Assembly assembly, SessionOptions options,
                                                  CancelToken cancel) {
  std::string why;
  if (!options.solver.IsValid(&why)) return Status::Error("options: " + why);
  if (options.strategy != "auto" && options.strategy != "plain") {
    return Status::Error(fmt::format("options: strategy must be \"auto\" or \"plain\", got \"{}\"",
                                     options.strategy));
  }
  if (!(options.max_drag_step > 0) || !std::isfinite(options.max_drag_step)) {
    return Status::Error(fmt::format("options: max_drag_step must be a finite number > 0, got {}",
                                     options.max_drag_step));
  }
  if (options.max_drag_solves < 1) {
    return Status::Error(fmt::format("options: max_drag_solves must be >= 1, got {}",
                                     options.max_drag_solves));
  }
  // Before the formulation expands the loops. (The whole assembly is never formulated
  // at once: each part is, so it may have more unknowns than one system holds.)
  if (Status sizes = CheckLoopSizes(assembly, options.formulation); !sizes.ok()) return sizes;
  return AssemblySession(std::move(assembly), options, cancel);
}

Status AssemblySession::SetPlacement(std::vector<Eigen::Matrix4d> poses) {
  if (poses.size() != assembly_.bodies().size()) {
    return Status::Error(fmt::format("placement: {} poses for {} bodies", poses.size(),
                                     assembly_.bodies().size()));
  }
  for (size_t b = 0; b < poses.size(); ++b) {
    if (!poses[b].allFinite()) {
      return Status::Error(fmt::format("placement: body '{}': not finite", assembly_.bodies()[b].name));
    }
  }
  placement_ = std::move(poses);
  return Status::Ok();
}

StatusOr<AssemblySession::Solved> AssemblySession::SolveAt(
    const Assembly& assembly, const std::vector<double>& near_joint_values, MotionModes motion,
    const std::function<void(double)>& progress) const {
  const auto start = std::chrono::steady_clock::now();
  const AssemblyIndex index(assembly);
  // The host's values with the driven ones at their values: what couplings without an
  // offset take theirs from.
  std::vector<double> near = near_joint_values;
  for (size_t i = 0; i < index.driven.size() && i < near.size(); ++i) {
    if (index.driven[i]) near[i] = *index.driven[i];
  }
  const Assembly coupled = WithOffsetsAt(assembly, near);
  Solved out;
  // A coupling whose sides are both driven is an equation of no part: it holds as given,
  // or nothing assembles.
  for (size_t c = 0; c < coupled.couplings().size(); ++c) {
    const Coupling& k = coupled.couplings()[c];
    const size_t ia = static_cast<size_t>(index.first[static_cast<size_t>(coupled.CouplingJointA(static_cast<int>(c)))] + k.variable_a);
    const size_t ib = static_cast<size_t>(index.first[static_cast<size_t>(coupled.CouplingJointB(static_cast<int>(c)))] + k.variable_b);
    if (index.driven[ia] && index.driven[ib] &&
        std::abs(CouplingResidual(coupled, static_cast<int>(c), near, index.first)) > 1e-9 * std::max(1.0, std::abs(near[ib]))) {
      out.dimension = -1;
      return out;
    }
  }
  // Loop parts, and joints on no loop that couplings join (the rest keep the host's values).
  std::vector<AssemblyParts::Part> parts;
  for (AssemblyParts::Part& part : SplitIntoParts(coupled, index.loops).parts) {
    if (part.on_loops || !part.couplings.empty()) parts.push_back(std::move(part));
  }
  constexpr size_t kMaxModes = 4096;
  std::vector<std::pair<PartView, PartModes>> solved;
  int dimension = -1;
  for (size_t p = 0; p < parts.size(); ++p) {
    StatusOr<PartView> view = ViewOfPart(coupled, index.first, parts[p].joints);
    if (!view.ok()) return view.status();
    if (!parts[p].on_loops) {  // coupled values follow by substitution, no search
      std::optional<CoupledValues> q = FollowCouplings(view->sub, view->Restrict(near));
      if (!q) {
        out.dimension = -1;
        return out;
      }
      PartModes follows;
      follows.values.push_back(std::move(q->values));
      follows.certified.push_back(true);
      follows.dimension = 0;
      solved.emplace_back(std::move(view).value(), std::move(follows));
      continue;
    }
    SolverOptions solver = options_.solver;
    const double parts_count = static_cast<double>(parts.size());
    solver.progress = ProgressStage(progress, static_cast<double>(p) / parts_count,
                                    static_cast<double>(p + 1) / parts_count);
    solver.time_limit_s = RemainingTimeLimit(options_.solver.time_limit_s, start);
    StatusOr<PartModes> modes = SolvePartModes(view->sub, view->Restrict(near), motion, options_, solver);
    if (!modes.ok()) return modes.status();
    out.complete = out.complete && modes->report.summary.complete();
    out.report = std::move(modes->report);
    if (modes->values.empty()) {  // this part cannot close: nothing assembles
      out.dimension = -1;
      return out;
    }
    dimension = std::max(dimension, modes->dimension);
    solved.emplace_back(std::move(view).value(), std::move(modes).value());
  }
  out.dimension = std::max(dimension, 0);

  // Every combination of the parts' modes (a rigid assembly of independent parts has the
  // product of their modes), capped so that a host is not flooded.
  std::vector<AssemblyMode>& modes = out.modes;
  std::vector<size_t> pick(solved.size(), 0);
  while (modes.size() < kMaxModes) {
    std::vector<double> all = near;
    bool certified = true;
    for (size_t p = 0; p < solved.size(); ++p) {
      solved[p].first.Scatter(solved[p].second.values[pick[p]], &all);
      certified = certified && solved[p].second.certified[pick[p]];
    }
    // Driven variables at their values; free ones (on no loop) stay where the host has
    // them; the parts just solved at their modes.
    for (size_t i = 0; i < index.driven.size(); ++i) {
      if (index.driven[i]) all[i] = *index.driven[i];
    }
    modes.push_back({all, TreePoses(coupled, index.loops, all, placement_), certified, 0.0});
    size_t p = 0;
    while (p < solved.size() && ++pick[p] == solved[p].second.values.size()) pick[p++] = 0;
    if (p == solved.size()) break;
  }
  return out;
}

void AssemblySession::SetProgress(std::function<void(double)> progress) {
  options_.solver.progress = std::move(progress);
}

StatusOr<AssemblySession::Solved> AssemblySession::SolveByParts() const {
  Problem problem;
  problem.name = "assembly";
  problem.assembly = assembly_;
  problem.assembly_formulation = options_.formulation;
  problem.strategy = options_.strategy;
  problem.placement = placement_;
  problem.motion_set = false;
  StatusOr<SolveReport> report = SolveAssemblyByParts(problem, options_.solver);
  if (!report.ok()) return report.status();
  Solved out;
  out.dimension = report->solutions.dimension;
  out.complete = report->summary.complete();
  if (out.dimension >= 0 && report->assembly && !report->assembly->configurations.empty()) {
    const AssemblyReport& a = *report->assembly;
    const std::vector<double>& nearest = a.configurations.front().joint_values;
    const ConstraintGraph graph(assembly_);
    const LoopSet loops = FindLoops(assembly_, graph);
    std::map<std::string, size_t> index;  // joint variable → its place in joint order
    for (size_t i = 0; i < a.joint_variables.size(); ++i) index[a.joint_variables[i].name] = i;
    out.modes.push_back({nearest, a.configurations.front().poses, report->solutions.solutions.front().certified, 0.0});
    // Each other mode of one part, the others at their nearest.
    constexpr size_t kMaxModes = 4096;
    for (size_t p = 0; p < report->parts.size(); ++p) {
      const PartReport& part = report->parts[p];
      bool others_certified = true;
      for (size_t o = 0; o < report->parts.size(); ++o) {
        if (o != p) others_certified = others_certified && report->parts[o].modes.front().certified;
      }
      for (size_t k = 1; k < part.modes.size() && out.modes.size() < kMaxModes; ++k) {
        std::vector<double> values = nearest;
        for (size_t v = 0; v < part.variables.size(); ++v) values[index.at(part.variables[v])] = part.modes[k].values[v];
        out.modes.push_back({values, TreePoses(assembly_, loops, values, placement_),
                             others_certified && part.modes[k].certified, 0.0});
      }
    }
  }
  out.report = std::move(report).value();
  return out;
}

Status AssemblySession::Solve() {
  const std::vector<double> near = JointValuesFromPlacements(assembly_, placement_);
  StatusOr<Solved> solved = options_.motion_modes == MotionModes::kModesAtPlacement
                                ? SolveByParts()
                                : SolveAt(assembly_, near, options_.motion_modes, options_.solver.progress);
  // A cancel made before this point stops this solve, whether or not a search saw it,
  // and is used up here; one made later stops the next solve.
  if (cancel_.Clear()) return Status::Cancelled("solve: cancelled; the session is as it was");
  if (!solved.ok()) return solved.status();
  modes_ = std::move(solved->modes);
  dimension_ = solved->dimension;
  complete_ = solved->complete;
  report_ = std::move(solved->report);
  if (options_.solver.progress && complete_) options_.solver.progress(1.0);
  for (AssemblyMode& m : modes_) {
    m.distance = PlacementDistance(m.poses, placement_, options_.length_scale);
  }
  std::stable_sort(modes_.begin(), modes_.end(),
                   [](const AssemblyMode& a, const AssemblyMode& b) { return a.distance < b.distance; });
  current_.reset();
  if (!modes_.empty()) current_ = modes_.front();
  return Status::Ok();
}

Status AssemblySession::SelectMode(size_t index) {
  if (index >= modes_.size()) {
    return Status::NotFound(fmt::format("mode {}: there are {} modes", index, modes_.size()));
  }
  current_ = modes_[index];
  return Status::Ok();
}

StatusOr<DragResult> AssemblySession::Drag(std::string_view variable, double value) {
  StatusOr<PendingDrag> pending = DragSteps(variable, value);
  // As in Solve: a cancel made before this point stops the drag and is used up here.
  if (cancel_.Clear()) return Status::Cancelled("drag: cancelled; the assembly has not moved");
  if (!pending.ok()) return pending.status();
  if (pending->solved) {
    report_ = std::move(pending->solved->report);
    complete_ = pending->solved->complete;
    if (pending->moved) dimension_ = pending->solved->dimension;
  }
  if (pending->moved) {
    assembly_ = std::move(pending->assembly);
    current_ = std::move(pending->current);
    modes_ = std::move(pending->modes);
    placement_ = current_->poses;
    for (AssemblyMode& m : modes_) m.distance = PlacementDistance(m.poses, placement_, options_.length_scale);
    std::stable_sort(modes_.begin(), modes_.end(),
                     [](const AssemblyMode& a, const AssemblyMode& b) { return a.distance < b.distance; });
  }
  if (options_.solver.progress) options_.solver.progress(1.0);
  return pending->result;
}

StatusOr<AssemblySession::PendingDrag> AssemblySession::DragSteps(std::string_view variable,
                                                                  double value) const {
  if (!current_) return Status::BadState("drag: no current configuration (solve first)");
  if (!std::isfinite(value)) return Status::Error("drag: the value is not finite");
  int joint = -1, index = -1;
  size_t flat = 0;
  for (size_t j = 0, at = 0; j < assembly_.joints().size() && joint < 0; ++j) {
    const Joint& jt = assembly_.joints()[j];
    for (size_t v = 0; v < JointVariables(jt.type).size(); ++v, ++at) {
      if (JointVariableName(jt, v) == variable) {
        joint = static_cast<int>(j);
        index = static_cast<int>(v);
        flat = at;
      }
    }
  }
  if (joint < 0) return Status::NotFound(fmt::format("drag: no joint variable named '{}'", variable));

  PendingDrag pending;
  DragResult& result = pending.result;
  double at = current_->joint_values[flat];
  const double start = at;
  const JointVariableSpec& spec = JointVariables(assembly_.joints()[joint].type)[index];
  if (spec.kind == VariableKind::kAngle && std::abs(value - at) > 2 * kPi) {
    // The same angle less than a turn away, the same way round. fmod is exact, so a
    // target of 1e300 keeps its angle; only the small differences round.
    const double turn = 2 * kPi;
    double d = std::fmod(std::fmod(value, turn) - std::fmod(at, turn), turn);
    if (value > at && d < 0) d += turn;
    if (value < at && d > 0) d -= turn;
    value = at + d;
  }
  // Whole steps alone must fit in the budget, and each must move the value: a drag is
  // bounded in solves and time.
  const double full_steps = std::ceil(std::abs(value - at) / options_.max_drag_step);
  if (full_steps + 1 > options_.max_drag_solves) {
    return Status::Error(fmt::format(
        "drag: {} from {:g} to {:g} would take more than max_drag_solves = {} steps of {:g}; "
        "drag in shorter moves",
        variable, at, value, options_.max_drag_solves, options_.max_drag_step));
  }
  if (value != at && (at + options_.max_drag_step == at || value - options_.max_drag_step == value)) {
    return Status::Error(fmt::format("drag: {} = {:g}: a step of {:g} is below the precision of "
                                     "the value", variable, at, options_.max_drag_step));
  }
  // Only the parts through the dragged joint move (with the variable driven, it couples
  // nothing, but its couplings do): they are found once for the variable and each step
  // solves them. Couplings without an offset take the one the current configuration
  // shows, which satisfies them (docs/ARCHITECTURE.md, "Couplings").
  const Assembly coupled = WithOffsetsAt(assembly_, current_->joint_values);
  StatusOr<Assembly> target = WithDriven(coupled, joint, index, value);
  if (!target.ok()) return Status::Error("drag: " + target.status().message());
  std::vector<std::optional<double>> offsets;
  for (const Coupling& k : coupled.couplings()) offsets.push_back(k.offset);
  if (!drag_plan_ || drag_plan_->joint != joint || drag_plan_->index != index || drag_plan_->offsets != offsets) {
    auto plan = std::make_shared<DragPlan>(DragPlan{joint, index, offsets, AssemblyIndex(*target), {}, {}});
    for (AssemblyParts::Part& p : SplitIntoParts(*target, plan->whole.loops).parts) {
      if (!std::binary_search(p.joints.begin(), p.joints.end(), joint)) continue;
      const bool on_loops = p.on_loops;
      StatusOr<PartView> view = ViewOfPart(*target, plan->whole.first, std::move(p.joints));
      if (!view.ok()) return Status::Error("drag: " + view.status().message());
      const int sub_joint = static_cast<int>(
          std::lower_bound(view->joints.begin(), view->joints.end(), joint) - view->joints.begin());
      plan->parts.push_back({std::move(view).value(), sub_joint, on_loops});
    }
    for (size_t c = 0; c < target->couplings().size(); ++c) {
      const Coupling& k = target->couplings()[c];
      const int ja = target->CouplingJointA(static_cast<int>(c)), jb = target->CouplingJointB(static_cast<int>(c));
      if (plan->whole.driven[static_cast<size_t>(plan->whole.first[static_cast<size_t>(ja)] + k.variable_a)] &&
          plan->whole.driven[static_cast<size_t>(plan->whole.first[static_cast<size_t>(jb)] + k.variable_b)]) {
        plan->both_driven.push_back(static_cast<int>(c));
      }
    }
    drag_plan_ = std::move(plan);
  }
  const AssemblyIndex& whole = drag_plan_->whole;
  const std::vector<DragPlan::Moving>& moving = drag_plan_->parts;
  // The candidates with the variable at `driven_value`, near `near` (joint values of the
  // whole assembly, without poses): per moving part, its modes as the part's values.
  struct Candidates {
    bool assembles = true;
    std::vector<std::vector<std::vector<double>>> values;  // per moving part
    std::vector<std::vector<bool>> certified;
    bool complete = true;
    int dimension = -1;
    SolveReport report;  // of the last part searched
  };
  auto step_at = [&](double driven_value, const std::vector<double>& near) -> StatusOr<Candidates> {
    Candidates out;
    out.dimension = std::max(dimension_, 0);
    if (!drag_plan_->both_driven.empty()) {
      std::vector<double> q = near;
      for (size_t i = 0; i < whole.driven.size(); ++i) {
        if (whole.driven[i]) q[i] = *whole.driven[i];
      }
      q[flat] = driven_value;
      for (int c : drag_plan_->both_driven) {
        if (std::abs(CouplingResidual(*target, c, q, whole.first)) > 1e-9 * std::max(1.0, std::abs(q[flat]))) {
          out.assembles = false;  // proven: the driven values break the coupling
          return out;
        }
      }
    }
    for (const DragPlan::Moving& m : moving) {
      StatusOr<Assembly> sub = WithDriven(m.view.sub, m.sub_joint, index, driven_value);
      if (!sub.ok()) {  // outside the joint's range: nothing assembles there
        out.assembles = false;
        return out;
      }
      out.values.emplace_back();
      out.certified.emplace_back();
      if (!m.on_loops) {
        std::optional<CoupledValues> q = FollowCouplings(*sub, m.view.Restrict(near));
        if (!q) {
          out.assembles = false;
          return out;
        }
        out.values.back().push_back(std::move(q->values));
        out.certified.back().push_back(true);
        continue;
      }
      SolverOptions solver = options_.solver;
      solver.progress = nullptr;  // a drag reports the share of the distance it has moved
      StatusOr<PartModes> modes =
          SolvePartModes(*sub, m.view.Restrict(near), MotionModes::kProjection, options_, solver);
      if (!modes.ok()) return modes.status();
      out.complete = out.complete && modes->report.summary.complete();
      out.report = std::move(modes->report);
      if (modes->values.empty()) {
        out.assembles = false;
        out.dimension = -1;
        return out;
      }
      out.dimension = std::max(out.dimension, modes->dimension);
      out.values.back() = std::move(modes->values);
      out.certified.back() = std::move(modes->certified);
    }
    return out;
  };
  auto with_poses = [&](AssemblyMode* mode) {
    mode->poses = TreePoses(*target, whole.loops, mode->joint_values, placement_);
  };

  // The requested value first: if nothing assembles there, say so with the proof and
  // leave the assembly where it is.
  std::optional<Candidates> at_target;
  {
    StatusOr<Candidates> solved = step_at(value, current_->joint_values);
    if (!solved.ok()) return solved.status();
    ++result.steps;
    if (!solved->assembles) {
      result.outcome = DragOutcome::kInfeasible;
      result.reached = at;
      result.message =
          solved->complete
              ? fmt::format("no configuration exists with {} = {:g} (proven: the search of the "
                            "whole domain found none); the assembly stays at {:g}",
                            variable, value, at)
              : fmt::format("no configuration was found with {} = {:g} (the search was cut "
                            "short); the assembly stays at {:g}",
                            variable, value, at);
      pending.solved = Solved{{}, -1, solved->complete, std::move(solved->report)};
      return pending;
    }
    at_target = std::move(solved).value();
  }

  const double full_step = options_.max_drag_step;
  const double min_step = full_step / 1024;
  double step = full_step;
  AssemblyMode previous = *current_;
  std::vector<AssemblyMode> last_modes = modes_;
  std::optional<Solved> last_solved;
  bool moved_any = false;
  std::string stop;
  while (value != at) {
    if (result.steps >= options_.max_drag_solves) {
      return Status::Error(fmt::format(
          "drag: {} stopped after max_drag_solves = {} solves at {:g}, short of {:g} (the steps "
          "were halved too often); the assembly was not moved",
          variable, options_.max_drag_solves, at, value));
    }
    const double next = std::abs(value - at) <= step ? value : at + std::copysign(step, value - at);
    // A first step straight to the value has been solved already, from the same place.
    std::optional<Candidates> step_solved;
    if (next == value && at_target && !moved_any) {
      step_solved = std::move(at_target);
    } else {
      StatusOr<Candidates> solved = step_at(next, previous.joint_values);
      if (!solved.ok()) return solved.status();
      ++result.steps;
      step_solved = std::move(solved).value();
    }
    at_target.reset();
    // Accept, in every moving part, the nearest candidate when it is clearly nearer than
    // any other: the configuration that continues the branch. Joint values move at a
    // bounded rate with the driven one away from singular configurations, so a far
    // candidate is another branch.
    const double jump_limit = kMaxJointRate * std::abs(next - at) + 1e-9;
    std::vector<size_t> best(moving.size(), 0);
    bool accepted = step_solved->assembles;
    stop = "nothing assembles just beyond it on this branch";
    for (size_t p = 0; p < moving.size() && accepted; ++p) {
      std::vector<double> d;
      for (const std::vector<double>& part_values : step_solved->values[p]) {
        std::vector<double> q = previous.joint_values;
        moving[p].view.Scatter(part_values, &q);
        d.push_back(JointDistance(whole.kinds, q, previous.joint_values));
      }
      best[p] = static_cast<size_t>(std::min_element(d.begin(), d.end()) - d.begin());
      double second = 1e300;
      for (size_t k = 0; k < d.size(); ++k) {
        if (k != best[p]) second = std::min(second, d[k]);
      }
      if (!(d[best[p]] <= 0.5 * second && d[best[p]] <= jump_limit)) {
        accepted = false;
        stop = "the branch turns back or meets another there";
      }
    }
    if (accepted) {
      // Each part at its nearest; the modes shown beside it are each other mode of one
      // part with the others at their nearest.
      AssemblyMode chosen{previous.joint_values, {}, true, 0.0};
      chosen.joint_values[flat] = next;
      for (size_t p = 0; p < moving.size(); ++p) {
        moving[p].view.Scatter(step_solved->values[p][best[p]], &chosen.joint_values);
        chosen.certified = chosen.certified && step_solved->certified[p][best[p]];
      }
      if (moving.empty()) chosen.certified = false;  // a joint on no loop: nothing was proven
      std::vector<AssemblyMode> step_modes = {chosen};
      for (size_t p = 0; p < moving.size(); ++p) {
        bool others_certified = true;
        for (size_t o = 0; o < moving.size(); ++o) {
          if (o != p) others_certified = others_certified && step_solved->certified[o][best[o]];
        }
        for (size_t k = 0; k < step_solved->values[p].size(); ++k) {
          if (k == best[p]) continue;
          AssemblyMode other = chosen;
          moving[p].view.Scatter(step_solved->values[p][k], &other.joint_values);
          other.certified = others_certified && step_solved->certified[p][k];
          step_modes.push_back(std::move(other));
        }
      }
      previous = std::move(chosen);
      last_modes = std::move(step_modes);
      last_solved = Solved{{}, step_solved->dimension, step_solved->complete, std::move(step_solved->report)};
      moved_any = true;
      at = next;
      step = std::min(full_step, 2 * step);
      if (options_.solver.progress) options_.solver.progress(std::abs(at - start) / std::abs(value - start));
      continue;
    }
    step /= 2;
    if (step < min_step) {
      result.outcome = DragOutcome::kBranchEnds;
      result.message = fmt::format(
          "the branch ends near {} = {:g}: {} ({:g} is reachable only on another branch); "
          "the assembly stays there",
          variable, at, stop, value);
      break;
    }
  }
  result.reached = at;
  if (result.outcome == DragOutcome::kReached) {
    result.message = fmt::format("{} = {:g} reached in {} solves", variable, at, result.steps);
  }
  // Poses only for what the host is shown.
  if (moved_any) {
    with_poses(&previous);
    for (AssemblyMode& m : last_modes) with_poses(&m);
  }
  pending.moved = true;
  // The variable stays driven where the drag left it; couplings keep the offsets they
  // were given (absent ones are read again from the configuration).
  pending.assembly = assembly_;
  if (!pending.assembly.Drive(joint, static_cast<size_t>(index), at).ok()) pending.assembly = assembly_;
  pending.current = std::move(previous);
  pending.modes = std::move(last_modes);
  pending.solved = std::move(last_solved);
  return pending;
}

StatusOr<AssemblyDiagnostics> AssemblySession::Diagnose() const {
  if (!current_) return Status::BadState("diagnose: no current configuration (solve first)");
  try {
    const AssemblyFormulation f(WithOffsetsAt(assembly_, current_->joint_values), options_.formulation);
    std::vector<double> unknowns(static_cast<size_t>(f.system().num_variables()));
    for (size_t i = 0; i < f.joint_variables().size(); ++i) {
      const JointVariableInfo& v = f.joint_variables()[i];
      if (v.role == VariableRole::kUnknown) unknowns[v.unknown] = current_->joint_values[i];
    }
    return constraint::Diagnose(f, unknowns);
  } catch (const std::invalid_argument& e) {
    return Status::Error(e.what());
  }
}

}  // namespace constraint
