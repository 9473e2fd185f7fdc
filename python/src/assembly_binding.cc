// constraint.Assembly: bodies and joints built in code, solved through SolveMechanism
// (an assembly at a placement part by part, SolveAssemblyByParts).
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "constraint/model/assembly.h"
#include "constraint/model/joint.h"
#include "convert.h"

namespace constraint::python {
namespace {

// What add_body and add_joint collected; validated into an Assembly at each solve, so
// that the object stays editable. Copyable.
class PyAssembly {
 public:
  void AddBody(const std::string& name, bool fixed) { bodies_.push_back({name, fixed}); }

  void AddJoint(const std::string& name, const std::string& type, const std::string& body_a,
                py::handle frame_a, const std::string& body_b, py::handle frame_b, py::handle range,
                py::handle value) {
    const std::string where = "joint '" + name + "'";
    const std::optional<JointType> t = ParseJointType(type);
    if (!t) {
      throw py::value_error(where + ": type: expected revolute, prismatic, cylindrical, spherical, "
                            "universal, planar or fixed, got '" + type + "'");
    }
    Joint joint{name, *t, body_a, Frame::FromTransform(ToMatrix4(frame_a, where + ": frame_a")), body_b,
                Frame::FromTransform(ToMatrix4(frame_b, where + ": frame_b")), {}};
    const size_t n = JointVariables(*t).size();
    const std::vector<py::object> ranges = PerVariable(range, n, where + ": range", 2);
    const std::vector<py::object> values = PerVariable(value, n, where + ": value", 1);
    if (!ranges.empty() || !values.empty()) joint.variables.resize(n);
    for (size_t i = 0; i < ranges.size(); ++i) {
      if (ranges[i].is_none()) continue;
      const std::string what = where + ": range" + (n > 1 ? "[" + std::to_string(i) + "]" : "");
      const py::sequence pair = ranges[i];
      joint.variables[i].range = Range{ToDouble(pair[0], what), ToDouble(pair[1], what)};
    }
    for (size_t i = 0; i < values.size(); ++i) {
      if (values[i].is_none()) continue;
      joint.variables[i].value = ToDouble(values[i], where + ": value" + (n > 1 ? "[" + std::to_string(i) + "]" : ""));
    }
    joints_.push_back(std::move(joint));
  }

  py::dict Solve(py::handle placement, py::kwargs kwargs) const {
    AssemblyBuilder builder;
    for (const Body& b : bodies_) builder.AddBody(b);
    for (const Joint& j : joints_) builder.AddJoint(j);
    StatusOr<Assembly> assembly = builder.Build();
    if (!assembly.ok()) Raise(assembly.status());
    Problem problem;
    problem.name = "assembly";
    problem.assembly = std::move(assembly).value();
    if (!placement.is_none()) problem.placement = Placement(placement);
    const SolverOptions options = ApplySolveOptions(problem.solver, kwargs, &problem.motion_set);
    return SolveProblem(problem, options);
  }

  std::vector<std::string> body_names() const {
    std::vector<std::string> names;
    for (const Body& b : bodies_) names.push_back(b.name);
    return names;
  }
  std::vector<std::string> joint_names() const {
    std::vector<std::string> names;
    for (const Joint& j : joints_) names.push_back(j.name);
    return names;
  }

 private:
  // One entry per joint variable: None gives none; a joint of one variable also takes
  // the item itself (a (lo, hi) pair, or a number); `width` is the size of one item.
  static std::vector<py::object> PerVariable(py::handle given, size_t n, const std::string& what, int width) {
    if (given.is_none()) return {};
    auto is_item = [width](py::handle h) {
      return width == 1 ? !py::isinstance<py::sequence>(h)
                        : py::isinstance<py::sequence>(h) && py::len(h) == 2 &&
                              !py::isinstance<py::sequence>(py::sequence(py::reinterpret_borrow<py::object>(h))[0]);
    };
    if (n == 1 && is_item(given)) return {py::reinterpret_borrow<py::object>(given)};
    if (!py::isinstance<py::sequence>(given) || py::isinstance<py::str>(given) || py::len(given) != n) {
      throw py::value_error(what + ": expected " + (n == 1 ? std::string() : "a list of ") +
                            (width == 2 ? "(lo, hi)" : "a number") +
                            (n == 1 ? "" : " (or None) per variable, " + std::to_string(n) + " in all"));
    }
    std::vector<py::object> items;
    for (py::handle h : py::reinterpret_borrow<py::sequence>(given)) {
      if (!h.is_none() && !is_item(h)) {
        throw py::value_error(what + ": expected " + (width == 2 ? "(lo, hi)" : "a number") + " or None per variable");
      }
      items.push_back(py::reinterpret_borrow<py::object>(h));
    }
    return items;
  }

