#include "constraint/host/assembly_session.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "constraint/formulate/angle_chart.h"
#include "constraint/host/placement.h"
#include "constraint/solve/newton.h"
#include "constraint/solve_mechanism.h"

namespace constraint {
namespace {

constexpr double kPi = std::numbers::pi;
// The fastest any joint may move per unit of the dragged variable between two accepted
// steps; faster means a jump to another branch (or a turning point, where the branch ends).
constexpr double kMaxJointRate = 20.0;

// Max-norm distance in joint space, angles modulo 2π.
double JointDistance(const AssemblyFormulation& f, const std::vector<double>& a,
                     const std::vector<double>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double diff = f.joint_variables()[i].kind == VariableKind::kAngle
                            ? std::remainder(a[i] - b[i], 2 * kPi)
                            : a[i] - b[i];
    d = std::max(d, std::abs(diff));
  }
  return d;
}

// Newton (minimum-norm steps) on the primary equations from the unknowns `start`.
std::optional<std::vector<double>> NewtonFrom(const EquationSystem& system,
                                              std::span<const double> start) {
  Monomial far = 0;
  std::vector<double> x(start.begin(), start.end());
  for (int i = 0; i < system.num_variables(); ++i) {
    if (system.variables()[i].kind != VariableKind::kAngle) continue;
    const double q = WrapAngle(start[i]);
    if (std::abs(q) <= kPi / 2) {
      x[i] = std::tan(q / 2);
    } else {
      far |= Monomial{1} << i;
      x[i] = std::tan(WrapAngle(q - kPi) / 2);
    }
  }
  std::vector<MultiAffinePolynomial> equations;
  for (int e : system.primary_equations()) equations.push_back(system.ChartPolynomial(e, far));
  const NewtonResult newton = NewtonSolve(equations, x, {.max_iterations = 50});
  if (!newton.converged) return std::nullopt;
  return JointValues(system, far, newton.x);
}

// The point of the motion set near the joint values `near`: Newton from them, and from
// the centre of the solution box nearest them (robust where `near` is far from the set
// or at a singular configuration); the converged point nearest `near` wins.
std::optional<AssemblyMode> Project(const AssemblyFormulation& f, const SolutionSet& set,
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
  return AssemblyMode{f.JointValues(*best), f.BodyPoses(*best), false, 0.0};
}

// The assembly with variable `index` of joint `joint` driven at `value`.
StatusOr<Assembly> WithDriven(const Assembly& assembly, int joint, int index, double value) {
  AssemblyBuilder builder;
  for (const Body& b : assembly.bodies()) builder.AddBody(b);
  for (size_t j = 0; j < assembly.joints().size(); ++j) {
    Joint copy = assembly.joints()[j];
    if (static_cast<int>(j) == joint) copy.variables[static_cast<size_t>(index)].value = value;
    builder.AddJoint(std::move(copy));
  }
  return builder.Build();
}

}  // namespace

std::string_view DragOutcomeName(DragOutcome outcome) {
  switch (outcome) {
    case DragOutcome::kReached: return "reached";
    case DragOutcome::kBranchEnds: return "branch ends";
    case DragOutcome::kInfeasible: break;
  }
  return "infeasible";
}

AssemblySession::AssemblySession(Assembly assembly, SessionOptions options)
    : assembly_(std::move(assembly)),
      options_(options),
      placement_(assembly_.bodies().size(), Eigen::Matrix4d::Identity()) {
  if (options_.length_scale <= 0) options_.length_scale = CharacteristicLength(assembly_);
}

StatusOr<AssemblySession> AssemblySession::Create(Assembly assembly, SessionOptions options) {
  std::string why;
  if (!options.solver.IsValid(&why)) return Status::Error("options: " + why);
  if (!(options.max_drag_step > 0)) return Status::Error("options: max_drag_step must be > 0");
  try {
    const AssemblyFormulation f(assembly, options.formulation);
    if (f.loops().independent == 0) {
      return Status::Error("the assembly has no closed loop: every joint is free");
    }
  } catch (const std::invalid_argument& e) {
    return Status::Error(e.what());
  }
  return AssemblySession(std::move(assembly), options);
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

StatusOr<std::vector<AssemblyMode>> AssemblySession::SolveAt(
    const Assembly& assembly, const std::vector<double>& near_joint_values) {
  StatusOr<SolveReport> report = SolveAssembly(assembly, options_.solver, options_.formulation);
  if (!report.ok()) return report.status();
  report_ = std::move(report).value();
  dimension_ = report_.solutions.dimension;
  std::vector<AssemblyMode> modes;
  if (dimension_ == 0) {
    const AssemblyReport& a = *report_.assembly;
    for (size_t s = 0; s < a.configurations.size(); ++s) {
      modes.push_back({a.configurations[s].joint_values, a.configurations[s].poses,
                       report_.solutions.solutions[s].certified, 0.0});
    }
  } else if (dimension_ > 0) {
    const AssemblyFormulation f(assembly, options_.formulation);
    if (std::optional<AssemblyMode> m = Project(f, report_.solutions, near_joint_values)) {
      modes.push_back(*m);
    }
  }
  return modes;
}

Status AssemblySession::Solve() {
  const std::vector<double> near = JointValuesFromPlacements(assembly_, placement_);
  StatusOr<std::vector<AssemblyMode>> modes = SolveAt(assembly_, near);
  if (!modes.ok()) return modes.status();
  modes_ = std::move(modes).value();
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
    return Status::Error(fmt::format("mode {}: there are {} modes", index, modes_.size()));
  }
  current_ = modes_[index];
  return Status::Ok();
}

