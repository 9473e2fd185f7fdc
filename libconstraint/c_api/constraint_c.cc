// The C interface over AssemblySession: every entry point catches everything, so no
// exception crosses into the host, and records its message on the handle.
#include "constraint_c.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <map>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "c_api_guard.h"
#include "constraint/host/assembly_session.h"
#include "constraint/model/compound_joint.h"
#include "constraint/io/mechanism_file.h"

struct constraint_assembly {
  std::vector<constraint::Body> bodies;
  std::vector<constraint::Joint> joints;
  std::vector<constraint::Coupling> couplings;
  std::vector<constraint::CompoundJoint> compound_joints;  // expanded at each build
  std::map<std::string, Eigen::Matrix4d> placement;
  std::map<std::string, Eigen::Matrix4d> virtual_placement;  // the chains' bodies, at the last build
  constraint::SessionOptions options;
  std::optional<constraint::AssemblySession> session;  // built at solve; reset by edits
  std::string error;
  std::string message;
  // Every session's cancel token, and the one member constraint_cancel touches, from any
  // thread: set once, never assigned.
  const constraint::CancelToken cancel;
};

namespace {

using constraint::AssemblySession;
using constraint::JointVariables;

// Runs `body` (which returns a status), turning errors and exceptions into a status and
// a message on the handle.
template <typename F>
constraint_status Guard(const constraint_assembly* a, F&& body) {
  if (a == nullptr) return CONSTRAINT_INVALID_ARGUMENT;
  auto* handle = const_cast<constraint_assembly*>(a);  // the message is not state
  handle->error.clear();
  return constraint::c_api::CatchAll(&handle->error, [&] { return body(*handle); });
}

constraint_status Fail(constraint_assembly& a, constraint_status status, std::string message) {
  a.error = std::move(message);
  return status;
}

// The C status of a library Status, by its code alone (never by its message).
constraint_status ToC(const constraint::Status& status) {
  switch (status.code()) {
    case constraint::StatusCode::kOk: return CONSTRAINT_OK;
    case constraint::StatusCode::kInvalidArgument: return CONSTRAINT_INVALID_ARGUMENT;
    case constraint::StatusCode::kNotFound: return CONSTRAINT_NOT_FOUND;
    case constraint::StatusCode::kFailedPrecondition: return CONSTRAINT_BAD_STATE;
    case constraint::StatusCode::kCancelled: return CONSTRAINT_CANCELLED;
    case constraint::StatusCode::kInternal: break;
  }
  return CONSTRAINT_INTERNAL;
}

constraint_status Fail(constraint_assembly& a, const constraint::Status& status) {
  return Fail(a, ToC(status), status.message());
}

// A solve or drag that ends before its session runs: a cancel made before now is used
// up here, as the session's own solve would (so that it cannot stop a later one).
constraint_status FailBeforeSolve(constraint_assembly& a, constraint_status status, std::string message) {
  if (a.cancel.Clear()) return Fail(a, CONSTRAINT_CANCELLED, "cancelled");
  return Fail(a, status, std::move(message));
}

bool Named(const char* s) { return s != nullptr && s[0] != '\0'; }

constraint::Frame ToFrame(const constraint_frame* f) {
  constraint::Frame frame;
  if (f == nullptr) return frame;
  frame.origin = {f->origin[0], f->origin[1], f->origin[2]};
  frame.z = {f->z[0], f->z[1], f->z[2]};
  frame.x = {f->x[0], f->x[1], f->x[2]};
  return frame;
}

// The joint and variable index of "<joint>.<variable>".
struct VariableRef {
  constraint::Joint* joint = nullptr;
  size_t index = 0;
};

std::optional<VariableRef> FindVariable(constraint_assembly& a, const std::string& name) {
  for (constraint::Joint& j : a.joints) {
    const auto specs = JointVariables(j.type);
    for (size_t v = 0; v < specs.size(); ++v) {
      if (constraint::JointVariableName(j, v) == name) {
        j.variables.resize(specs.size());
        return VariableRef{&j, v};
      }
    }
  }
  return std::nullopt;
}

const constraint::AssemblyMode* ModeOf(const constraint_assembly& a, int mode) {
  if (!a.session) return nullptr;
  if (mode == -1) return a.session->current() ? &*a.session->current() : nullptr;
  if (mode < 0 || static_cast<size_t>(mode) >= a.session->modes().size()) return nullptr;
  return &a.session->modes()[static_cast<size_t>(mode)];
}

// The host's poses in the session's body order (identity where none was given).
std::vector<Eigen::Matrix4d> SessionPlacement(const constraint_assembly& a) {
  std::vector<Eigen::Matrix4d> poses;
  for (const constraint::Body& b : a.session->assembly().bodies()) {
    if (auto it = a.placement.find(b.name); it != a.placement.end()) {
      poses.push_back(it->second);
    } else if (auto v = a.virtual_placement.find(b.name); v != a.virtual_placement.end()) {
      poses.push_back(v->second);
    } else {
      poses.push_back(Eigen::Matrix4d::Identity());
    }
  }
  return poses;
}

constraint_status NoMode(constraint_assembly& a, int mode) {
  if (!a.session) return Fail(a, CONSTRAINT_BAD_STATE, "no solve yet: call constraint_solve first");
  return Fail(a, CONSTRAINT_NOT_FOUND,
              fmt::format("mode {}: there are {} modes{}", mode, a.session->modes().size(),
                          mode == -1 ? " and no current configuration" : ""));
}

}  // namespace

