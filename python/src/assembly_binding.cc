// constraint.Assembly: bodies, joints, compound joints and couplings built in code,
// solved through SolveMechanism (an assembly at a placement part by part,
// SolveAssemblyByParts). Compound joints are expanded at each solve with the
// placement's poses, as a C++ host does (README, "Embedding in a CAD host").
#include <cmath>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include <pybind11/stl.h>

#include "constraint/model/assembly.h"
#include "constraint/model/compound_joint.h"
#include "constraint/model/coupling.h"
#include "constraint/model/joint.h"
#include "convert.h"

namespace constraint::python {
namespace {

// The names a compound joint's type takes, for messages.
std::string CompoundTypeList() {
  std::string list;
  for (std::string_view n : CompoundJointTypeNames()) list += (list.empty() ? "" : ", ") + std::string(n);
  return list;
}

std::string_view ParameterName(CompoundParameter p) {
  switch (p) {
    case CompoundParameter::kNone: return "";
    case CompoundParameter::kDistance: return "distance";
    case CompoundParameter::kOffset: return "offset";
    case CompoundParameter::kAngle: return "angle";
  }
  return "";
}

// What add_body, add_joint, add_compound_joint and add_coupling collected; validated
// into an Assembly at each solve, so that the object stays editable. Copyable.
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
    joints_.emplace_back(std::move(joint));
  }

  void AddCompoundJoint(const std::string& name, const std::string& type, const std::string& body_a,
                        py::handle frame_a, const std::string& body_b, py::handle frame_b,
                        py::handle distance, py::handle offset, py::handle angle, py::handle range) {
    const std::string where = "compound joint '" + name + "'";
    const std::optional<CompoundJointType> t = ParseCompoundJointType(type);
    if (!t) throw py::value_error(where + ": type: expected one of " + CompoundTypeList() + ", got '" + type + "'");
    CompoundJoint c;
    c.name = name;
    c.type = *t;
    c.body_a = body_a;
    c.frame_a = Frame::FromTransform(ToMatrix4(frame_a, where + ": frame_a"));
    c.body_b = body_b;
    c.frame_b = Frame::FromTransform(ToMatrix4(frame_b, where + ": frame_b"));
    // The one number the type takes (README, "Assembly form", compound joints): required
    // for a distance or an angle, 0 by default for an offset, refused for any other.
    const CompoundParameter takes = CompoundJointParameter(*t);
    const std::string takes_name(ParameterName(takes));
    const std::pair<CompoundParameter, py::handle> given[] = {
        {CompoundParameter::kDistance, distance}, {CompoundParameter::kOffset, offset}, {CompoundParameter::kAngle, angle}};
    for (const auto& [parameter, value] : given) {
      const std::string field(ParameterName(parameter));
      if (parameter != takes) {
        if (!value.is_none()) {
          throw py::value_error(where + ": " + field + ": a " + type + " joint takes no " + field +
                                (takes_name.empty() ? std::string() : " (it takes " + takes_name + ")"));
        }
        continue;
      }
      if (value.is_none()) {
        if (parameter == CompoundParameter::kOffset) continue;
        throw py::value_error(where + ": " + field + ": missing: a " + type + " joint needs " +
                              (parameter == CompoundParameter::kAngle ? "an angle in [0, pi] radians" : "a distance >= 0"));
      }
      const double v = ToDouble(value, where + ": " + field);
      if (parameter == CompoundParameter::kDistance) {
        if (v < 0) throw py::value_error(where + ": distance: expected a length >= 0, got " + py::str(value).cast<std::string>());
        c.distance = v;
      } else if (parameter == CompoundParameter::kOffset) {
        c.offset = v;
      } else {
        if (v < 0 || v > std::numbers::pi) {
          throw py::value_error(where + ": angle: must be in [0, pi] radians (the angle between the z axes), got " +
                                py::str(value).cast<std::string>());
        }
        c.angle = v;
      }
    }
    if (!range.is_none()) {
      if (!py::isinstance<py::sequence>(range) || py::isinstance<py::str>(range) || py::len(range) != 2) {
        throw py::value_error(where + ": range: expected (lo, hi), the bounds of every sliding variable of its chain");
      }
      const py::sequence pair = py::reinterpret_borrow<py::sequence>(range);
      c.length_range = Range{ToDouble(pair[0], where + ": range"), ToDouble(pair[1], where + ": range")};
    }
    // Expanded once now so that its own errors come at once; again at each solve, on
    // the branch of that solve's placement.
    Expand(c, Eigen::Matrix4d::Identity(), Eigen::Matrix4d::Identity(), type);
    joints_.emplace_back(std::move(c));
  }