StatusOr<DragResult> AssemblySession::Drag(std::string_view variable, double value) {
  if (!current_) return Status::Error("drag: no current configuration (solve first)");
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
  if (joint < 0) return Status::Error(fmt::format("drag: no joint variable named '{}'", variable));

  DragResult result;
  double at = current_->joint_values[flat];
  // The requested value first: if nothing assembles there, say so with the proof and
  // leave the assembly where it is.
  StatusOr<Assembly> target = WithDriven(assembly_, joint, index, value);
  if (!target.ok()) return Status::Error("drag: " + target.status().message());
  {
    StatusOr<std::vector<AssemblyMode>> modes = SolveAt(*target, current_->joint_values);
    if (!modes.ok()) return modes.status();
    ++result.steps;
    if (modes->empty()) {
      result.outcome = DragOutcome::kInfeasible;
      result.reached = at;
      result.message =
          report_.summary.complete()
              ? fmt::format("no configuration exists with {} = {:g} (proven: the search of the "
                            "whole domain found none); the assembly stays at {:g}",
                            variable, value, at)
              : fmt::format("no configuration was found with {} = {:g} (the search was cut "
                            "short); the assembly stays at {:g}",
                            variable, value, at);
      return result;
    }
  }

  const double full_step = options_.max_drag_step;
  const double min_step = full_step / 1024;
  double step = full_step;
  AssemblyMode previous = *current_;
  std::vector<AssemblyMode> last_modes = modes_;
  std::optional<Assembly> last_assembly;
  std::string stop;
  while (value != at) {
    const double next = std::abs(value - at) <= step ? value : at + std::copysign(step, value - at);
    StatusOr<Assembly> driven = WithDriven(assembly_, joint, index, next);
    std::vector<AssemblyMode> candidates;
    if (driven.ok()) {
      StatusOr<std::vector<AssemblyMode>> modes = SolveAt(*driven, previous.joint_values);
      if (!modes.ok()) return modes.status();
      ++result.steps;
      candidates = std::move(modes).value();
    }
    // Accept the nearest candidate when it is clearly nearer than any other: the
    // configuration that continues the branch.
    if (!candidates.empty()) {
      const AssemblyFormulation f(*driven, options_.formulation);
      std::vector<double> d;
      for (const AssemblyMode& m : candidates) {
        d.push_back(JointDistance(f, m.joint_values, previous.joint_values));
      }
      const size_t best = static_cast<size_t>(std::min_element(d.begin(), d.end()) - d.begin());
      double second = 1e300;
      for (size_t k = 0; k < d.size(); ++k) {
        if (k != best) second = std::min(second, d[k]);
      }
      // Also near in absolute terms: joint values move at a bounded rate with the driven
      // one away from singular configurations, so a far candidate is another branch.
      const double jump_limit = kMaxJointRate * std::abs(next - at) + 1e-9;
      if (d[best] <= 0.5 * second && d[best] <= jump_limit) {
        previous = candidates[best];
        last_modes = std::move(candidates);
        last_assembly = std::move(driven).value();
        at = next;
        step = std::min(full_step, 2 * step);
        continue;
      }
      stop = "the branch turns back or meets another there";
    } else {
      stop = driven.ok() ? "nothing assembles just beyond it on this branch"
                         : "the joint's range ends there";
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
  if (last_assembly) {
    assembly_ = std::move(*last_assembly);  // the variable stays driven where the drag left it
  } else if (StatusOr<Assembly> kept = WithDriven(assembly_, joint, index, at); kept.ok()) {
    assembly_ = std::move(kept).value();
  }
  result.reached = at;
  if (result.outcome == DragOutcome::kReached) {
    result.message = fmt::format("{} = {:g} reached in {} solves", variable, at, result.steps);
  }
  current_ = previous;
  modes_ = std::move(last_modes);
  placement_ = previous.poses;
  for (AssemblyMode& m : modes_) m.distance = PlacementDistance(m.poses, placement_, options_.length_scale);
  std::stable_sort(modes_.begin(), modes_.end(),
                   [](const AssemblyMode& a, const AssemblyMode& b) { return a.distance < b.distance; });
  return result;
}

StatusOr<AssemblyDiagnostics> AssemblySession::Diagnose() const {
  if (!current_) return Status::Error("diagnose: no current configuration (solve first)");
  try {
    const AssemblyFormulation f(assembly_, options_.formulation);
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