extern "C" {

constraint_assembly* constraint_assembly_create(void) {
  try {
    return new constraint_assembly();
  } catch (...) {
    return nullptr;
  }
}

void constraint_assembly_destroy(constraint_assembly* assembly) { delete assembly; }

const char* constraint_version(void) { return CONSTRAINT_VERSION_STRING; }

const char* constraint_last_error(const constraint_assembly* assembly) {
  return assembly == nullptr ? "null handle" : assembly->error.c_str();
}

const char* constraint_last_message(const constraint_assembly* assembly) {
  return assembly == nullptr ? "" : assembly->message.c_str();
}

constraint_status constraint_load_file(constraint_assembly* assembly, const char* path) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!Named(path)) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, "load_file: no path");
    constraint::StatusOr<constraint::Problem> file = constraint::ReadMechanismFile(path);
    if (!file.ok()) return Fail(a, file.status());
    if (!file->is_assembly()) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  std::string(path) + ": a DH chain, not an assembly of bodies and joints");
    }
    a.bodies = file->assembly->bodies();
    a.joints = file->assembly->joints();
    a.couplings = file->assembly->couplings();
    a.compound_joints.clear();
    a.placement.clear();
    constraint::SolverOptions solver = file->solver;  // the file's settings, the handle's callback
    solver.progress = a.options.solver.progress;
    a.options.solver = std::move(solver);
    a.options.formulation = file->assembly_formulation;
    a.options.strategy = file->strategy;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_add_body(constraint_assembly* assembly, const char* name, int fixed) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!Named(name)) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, "add_body: empty name");
    a.bodies.push_back({name, fixed != 0});
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_add_joint(constraint_assembly* assembly, const char* name,
                                       const char* type, const char* body_a,
                                       const constraint_frame* frame_a, const char* body_b,
                                       const constraint_frame* frame_b) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!Named(name)) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, "add_joint: empty name");
    const std::string where = fmt::format("joint '{}'", name);
    if (type == nullptr) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, where + ": type: missing");
    const std::optional<constraint::JointType> t = constraint::ParseJointType(type);
    if (!t) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("{}: type: unknown joint type '{}'", where, type));
    }
    if (!Named(body_a) || !Named(body_b)) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, where + ": body_a/body_b: missing");
    }
    constraint::Joint joint;
    joint.name = name;
    joint.type = *t;
    joint.body_a = body_a;
    joint.body_b = body_b;
    joint.frame_a = ToFrame(frame_a);
    joint.frame_b = ToFrame(frame_b);
    a.joints.push_back(std::move(joint));
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_add_compound_joint(constraint_assembly* assembly, const char* name,
                                                const char* type, const char* body_a,
                                                const constraint_frame* frame_a, const char* body_b,
                                                const constraint_frame* frame_b, double parameter) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!Named(name)) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, "add_compound_joint: empty name");
    const std::string where = fmt::format("compound joint '{}'", name);
    if (type == nullptr) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, where + ": type: missing");
    const std::optional<constraint::CompoundJointType> t = constraint::ParseCompoundJointType(type);
    if (!t) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("{}: type: unknown type '{}' (one of {})", where, type,
                              fmt::join(constraint::CompoundJointTypeNames(), ", ")));
    }
    if (!Named(body_a) || !Named(body_b)) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, where + ": body_a/body_b: missing");
    }
    constraint::CompoundJoint joint;
    joint.name = name;
    joint.type = *t;
    joint.body_a = body_a;
    joint.body_b = body_b;
    joint.frame_a = ToFrame(frame_a);
    joint.frame_b = ToFrame(frame_b);
    switch (constraint::CompoundJointParameter(*t)) {
      case constraint::CompoundParameter::kNone: break;
      case constraint::CompoundParameter::kDistance: joint.distance = parameter; break;
      case constraint::CompoundParameter::kOffset: joint.offset = parameter; break;
      case constraint::CompoundParameter::kAngle: joint.angle = parameter; break;
    }
    // The numbers' own checks, now rather than at the solve (the poses only choose branches).
    if (constraint::StatusOr<constraint::CompoundExpansion> check =
            constraint::ExpandCompoundJoint(joint, Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Identity());
        !check.ok()) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, check.status().message());
    }
    a.compound_joints.push_back(std::move(joint));
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_add_coupling(constraint_assembly* assembly, const char* name,
                                          const char* kind, const char* joint_a, int variable_a,
                                          const char* joint_b, int variable_b, double ratio,
                                          const double* offset) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!Named(name)) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, "add_coupling: empty name");
    const std::string where = fmt::format("coupling '{}'", name);
    const std::optional<constraint::CouplingKind> k =
        kind == nullptr ? std::nullopt : constraint::ParseCouplingKind(kind);
    if (!k) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("{}: kind: expected \"gear\", \"belt\", \"rack_pinion\" or \"screw\", got "
                              "\"{}\"",
                              where, kind == nullptr ? "" : kind));
    }
    if (!Named(joint_a)) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, where + ": joint_a: missing");
    if (!Named(joint_b)) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, where + ": joint_b: missing");
    if (offset != nullptr && !std::isfinite(*offset)) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, fmt::format("{}: offset: expected a finite number, got {}", where, *offset));
    }
    // The joints, variables and ratio are checked with the assembly at the solve, as a
    // joint's bodies are (AssemblyBuilder::Build: "coupling 'g': joint_b: no joint named 'x'").
    constraint::Coupling coupling;
    coupling.name = name;
    coupling.kind = *k;
    coupling.joint_a = joint_a;
    coupling.variable_a = variable_a;
    coupling.joint_b = joint_b;
    coupling.variable_b = variable_b;
    coupling.ratio = ratio;
    if (offset != nullptr) coupling.offset = *offset;
    a.couplings.push_back(std::move(coupling));
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_range(constraint_assembly* assembly, const char* variable,
                                       double lo, double hi) {
  return Guard(assembly, [&](constraint_assembly& a) {
    const std::string name = variable == nullptr ? "" : variable;
    std::optional<VariableRef> ref = FindVariable(a, name);
    if (!ref) return Fail(a, CONSTRAINT_NOT_FOUND, fmt::format("no joint variable named '{}'", name));
    if (!(lo <= hi) || !std::isfinite(hi - lo)) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("{}: range: expected finite lo <= hi with a finite width hi - lo, "
                              "got [{}, {}]",
                              name, lo, hi));
    }
    ref->joint->variables[ref->index].range = constraint::Range{lo, hi};
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_value(constraint_assembly* assembly, const char* variable,
                                       double value) {
  return Guard(assembly, [&](constraint_assembly& a) {
    const std::string name = variable == nullptr ? "" : variable;
    std::optional<VariableRef> ref = FindVariable(a, name);
    if (!ref) return Fail(a, CONSTRAINT_NOT_FOUND, fmt::format("no joint variable named '{}'", name));
    if (!std::isfinite(value)) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, name + ": value: not a finite number");
    }
    ref->joint->variables[ref->index].value = value;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_sigma(constraint_assembly* assembly, double sigma) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!(sigma > 0) || !std::isfinite(sigma)) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, fmt::format("sigma: must be > 0, got {}", sigma));
    }
    a.options.solver.sigma = sigma;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_rho(constraint_assembly* assembly, double rho) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!(rho > 0 && rho < 1)) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, fmt::format("rho: must be in (0, 1), got {}", rho));
    }
    a.options.solver.rho = rho;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_threads(constraint_assembly* assembly, int threads) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (threads < 1 || threads > constraint::SolverOptions::kMaxThreads) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("threads: must be in [1, {}], got {}",
                              constraint::SolverOptions::kMaxThreads, threads));
    }
    a.options.solver.threads = threads;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_strategy(constraint_assembly* assembly, const char* strategy) {
  return Guard(assembly, [&](constraint_assembly& a) {
    const std::string s = strategy == nullptr ? "" : strategy;
    if (s != "auto" && s != "plain") {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("strategy: expected \"auto\" or \"plain\", got \"{}\"", s));
    }
    a.options.strategy = s;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_max_boxes(constraint_assembly* assembly, int64_t max_boxes) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (max_boxes < 0) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("max_boxes: must be >= 0 (0: no limit), got {}", max_boxes));
    }
    a.options.solver.max_boxes = max_boxes;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_max_memory(constraint_assembly* assembly, int64_t bytes) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (bytes < 0) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("max_memory: must be >= 0 bytes (0: no limit), got {}", bytes));
    }
    a.options.solver.max_memory_bytes = bytes;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_time_limit(constraint_assembly* assembly, double seconds) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!(seconds >= 0) || !std::isfinite(seconds)) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("time_limit: must be a finite number of seconds >= 0 (0: no limit), "
                              "got {}",
                              seconds));
    }
    a.options.solver.time_limit_s = seconds;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_motion_modes(constraint_assembly* assembly, int modes) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (modes != CONSTRAINT_MOTION_PROJECTION && modes != CONSTRAINT_MOTION_WHOLE_SET &&
        modes != CONSTRAINT_MOTION_AT_PLACEMENT) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT,
                  fmt::format("motion_modes: expected CONSTRAINT_MOTION_PROJECTION (0), "
                              "CONSTRAINT_MOTION_WHOLE_SET (1) or CONSTRAINT_MOTION_AT_PLACEMENT "
                              "(2), got {}",
                              modes));
    }
    a.options.motion_modes = modes == CONSTRAINT_MOTION_WHOLE_SET   ? constraint::MotionModes::kWholeSet
                             : modes == CONSTRAINT_MOTION_PROJECTION ? constraint::MotionModes::kProjection
                                                                     : constraint::MotionModes::kModesAtPlacement;
    a.session.reset();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_set_progress_callback(constraint_assembly* assembly,
                                                   constraint_progress_callback callback,
                                                   void* user) {
  return Guard(assembly, [&](constraint_assembly& a) {
    std::function<void(double)> progress;
    if (callback != nullptr) progress = [callback, user](double share) { callback(share, user); };
    a.options.solver.progress = progress;
    if (a.session) a.session->SetProgress(std::move(progress));
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_cancel(constraint_assembly* assembly) {
  // Not through Guard: it would clear the error message another thread may be writing.
  if (assembly == nullptr) return CONSTRAINT_INVALID_ARGUMENT;
  assembly->cancel.Cancel();
  return CONSTRAINT_OK;
}

constraint_status constraint_set_placement(constraint_assembly* assembly, const char* body,
                                           const double pose[16]) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!Named(body) || pose == nullptr) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, "set_placement: missing body or pose");
    }
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m(r, c) = pose[4 * r + c];
    }
    if (!m.allFinite()) {
      return Fail(a, CONSTRAINT_INVALID_ARGUMENT, fmt::format("body '{}': pose: not finite", body));
    }
    // Refused now: kept, it would make every later solve fail.
    const bool known = std::any_of(a.bodies.begin(), a.bodies.end(),
                                   [&](const constraint::Body& b) { return b.name == body; });
    if (!known) {
      return Fail(a, CONSTRAINT_NOT_FOUND, fmt::format("set_placement: no body named '{}'", body));
    }
    a.placement[body] = m;
    if (a.session) {
      // Keep the session (its drag state); only the next solve's ordering changes.
      const constraint::Status set = a.session->SetPlacement(SessionPlacement(a));
      if (!set.ok()) return Fail(a, set);
    }
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_solve(constraint_assembly* assembly, int* mode_count) {
  return Guard(assembly, [&](constraint_assembly& a) {
    const bool fresh = !a.session;  // built by this call: dropped again if the solve fails
    if (fresh) {
      constraint::AssemblyBuilder builder;
      for (const constraint::Body& b : a.bodies) builder.AddBody(b);
      for (const constraint::Joint& j : a.joints) builder.AddJoint(j);
      for (const constraint::Coupling& c : a.couplings) builder.AddCoupling(c);
      // The compound joints' chains, on the branch the placement shows (README, "Assembly
      // form"); their virtual bodies start where the chain puts them.
      a.virtual_placement.clear();
      auto shown = [&](const std::string& body) {
        auto it = a.placement.find(body);
        return it == a.placement.end() ? Eigen::Matrix4d::Identity() : it->second;
      };
      // Their sliding variables range over ±10× the assembly's size, as a .asmt file's
      // without limits: the largest frame origin or placed position (1 for none).
      double size = 0.0;
      for (const constraint::Joint& j : a.joints) size = std::max({size, j.frame_a.origin.norm(), j.frame_b.origin.norm()});
      for (const constraint::CompoundJoint& c : a.compound_joints) {
        size = std::max({size, c.frame_a.origin.norm(), c.frame_b.origin.norm()});
      }
      for (const auto& [body, pose] : a.placement) size = std::max(size, pose.topRightCorner<3, 1>().norm());
      if (!(size > 0) || !std::isfinite(size)) size = 1.0;
      for (constraint::CompoundJoint c : a.compound_joints) {
        if (!c.length_range) c.length_range = constraint::Range{-10 * size, 10 * size};
        constraint::StatusOr<constraint::CompoundExpansion> chain =
            constraint::ExpandCompoundJoint(c, shown(c.body_a), shown(c.body_b));
        if (!chain.ok()) return FailBeforeSolve(a, ToC(chain.status()), chain.status().message());
        for (size_t k = 0; k < chain->bodies.size(); ++k) {
          builder.AddBody(chain->bodies[k]);
          a.virtual_placement[chain->bodies[k].name] = chain->poses[k];
        }
        for (const constraint::Joint& j : chain->joints) builder.AddJoint(j);
        for (const constraint::Coupling& k : chain->couplings) builder.AddCoupling(k);
      }
      constraint::StatusOr<constraint::Assembly> built = builder.Build();
      if (!built.ok()) return FailBeforeSolve(a, ToC(built.status()), built.status().message());
      for (const auto& [name, pose] : a.placement) {
        if (!built->FindBody(name)) {
          return FailBeforeSolve(a, CONSTRAINT_NOT_FOUND, fmt::format("placement: no body named '{}'", name));
        }
      }
      constraint::StatusOr<AssemblySession> session =
          AssemblySession::Create(std::move(built).value(), a.options, a.cancel);
      if (!session.ok()) return FailBeforeSolve(a, ToC(session.status()), session.status().message());
      a.session.emplace(std::move(session).value());
      const constraint::Status set = a.session->SetPlacement(SessionPlacement(a));
      if (!set.ok()) {
        a.session.reset();
        return FailBeforeSolve(a, ToC(set), set.message());
      }
    }
    const constraint::Status solved = a.session->Solve();
    if (!solved.ok()) {
      if (fresh) a.session.reset();  // as before the call: no solve yet
      return Fail(a, solved);
    }
    const size_t modes = a.session->modes().size();
    if (mode_count != nullptr) *mode_count = static_cast<int>(modes);
    const int dim = a.session->dimension();
    const bool complete = a.session->complete();
    a.message = dim < 0 ? (complete ? std::string("no configuration exists (proven: the search was complete)")
                                    : std::string("no configuration found"))
              : dim == 0 ? fmt::format("{} assembly mode{}", modes, modes == 1 ? "" : "s")
                         : fmt::format("the assembly moves ({} degree{} of freedom)", dim,
                                       dim == 1 ? "" : "s");
    if (!complete) {
      const constraint::SolverSummary& summary = a.session->last_report().summary;
      a.message += " (the search was cut short" +
                   (summary.complete() || summary.message.empty() ? "" : ": " + summary.message) +
                   "; modes may be missing)";
    }
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_get_dimension(const constraint_assembly* assembly, int* dimension) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!a.session) return Fail(a, CONSTRAINT_BAD_STATE, "no solve yet: call constraint_solve first");
    if (dimension != nullptr) *dimension = a.session->dimension();
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_get_part_count(const constraint_assembly* assembly, int* count) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!a.session) return Fail(a, CONSTRAINT_BAD_STATE, "no solve yet: call constraint_solve first");
    if (count != nullptr) *count = static_cast<int>(a.session->parts().size());
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_get_part(const constraint_assembly* assembly, int part, int* dimension,
                                      int* mode_count, int* joint_count) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!a.session) return Fail(a, CONSTRAINT_BAD_STATE, "no solve yet: call constraint_solve first");
    const std::vector<constraint::PartReport>& parts = a.session->parts();
    if (part < 0 || static_cast<size_t>(part) >= parts.size()) {
      return Fail(a, CONSTRAINT_NOT_FOUND, fmt::format("part {}: there are {} parts", part, parts.size()));
    }
    const constraint::PartReport& p = parts[static_cast<size_t>(part)];
    if (dimension != nullptr) *dimension = p.dimension;
    if (mode_count != nullptr) *mode_count = static_cast<int>(p.modes.size());
    if (joint_count != nullptr) *joint_count = static_cast<int>(p.joints.size());
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_select_mode(constraint_assembly* assembly, int mode) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (mode < 0 || ModeOf(a, mode) == nullptr) return NoMode(a, mode);
    const constraint::Status s = a.session->SelectMode(static_cast<size_t>(mode));
    if (!s.ok()) return Fail(a, s);
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_get_pose(const constraint_assembly* assembly, int mode,
                                      const char* body, double pose[16]) {
  return Guard(assembly, [&](constraint_assembly& a) {
    const constraint::AssemblyMode* m = ModeOf(a, mode);
    if (m == nullptr) return NoMode(a, mode);
    const std::optional<int> b = a.session->assembly().FindBody(body == nullptr ? "" : body);
    if (!b) {
      return Fail(a, CONSTRAINT_NOT_FOUND,
                  fmt::format("no body named '{}'", body == nullptr ? "" : body));
    }
    if (pose == nullptr) return Fail(a, CONSTRAINT_INVALID_ARGUMENT, "get_pose: no output array");
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) pose[4 * r + c] = m->poses[static_cast<size_t>(*b)](r, c);
    }
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_get_joint_value(const constraint_assembly* assembly, int mode,
                                             const char* variable, double* value) {
  return Guard(assembly, [&](constraint_assembly& a) {
    const constraint::AssemblyMode* m = ModeOf(a, mode);
    if (m == nullptr) return NoMode(a, mode);
    const std::string name = variable == nullptr ? "" : variable;
    size_t at = 0;
    for (const constraint::Joint& j : a.session->assembly().joints()) {
      for (size_t v = 0; v < JointVariables(j.type).size(); ++v, ++at) {
        if (constraint::JointVariableName(j, v) == name) {
          if (value != nullptr) *value = m->joint_values[at];
          return CONSTRAINT_OK;
        }
      }
    }
    return Fail(a, CONSTRAINT_NOT_FOUND, fmt::format("no joint variable named '{}'", name));
  });
}

constraint_status constraint_get_certified(const constraint_assembly* assembly, int mode,
                                           int* certified) {
  return Guard(assembly, [&](constraint_assembly& a) {
    const constraint::AssemblyMode* m = ModeOf(a, mode);
    if (m == nullptr) return NoMode(a, mode);
    if (certified != nullptr) *certified = m->certified ? 1 : 0;
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_drag(constraint_assembly* assembly, const char* variable,
                                  double value, constraint_drag_outcome* outcome,
                                  double* reached) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!a.session) {
      return FailBeforeSolve(a, CONSTRAINT_BAD_STATE, "no solve yet: call constraint_solve first");
    }
    const std::string name = variable == nullptr ? "" : variable;
    constraint::StatusOr<constraint::DragResult> r = a.session->Drag(name, value);
    if (!r.ok()) return Fail(a, r.status());
    if (outcome != nullptr) {
      *outcome = r->outcome == constraint::DragOutcome::kReached      ? CONSTRAINT_DRAG_REACHED
                 : r->outcome == constraint::DragOutcome::kBranchEnds ? CONSTRAINT_DRAG_BRANCH_ENDS
                                                                       : CONSTRAINT_DRAG_INFEASIBLE;
    }
    if (reached != nullptr) *reached = r->reached;
    a.message = r->message;
    // Keep the joint lists in step with the session: the variable is now driven there.
    if (std::optional<VariableRef> ref = FindVariable(a, name)) {
      ref->joint->variables[ref->index].value = r->reached;
    }
    return CONSTRAINT_OK;
  });
}

constraint_status constraint_diagnose(constraint_assembly* assembly, int* degrees_of_freedom,
                                      int* redundant_joints) {
  return Guard(assembly, [&](constraint_assembly& a) {
    if (!a.session) return Fail(a, CONSTRAINT_BAD_STATE, "no solve yet: call constraint_solve first");
    constraint::StatusOr<constraint::AssemblyDiagnostics> d = a.session->Diagnose();
    if (!d.ok()) return Fail(a, d.status());
    if (degrees_of_freedom != nullptr) *degrees_of_freedom = d->degrees_of_freedom;
    if (redundant_joints != nullptr) *redundant_joints = static_cast<int>(d->redundant_joints.size());
    a.message = d->summary;
    return CONSTRAINT_OK;
  });
}

}  // extern "C"