  void AddCoupling(const std::string& name, const std::string& kind, const std::string& joint_a,
                   const std::string& joint_b, py::handle ratio, int variable_a, int variable_b, py::handle offset) {
    const std::string where = "coupling '" + name + "'";
    const std::optional<CouplingKind> k = ParseCouplingKind(kind);
    if (!k) throw py::value_error(where + ": kind: expected gear, belt, rack_pinion or screw, got '" + kind + "'");
    Coupling c;
    c.name = name;
    c.kind = *k;
    c.joint_a = joint_a;
    c.variable_a = variable_a;
    c.joint_b = joint_b;
    c.variable_b = variable_b;
    c.ratio = ToDouble(ratio, where + ": ratio");
    if (!offset.is_none()) c.offset = ToDouble(offset, where + ": offset");
    couplings_.push_back(std::move(c));  // joints, variables and ratio are checked at the solve
  }

  py::dict Solve(py::handle placement, py::kwargs kwargs) const {
    const std::vector<Eigen::Matrix4d> shown = placement.is_none() ? std::vector<Eigen::Matrix4d>{} : Placement(placement);
    // A compound joint's chain takes the branch its two bodies' shown poses are on (the
    // frames as given without a placement); its virtual bodies come after the
    // assembly's, with the poses where the placement puts them.
    auto pose_of = [&](const std::string& body) {
      for (size_t b = 0; b < bodies_.size() && b < shown.size(); ++b) {
        if (bodies_[b].name == body) return shown[b];
      }
      return Eigen::Matrix4d(Eigen::Matrix4d::Identity());
    };
    AssemblyBuilder builder;
    for (const Body& b : bodies_) builder.AddBody(b);
    std::vector<Body> virtual_bodies;
    std::vector<Eigen::Matrix4d> virtual_poses;
    std::vector<Coupling> chain_couplings;
    for (const JointItem& item : joints_) {
      if (const Joint* j = std::get_if<Joint>(&item)) {
        builder.AddJoint(*j);
        continue;
      }
      const CompoundJoint& c = std::get<CompoundJoint>(item);
      CompoundExpansion e = Expand(c, pose_of(c.body_a), pose_of(c.body_b), std::string(CompoundJointTypeName(c.type)));
      for (Joint& j : e.joints) builder.AddJoint(std::move(j));
      virtual_bodies.insert(virtual_bodies.end(), e.bodies.begin(), e.bodies.end());
      virtual_poses.insert(virtual_poses.end(), e.poses.begin(), e.poses.end());
      chain_couplings.insert(chain_couplings.end(), e.couplings.begin(), e.couplings.end());
    }
    for (const Body& b : virtual_bodies) builder.AddBody(b);
    for (const Coupling& k : chain_couplings) builder.AddCoupling(k);
    for (const Coupling& k : couplings_) builder.AddCoupling(k);
    StatusOr<Assembly> assembly = builder.Build();
    if (!assembly.ok()) Raise(assembly.status());
    Problem problem;
    problem.name = "assembly";
    problem.assembly = std::move(assembly).value();
    if (!shown.empty()) {
      problem.placement = shown;
      problem.placement.insert(problem.placement.end(), virtual_poses.begin(), virtual_poses.end());
    }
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
    for (const JointItem& item : joints_) {
      names.push_back(std::visit([](const auto& j) { return j.name; }, item));
    }
    return names;
  }
  std::vector<std::string> coupling_names() const {
    std::vector<std::string> names;
    for (const Coupling& c : couplings_) names.push_back(c.name);
    return names;
  }

 private:
  // A lower pair, or a compound joint expanded at each solve.
  using JointItem = std::variant<Joint, CompoundJoint>;
  // The chain of `c` on the branch of (pose_a, pose_b). @throws ValueError naming the
  // joint and the field: the expansion's own errors, and a sliding chain without range.
  static CompoundExpansion Expand(const CompoundJoint& c, const Eigen::Matrix4d& pose_a, const Eigen::Matrix4d& pose_b,
                         const std::string& type) {
    StatusOr<CompoundExpansion> e = ExpandCompoundJoint(c, pose_a, pose_b);
    if (!e.ok()) Raise(e.status());
    for (const Joint& joint : e->joints) {
      const auto specs = JointVariables(joint.type);
      for (size_t v = 0; v < specs.size(); ++v) {
        if (specs[v].kind == VariableKind::kLength && !joint.setting(v).range) {
          throw py::value_error("compound joint '" + c.name + "': range: missing: a " + type + " joint slides (" +
                                joint.name + " of its chain), and a sliding variable needs bounds (lo, hi) "
                                "(the search needs a bounded domain)");
        }
      }
    }
    return std::move(e).value();
  }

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
  std::vector<JointItem> joints_;
  std::vector<Coupling> couplings_;
};

}  // namespace

