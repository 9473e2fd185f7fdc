// constraint.solve(path, **options): a file through the reader registry and the pipeline.
#include <string>

#include "constraint/asmt/asmt_reader.h"
#include "constraint/io/reader_registry.h"
#include "convert.h"
#ifdef CONSTRAINT_HAVE_STEP
#include "constraint/step/step_reader.h"
#endif

namespace constraint::python {
namespace {

// The formats the command line reads (tools/constraint_main.cc, Readers()), filled once;
// its const members may be called from any thread.
const ReaderRegistry& Readers() {
  static const ReaderRegistry readers = [] {
    ReaderRegistry r;
    RegisterBuiltinReaders(&r);
    RegisterAsmtReader(&r);
#ifdef CONSTRAINT_HAVE_STEP
    step::RegisterStepReader(&r);
#else
    r.RegisterUnavailable("STEP", {".step", ".stp"},
                          "the STEP plugin (plugins/step) was not built: it needs OpenCASCADE "
                          "(scripts/deps.sh) and CONSTRAINT_WITH_OCCT=ON");
#endif
    return r;
  }();
  return readers;
}

py::dict Solve(py::handle path, py::object joints, py::kwargs kwargs) {
  ReadOptions read;
  read.joints_path = joints.is_none() ? std::string() : ToPath(joints);
  StatusOr<Problem> problem = Readers().Read(ToPath(path), read);
  if (!problem.ok()) Raise(problem.status());
  Problem p = std::move(problem).value();
  const SolverOptions options = ApplySolveOptions(p.solver, kwargs, &p.motion_set);
  return SolveProblem(p, options);
}

}  // namespace

void BindSolve(py::module_& m) {
  m.def("solve", &Solve, py::arg("path"), py::kw_only(), py::arg("joints") = py::none(),
        R"doc(Solve a mechanism or assembly file and return its result as a dict.

The format is chosen by the file's extension: mechanism JSON (.json), FreeCAD assembly
(.asmt), STEP (.step, .stp, with ``joints``, when the STEP plugin is built). The dict is
the result file of ``constraint solve --json`` (format constraint-result/1) parsed by the
json module, and in addition each solution holds ``values`` (a numpy array parallel to
``variables``) and, for an assembly, ``joint_values`` (parallel to ``joint_variables``)
and ``pose_array`` (the bodies' poses as an (n_bodies, 4, 4) array, in the order of
``bodies``). An assembly with a placement lists its configurations nearest first.

Args:
    path: the file (str or os.PathLike).
    joints: for a STEP file, its joints side file (constraint-step-joints/1).
    sigma: resolution (float > 0); default: the file's, else 1e-4.
    threads: worker threads (1 to 1024), default 1.
    time_limit: seconds of search (0: no limit); the result is then incomplete.
    max_boxes: stop after this many boxes (0: no limit).
    motion_set: for an assembly that moves, True asks for its whole motion set, False
        for the modes at its placement.

Raises:
    ValueError: a file that cannot be read or is invalid, or a bad option value; the
        message names the file (or option) and the problem.
    TypeError: an option of the wrong type or an unknown option.
    RuntimeError: any other failure of the solve.)doc");
}

}  // namespace constraint::python
