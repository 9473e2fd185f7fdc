#include "convert.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <utility>

#include <Eigen/Core>

#include "constraint/io/result_file.h"
#include "constraint/pipeline/solve_mechanism.h"

namespace constraint::python {

void Raise(const Status& status) {
  if (status.code() == StatusCode::kInvalidArgument || status.code() == StatusCode::kNotFound) {
    throw py::value_error(status.message());
  }
  throw std::runtime_error(status.message());
}

double ToDouble(py::handle value, const std::string& what) {
  if (py::isinstance<py::bool_>(value) ||
      !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value) ||
        py::hasattr(value, "__float__"))) {
    throw py::type_error(what + ": expected a number, got " + std::string(py::str(value.get_type().attr("__name__"))));
  }
  const double x = py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
  if (!std::isfinite(x)) throw py::value_error(what + ": expected a finite number, got " + std::string(py::repr(value)));
  return x;
}

namespace {

// A whole number (not a bool). @throws TypeError naming `what`.
long long ToInteger(py::handle value, const std::string& what) {
  if (py::isinstance<py::bool_>(value) || !py::isinstance<py::int_>(value)) {
    throw py::type_error(what + ": expected a whole number, got " + std::string(py::repr(value)));
  }
  return value.cast<long long>();
}

std::string ShapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

}  // namespace

SolverOptions ApplySolveOptions(SolverOptions options, const py::dict& given, std::optional<bool>* motion_set) {
  for (const auto& [key, value] : given) {
    const std::string name = py::str(key);
    if (name == "sigma") {
      options.sigma = ToDouble(value, "sigma");
      if (!(options.sigma > 0)) throw py::value_error("sigma: expected a finite number > 0, got " + std::string(py::repr(value)));
    } else if (name == "threads") {
      const long long threads = ToInteger(value, "threads");
      if (threads < 1 || threads > SolverOptions::kMaxThreads) {
        throw py::value_error("threads: expected a whole number in [1, " + std::to_string(SolverOptions::kMaxThreads) +
                              "], got " + std::to_string(threads));
      }
      options.threads = static_cast<int>(threads);
    } else if (name == "time_limit") {
      options.time_limit_s = ToDouble(value, "time_limit");
      if (options.time_limit_s < 0) {
        throw py::value_error("time_limit: expected a number of seconds >= 0 (0: no limit), got " +
                              std::string(py::repr(value)));
      }
    } else if (name == "max_boxes") {
      options.max_boxes = ToInteger(value, "max_boxes");
      if (options.max_boxes < 0) {
        throw py::value_error("max_boxes: expected a whole number >= 0 (0: no limit), got " +
                              std::to_string(options.max_boxes));
      }
    } else if (name == "motion_set") {
      if (!py::isinstance<py::bool_>(value)) throw py::type_error("motion_set: expected True or False");
      *motion_set = value.cast<bool>();
    } else {
      throw py::type_error("unknown option '" + name +
                           "' (the options are sigma, threads, time_limit, max_boxes, motion_set)");
    }
  }
  std::string why;
  if (!options.IsValid(&why)) throw py::value_error(why);
  return options;
}

Eigen::Matrix4d ToMatrix4(py::handle value, const std::string& what) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array a = Array::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw py::type_error(what + ": expected a 4x4 array of numbers");
  }
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    throw py::value_error(what + ": expected a 4x4 array, got shape " + ShapeText(a));
  }
  const Eigen::Matrix4d m = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
  if (!m.allFinite()) throw py::value_error(what + ": expected finite entries");
  return m;
}

bool IsPath(py::handle value) {
  return py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__");
}

std::string ToPath(py::handle path) {
  if (!IsPath(path)) {
    throw py::type_error("expected a path (str or os.PathLike), got " +
                         std::string(py::str(path.get_type().attr("__name__"))));
  }
  py::object text = py::module_::import("os").attr("fsdecode")(path);
  return text.cast<std::string>();
}

py::array_t<double> MatrixArray(const Eigen::Matrix4d& m) {
  py::array_t<double> out({4, 4});
  auto r = out.mutable_unchecked<2>();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) r(i, j) = m(i, j);
  }
  return out;
}

namespace {

py::array_t<double> VectorArray(const std::vector<double>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

}  // namespace

py::dict ReportDict(const SolveReport& report) {
  py::dict result = py::module_::import("json").attr("loads")(ResultJson(report));
  py::list solutions = result["solutions"];
  const auto& found = report.solutions.solutions;
  for (size_t s = 0; s < found.size() && s < solutions.size(); ++s) {
    py::dict item = solutions[s];
    item["values"] = VectorArray(found[s].values);
    if (!report.assembly || s >= report.assembly->configurations.size()) continue;
    const AssemblyConfiguration& c = report.assembly->configurations[s];
    item["joint_values"] = VectorArray(c.joint_values);
    py::array_t<double> poses({static_cast<py::ssize_t>(c.poses.size()), py::ssize_t{4}, py::ssize_t{4}});
    auto r = poses.mutable_unchecked<3>();
    for (size_t b = 0; b < c.poses.size(); ++b) {
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) r(static_cast<py::ssize_t>(b), i, j) = c.poses[b](i, j);
      }
    }
    item["pose_array"] = std::move(poses);
  }
  return result;
}

py::dict SolveProblem(const Problem& problem, const SolverOptions& options) {
  std::optional<StatusOr<SolveReport>> report;
  std::string failure;
  {
    py::gil_scoped_release release;
    try {
      report.emplace(SolveMechanism(problem, options));
    } catch (const std::exception& e) {
      failure = problem.source() + ": " + e.what();
    }
  }
  if (!report) throw std::runtime_error(failure);
  if (!report->ok()) Raise(report->status());
  return ReportDict(report->value());
}

}  // namespace constraint::python