void BindAssembly(py::module_& m) {
  py::class_<PyAssembly>(m, "Assembly", R"doc(An assembly built in code: rigid bodies, the joints between them (lower pairs
and compound joints) and the couplings between joint variables.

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
      .def("add_compound_joint", &PyAssembly::AddCompoundJoint, py::arg("name"), py::arg("type"),
           py::arg("body_a"), py::arg("frame_a"), py::arg("body_b"), py::arg("frame_b"),
           py::arg("distance") = py::none(), py::arg("offset") = py::none(), py::arg("angle") = py::none(),
           py::arg("range") = py::none(),
           R"doc(Add a compound joint (a geometric joint that is not a lower pair) between frame_a
(I) on body_a and frame_b (J) on body_b.

It is written as a chain of lower pairs through virtual bodies (the table of compound
joints in the README, "Assembly form"). The chain is expanded at each solve on the
branch the placement shows (of the frames as given without one); its virtual bodies come
after the assembly's in the results, named "<name>/link" or "<name>/link1", ..., its
joints "<name>/I", ..., "<name>/J", and the placement needs no pose for them. The
constant-velocity joint's chain carries a coupling of its own ("<name>/coupling").

Args:
    name: the joint's name.
    type: as the assembly file takes it: rev_rev, rev_cyl, cyl_sph, sph_sph,
        point_on_line, point_in_plane, line_in_plane, planar_offset, parallel,
        perpendicular, angle, no_rotation or constant_velocity.
    frame_a, frame_b: the frames I and J as 4x4 rigid transforms in body coordinates.
    distance: the distance (>= 0) of rev_rev, rev_cyl, cyl_sph and sph_sph; required.
    offset: the offset along z_I of point_in_plane, line_in_plane and planar_offset
        (default 0).
    angle: the angle between z_I and z_J of an angle joint, in [0, pi] radians;
        required.
    range: (lo, hi), the bounds of every sliding variable of the chain; required when
        the chain slides (the search needs a bounded domain).

Raises:
    ValueError: an unknown type, a number the type does not take or lacks, a number out
        of its domain, a frame that is not 4x4 or not orthonormal, or a missing range.
        The message names the joint and the field.)doc")
      .def("add_coupling", &PyAssembly::AddCoupling, py::arg("name"), py::arg("kind"), py::arg("joint_a"),
           py::arg("joint_b"), py::arg("ratio"), py::arg("variable_a") = 0, py::arg("variable_b") = 0,
           py::arg("offset") = py::none(),
           R"doc(Add a coupling q_b = ratio * q_a + offset between a variable of joint_a and one of
joint_b (README, "Couplings"): gears, belts, racks and screws.

Args:
    name: the coupling's name.
    kind: gear (angle to angle, ratio -r_a/r_b), belt (angle to angle, +r_a/r_b),
        rack_pinion (angle to length, the pitch radius) or screw (angle to length,
        pitch / 2 pi).
    joint_a, joint_b: the joints' names (lower pairs; they may be the same joint).
    ratio: a finite non-zero number.
    variable_a, variable_b: the variables by index in their joints (0: the first).
    offset: the constant; None takes the one the placement shows (the driven values,
        and 0 for the rest, without a placement).

Raises:
    ValueError: an unknown kind or a ratio or offset that is not finite; the joints,
        variables and ratio are checked at the solve, which raises ValueError naming
        the coupling and the field.)doc")
      .def("solve", &PyAssembly::Solve, py::arg("placement") = py::none(),
           R"doc(Solve the assembly and return the result as a dict (as constraint.solve).

Args:
    placement: optional poses of the bodies (a dict {body: 4x4}, or one 4x4 per body in
        order; none for the compound joints' virtual bodies, which are placed where
        their chains meet it). With one, the modes at the placement are found part by part and listed
        nearest first; without, every body starts at identity and an assembly that
        moves gives its motion set.
    **options: sigma, threads, time_limit, max_boxes, motion_set (see constraint.solve).

Raises:
    ValueError: an invalid assembly (the message names the item and the field) or a
        bad option value.
    TypeError: an option of the wrong type or an unknown option.
    RuntimeError: any other failure of the solve.)doc")
      .def_property_readonly("bodies", &PyAssembly::body_names, "The bodies' names, in order.")
      .def_property_readonly("joints", &PyAssembly::joint_names,
                             "The joints' names (lower pairs and compound joints), in order.")
      .def_property_readonly("couplings", &PyAssembly::coupling_names, "The couplings' names, in order.")
      .def("__copy__", [](const PyAssembly& a) { return PyAssembly(a); }, "An independent copy.")
      .def("__deepcopy__", [](const PyAssembly& a, const py::dict&) { return PyAssembly(a); }, py::arg("memo"),
           "An independent copy (the same as __copy__: nothing is shared).")
      .def("__repr__", [](const PyAssembly& a) {
        return "<constraint.Assembly: " + std::to_string(a.body_names().size()) + " bodies, " +
               std::to_string(a.joint_names().size()) + " joints, " + std::to_string(a.coupling_names().size()) +
               " couplings>";
      }, "The numbers of bodies and joints.");
}

}  // namespace constraint::python
