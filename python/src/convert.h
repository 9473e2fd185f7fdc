// Conversions shared by the bindings of the module `constraint` (README, "Python"):
// library errors to Python exceptions, keyword options to SolverOptions, 4×4 matrices
// from numpy, and a SolveReport to the result file's dict with numpy arrays.
#ifndef CONSTRAINT_PYTHON_CONVERT_H_
#define CONSTRAINT_PYTHON_CONVERT_H_

#include <optional>
#include <string>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "constraint/pipeline/problem.h"
#include "constraint/pipeline/solve_report.h"
#include "constraint/search/solver_options.h"
#include "constraint/status.h"

namespace constraint::python {

namespace py = pybind11;

/// Throws `status` as a Python exception: ValueError for bad input (kInvalidArgument,
/// kNotFound), RuntimeError otherwise, with the library's one-line message.
/// @pre !status.ok().
[[noreturn]] void Raise(const Status& status);

/// The keyword options of a solve (sigma, threads, time_limit, max_boxes, motion_set)
/// applied over `base` and validated (SolverOptions::IsValid). `motion_set` receives the
/// option of that name when given. @throws ValueError or TypeError naming the option.
SolverOptions ApplySolveOptions(SolverOptions base, const py::dict& options, std::optional<bool>* motion_set);

/// `value` as a finite number. @throws TypeError or ValueError naming `what`.
double ToDouble(py::handle value, const std::string& what);
/// `value` as a 4×4 matrix (any array-like, converted to float64).
/// @throws ValueError naming `what` for another shape or a non-finite entry.
Eigen::Matrix4d ToMatrix4(py::handle value, const std::string& what);
/// A path as text: a str or an os.PathLike. @throws TypeError otherwise.
std::string ToPath(py::handle path);
/// Whether `value` is a str or an os.PathLike.
bool IsPath(py::handle value);

/// A (rows, cols) float64 array holding `m`.
py::array_t<double> MatrixArray(const Eigen::Matrix4d& m);

/// The result file (ResultJson) parsed by Python's json module, plus numpy arrays: each
/// solution's `values` (parallel to `variables`) and, for an assembly, `joint_values`
/// (parallel to `joint_variables`) and `pose_array`, the bodies' poses as an
/// (n_bodies, 4, 4) array in the order of `bodies`.
py::dict ReportDict(const SolveReport& report);

/// SolveMechanism on `problem` with the GIL released, as ReportDict.
/// @throws ValueError or RuntimeError (Raise) when the solve fails.
py::dict SolveProblem(const Problem& problem, const SolverOptions& options);

void BindSolve(py::module_& m);
void BindAssembly(py::module_& m);
void BindIk(py::module_& m);

}  // namespace constraint::python

#endif  // CONSTRAINT_PYTHON_CONVERT_H_