  // A dict {body: 4x4} naming every body, or one 4x4 per body in order.
  std::vector<Eigen::Matrix4d> Placement(py::handle placement) const {
    std::vector<Eigen::Matrix4d> poses;
    if (py::isinstance<py::dict>(placement)) {
      const py::dict given = py::reinterpret_borrow<py::dict>(placement);
      for (const Body& b : bodies_) {
        if (!given.contains(b.name)) throw py::value_error("placement: no pose for body '" + b.name + "'");
        poses.push_back(ToMatrix4(given[py::str(b.name)], "placement['" + b.name + "']"));
      }
      if (py::len(given) != bodies_.size()) throw py::value_error("placement: a pose for a body the assembly does not have");
      return poses;
    }
    const py::sequence items = py::reinterpret_borrow<py::sequence>(
        py::module_::import("builtins").attr("list")(placement));
    if (py::len(items) != bodies_.size()) {
      throw py::value_error("placement: expected one 4x4 pose per body (" + std::to_string(bodies_.size()) +
                            "), got " + std::to_string(py::len(items)));
    }
    for (size_t b = 0; b < bodies_.size(); ++b) {
      poses.push_back(ToMatrix4(items[b], "placement[" + std::to_string(b) + "]"));
    }
    return poses;
  }

  std::vector<Body> bodies_;
  std::vector<Joint> joints_;
};

}  // namespace

void BindAssembly(py::module_& m) {
  py::class_<PyAssembly>(m, "Assembly", R"doc(An assembly built in code: rigid bodies and the lower-pair joints between them.

A joint's motion M(q) relates its two frames, X_b = X_a . F_a . M(q) . F_b^-1, so the
frames coincide at q = 0; a joint acts about or along the z axis of its frames. The
assembly is validated when it is solved (names, bodies, frames, ranges), so that it
stays editable; copy.copy and copy.deepcopy give an independent assembly.)doc")
      .def(py::init<>(), "An empty assembly.")
      .def("add_body", &PyAssembly::AddBody, py::arg("name"), py::arg("fixed") = false,
           R"doc(Add a rigid body; fixed bodies together are the ground.)doc")
      .def("add_joint", &PyAssembly::AddJoint, py::arg("name"), py::arg("type"), py::arg("body_a"),
           py::arg("frame_a"), py::arg("body_b"), py::arg("frame_b"), py::arg("range") = py::none(),
           py::arg("value") = py::none(),
           R"doc(Add a joint between frame_a on body_a and frame_b on body_b.

Args:
    name: the joint's name (its variables are "<name>.theta", "<name>.d"...).
    type: revolute, prismatic, cylindrical, spherical, universal, planar or fixed.
    frame_a, frame_b: the frames as 4x4 rigid transforms (numpy arrays) in body
        coordinates; the joint acts about or along their z axis.
    range: joint limits: (lo, hi) for a joint of one variable, else a list with a
        (lo, hi) or None per variable; radians for angles, length units for lengths. A
        sliding variable needs a range.
    value: drives the joint: a number for a joint of one variable, else a list with a
        number or None per variable.

Raises:
    ValueError: an unknown type, a frame that is not 4x4 or not finite, or ranges or
        values that do not match the joint's variables.)doc")
      .def("solve", &PyAssembly::Solve, py::arg("placement") = py::none(),
           R"doc(Solve the assembly and return the result as a dict (as constraint.solve).

Args:
    placement: optional poses of the bodies (a dict {body: 4x4}, or one 4x4 per body in
        order). With one, the modes at the placement are found part by part and listed
        nearest first; without, every body starts at identity and an assembly that
        moves gives its motion set.
    **options: sigma, threads, time_limit, max_boxes, motion_set (see constraint.solve).

Raises:
    ValueError: an invalid assembly (the message names the item and the field) or a
        bad option value.
    TypeError: an option of the wrong type or an unknown option.
    RuntimeError: any other failure of the solve.)doc")
      .def_property_readonly("bodies", &PyAssembly::body_names, "The bodies' names, in order.")
      .def_property_readonly("joints", &PyAssembly::joint_names, "The joints' names, in order.")
      .def("__copy__", [](const PyAssembly& a) { return PyAssembly(a); }, "An independent copy.")
      .def("__deepcopy__", [](const PyAssembly& a, const py::dict&) { return PyAssembly(a); }, py::arg("memo"),
           "An independent copy (the same as __copy__: nothing is shared).")
      .def("__repr__", [](const PyAssembly& a) {
        return "<constraint.Assembly: " + std::to_string(a.body_names().size()) + " bodies, " +
               std::to_string(a.joint_names().size()) + " joints>";
      }, "The numbers of bodies and joints.");
}

}  // namespace constraint::python
