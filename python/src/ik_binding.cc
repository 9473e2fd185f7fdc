// constraint.IkSolver: constraint::IkSolver over numpy targets; a batch reads the
// caller's (N, 4, 4) array in place and solves it with the GIL released.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include <pybind11/stl.h>

#include "constraint/io/mechanism_file.h"
#include "constraint/pipeline/ik_solver.h"
#include "convert.h"

namespace constraint::python {
namespace {

using TargetArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using RowMajor4 = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>;

std::optional<Range> RangeOf(const py::dict& link, const char* key, const std::string& where) {
  if (!link.contains(key) || link[key].is_none()) return std::nullopt;
  const py::object item = link[key];
  if (!py::isinstance<py::sequence>(item) || py::len(item) != 2) {
    throw py::value_error(where + "." + key + ": expected (lo, hi)");
  }
  const py::sequence pair = item;
  return Range{ToDouble(pair[0], where + "." + key), ToDouble(pair[1], where + "." + key)};
}

// A DH chain from [{joint: "R"|"P"|"C", theta, d, alpha, a, theta_range, d_range}, ...].
DhChain ChainOf(const py::sequence& links) {
  DhChain chain;
  for (size_t i = 0; i < py::len(links); ++i) {
    const std::string where = "links[" + std::to_string(i) + "]";
    if (!py::isinstance<py::dict>(links[i])) throw py::value_error(where + ": expected a dict");
    const py::dict link = links[i];
    for (const auto& [key, value] : link) {
      const std::string k = py::str(key);
      if (k != "joint" && k != "theta" && k != "d" && k != "alpha" && k != "a" && k != "theta_range" &&
          k != "d_range") {
        throw py::value_error(where + ": unknown field '" + k +
                              "' (the fields are joint, theta, d, alpha, a, theta_range, d_range)");
      }
    }
    DhLink l;
    const std::string joint = link.contains("joint") ? std::string(py::str(link["joint"])) : "R";
    if (joint == "R") {
      l.joint = DhJoint::kRevolute;
    } else if (joint == "P") {
      l.joint = DhJoint::kPrismatic;
    } else if (joint == "C") {
      l.joint = DhJoint::kCylindrical;
    } else {
      throw py::value_error(where + ".joint: expected 'R', 'P' or 'C', got '" + joint + "'");
    }
    auto number = [&](const char* key) { return link.contains(key) ? ToDouble(link[key], where + "." + key) : 0.0; };
    l.theta = number("theta");
    l.d = number("d");
    l.alpha = number("alpha");
    l.a = number("a");
    l.theta_range = RangeOf(link, "theta_range", where);
    l.d_range = RangeOf(link, "d_range", where);
    chain.links.push_back(l);
  }
  return chain;
}

IkSolver MakeSolver(py::handle arm, int plan_samples, std::optional<double> sigma) {
  std::string source = "links";
  DhChain chain;
  IkOptions options;
  if (IsPath(arm)) {
    source = ToPath(arm);
    StatusOr<Problem> problem = ReadMechanismFile(source);
    if (!problem.ok()) Raise(problem.status());
    if (problem->is_assembly() || problem->chain.links.empty()) {
      throw py::value_error(source + ": IkSolver needs an arm given as a dh_chain");
    }
    chain = problem->chain;
    options.solver = problem->solver;  // the file's sigma, rho and limits; its target is ignored
    options.formulation = problem->formulation;
  } else if (py::isinstance<py::sequence>(arm)) {
    chain = ChainOf(py::reinterpret_borrow<py::sequence>(arm));
  } else {
    throw py::type_error("IkSolver: expected a mechanism file's path or a list of DH links (dicts)");
  }
  if (plan_samples < 0) throw py::value_error("plan_samples: expected a whole number >= 0, got " + std::to_string(plan_samples));
  options.plan_samples = plan_samples;
  if (sigma) {
    if (!(std::isfinite(*sigma) && *sigma > 0)) throw py::value_error("sigma: expected a finite number > 0");
    options.solver.sigma = *sigma;
  }
  StatusOr<IkSolver> solver = [&] {
    py::gil_scoped_release release;  // the plan's sample searches
    return IkSolver::Create(std::move(chain), options);
  }();
  if (!solver.ok()) Raise(Status::Error(solver.status().code(), source + ": " + solver.status().message()));
  return std::move(solver).value();
}

py::dict ResultDict(const IkResult& result) {
  py::list solutions;
  for (const IkSolution& s : result.solutions) {
    py::array_t<double> joints(static_cast<py::ssize_t>(s.joints.size()));
    std::copy(s.joints.begin(), s.joints.end(), joints.mutable_data());
    py::dict item;
    item["joints"] = std::move(joints);
    item["certified"] = s.certified;
    item["residual"] = s.residual;
    solutions.append(std::move(item));
  }
  py::dict out;
  out["solutions"] = std::move(solutions);
  out["reachable"] = result.reachable();
  out["unreachable"] = result.unreachable;
  out["complete"] = result.complete;
  out["unresolved_clusters"] = result.unresolved_clusters;
  out["self_motion_components"] = result.self_motion_components;
  out["boxes"] = result.boxes;
  out["time_s"] = result.time_s;
  return out;
}

// The solve of one target; an exception of the library becomes an internal error.
StatusOr<IkResult> SolveOne(const IkSolver& solver, const Eigen::Matrix4d& target) {
  try {
    return solver.Solve(target);
  } catch (const std::exception& e) {
    return Status::Internal(e.what());
  }
}

py::dict Solve(const IkSolver& solver, py::handle target) {
  const Eigen::Matrix4d t = ToMatrix4(target, "T");
  StatusOr<IkResult> result = [&] {
    py::gil_scoped_release release;
    return SolveOne(solver, t);
  }();
  if (!result.ok()) Raise(Status::Error(result.status().code(), "T: " + result.status().message()));
  return ResultDict(*result);
}

// As IkSolver::SolveBatch (each target on one thread, the targets spread over threads),
// but over the caller's row-major buffer: each target is mapped where it lies.
py::list SolveBatch(const IkSolver& solver, const TargetArray& targets, int threads) {
  if (targets.ndim() != 3 || targets.shape(1) != 4 || targets.shape(2) != 4) {
    std::string shape;
    for (py::ssize_t i = 0; i < targets.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(targets.shape(i));
    throw py::value_error("Ts: expected an (N, 4, 4) array, got shape (" + shape + ")");
  }
  if (threads < 1 || threads > SolverOptions::kMaxThreads) {
    throw py::value_error("threads: expected a whole number in [1, " + std::to_string(SolverOptions::kMaxThreads) +
                          "], got " + std::to_string(threads));
  }
  const size_t n = static_cast<size_t>(targets.shape(0));
  const double* data = targets.data();
  std::vector<StatusOr<IkResult>> results(n, Status::Error("not solved"));
  {
    py::gil_scoped_release release;
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t i = next++; i < n; i = next++) results[i] = SolveOne(solver, RowMajor4(data + 16 * i));
    };
    std::vector<std::thread> pool;
    const size_t workers = std::max<size_t>(1, std::min(n, static_cast<size_t>(threads)));
    try {
      for (size_t k = 1; k < workers; ++k) pool.emplace_back(work);
    } catch (const std::system_error&) {
      // No more threads to be had: the ones started and this one share the batch.
    }
    work();
    for (std::thread& t : pool) t.join();
  }
  py::list out;
  for (size_t i = 0; i < n; ++i) {
    if (!results[i].ok()) {
      Raise(Status::Error(results[i].status().code(), "Ts[" + std::to_string(i) + "]: " + results[i].status().message()));
    }
    out.append(ResultDict(*results[i]));
  }
  return out;
}

}  // namespace

