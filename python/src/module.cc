// The Python module `constraint` (README, "Python").
#include <pybind11/pybind11.h>

#include "convert.h"

PYBIND11_MODULE(constraint, m) {
  m.doc() =
      "libconstraint from Python: every configuration of a closed kinematic chain, certified "
      "(the trapezoid method).\n\n"
      "solve(path, **options) solves a mechanism or assembly file; Assembly builds one in code; "
      "IkSolver solves inverse kinematics for many targets of one arm. Results are the result "
      "file's JSON as a dict, with numpy arrays where natural. Bad input raises ValueError, other "
      "failures RuntimeError, each with the library's one-line message.";
  m.attr("__version__") = CONSTRAINT_VERSION_STRING;
  constraint::python::BindSolve(m);
  constraint::python::BindAssembly(m);
  constraint::python::BindIk(m);
}