void BindIk(py::module_& m) {
  py::class_<IkSolver>(m, "IkSolver", R"doc(An inverse-kinematics solver compiled once per arm.

What to eliminate is chosen when it is built (by searching a few sample targets), so each
target then costs one formulation and one search. Every solution within the joint
limits is returned, certified where a root is proven. copy.copy and copy.deepcopy give an
independent solver of the same arm and plan; solve and solve_batch may run from several
threads.)doc")
      .def(py::init(&MakeSolver), py::arg("arm"), py::arg("plan_samples") = 3, py::arg("sigma") = py::none(),
           R"doc(Build the solver of an arm.

Args:
    arm: a mechanism file (str or os.PathLike) with a dh_chain, whose own target is
        ignored and whose options (sigma, rho, limits) apply; or a list of DH links, each
        a dict {joint: "R"|"P"|"C", theta, d, alpha, a, theta_range, d_range} for
        Rz(theta) Tz(d) Rx(alpha) Tx(a) (missing numbers are 0, joint "R"; a sliding d
        needs d_range).
    plan_samples: sample targets the plan is chosen on (0: the plain system).
    sigma: the search's resolution (default: the file's, else 1e-4).

Raises:
    ValueError: an unreadable file, a file without a dh_chain, a bad link, or an arm the
        library refuses (a length variable without a range, a loop too large).)doc")
      .def("solve", &Solve, py::arg("T"),
           R"doc(Every solution reaching the pose T, a 4x4 rigid transform (numpy array).

Returns:
    dict: ``solutions`` (a list of dicts {joints: numpy array in variable_names order,
    certified: bool, residual: float}), ``reachable`` (some solution was found),
    ``unreachable`` (proven out of reach), ``complete`` (the search covered the whole
    joint domain), ``unresolved_clusters``, ``self_motion_components`` (the target is
    reached along a continuum, whose configurations ``solutions`` does not list), ``boxes``
    and ``time_s``.

Raises:
    ValueError: T is not a finite 4x4 rigid transform.)doc")
      .def("solve_batch", &SolveBatch, py::arg("Ts"), py::arg("threads") = 1,
           R"doc(Solve every pose of Ts, an (N, 4, 4) array, and return the results in order.

A C-contiguous float64 array is read in place, without a copy; any other array-like is
converted once. The GIL is released during the batch, which runs on up to ``threads``
threads (one target per thread at a time).

Returns:
    list: one dict per target, as solve returns.

Raises:
    ValueError: Ts is not (N, 4, 4), threads is out of [1, 1024], or a target is not a
        finite rigid transform (the message names its index).)doc")
      .def("__copy__", [](const IkSolver& s) { return IkSolver(s); }, "An independent copy.")
      .def("__deepcopy__", [](const IkSolver& s, const py::dict&) { return IkSolver(s); }, py::arg("memo"),
           "An independent copy (the same as __copy__: nothing is shared).")
      .def_property_readonly("variable_names", &IkSolver::variable_names,
                             "The joint variables (theta1, d2...), the order of each solution's joints.")
      .def_property_readonly("plan", &IkSolver::plan,
                             "The formulation chosen when the solver was built (\"plain system\", "
                             "\"eliminate theta4, theta5, theta6\"...).")
      .def_property_readonly("plan_reason", &IkSolver::plan_reason, "Why that plan was chosen (the sample boxes).");
}

}  // namespace constraint::python
