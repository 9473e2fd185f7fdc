#include "constraint/io/result_file.h"

#include <fstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace constraint {
namespace {

using nlohmann::json;

json BoxJson(const JointBox& box) {
  return json{{"lo", box.lo},
              {"hi", box.hi},
              {"certified", box.certified},
              {"verified", box.verified},
              {"component", box.component}};
}

json StatsJson(const SolverSummary& s) {
  return {{"processed_boxes", s.processed_boxes}, {"box_reductions", s.box_reductions},
          {"bisections", s.bisections},           {"empty_boxes", s.empty_boxes},
          {"solution_boxes", s.solution_boxes},   {"verified_boxes", s.verified_boxes},
          {"initial_boxes", s.initial_boxes},     {"proven_boxes", s.proven_boxes},
          {"time_s", s.time_s},
          {"complete", s.complete()}};
}

// A body pose three ways: the 4×4 matrix (rows), the position, and the rotation as a
// unit quaternion [w, x, y, z] with w ≥ 0.
json PoseJson(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  Eigen::Quaterniond q(Eigen::Matrix3d(m.topLeftCorner<3, 3>()));
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {{"matrix", rows},
          {"position", {m(0, 3), m(1, 3), m(2, 3)}},
          {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

std::string_view RoleName(VariableRole role) {
  switch (role) {
    case VariableRole::kUnknown: return "unknown";
    case VariableRole::kDriven: return "driven";
    case VariableRole::kFree: break;
  }
  return "free";
}

void AddAssembly(const AssemblyReport& a, json* root) {
  json bodies = json::array();
  for (size_t b = 0; b < a.bodies.size(); ++b) {
    bodies.push_back({{"name", a.bodies[b]},
                      {"pose_reference", a.pose_reference[b]},
                      {"floating", static_cast<bool>(a.floating[b])}});
  }
  (*root)["bodies"] = std::move(bodies);
  json variables = json::array();
  for (const JointVariableInfo& v : a.joint_variables) {
    json item{{"name", v.name}, {"role", RoleName(v.role)}};
    if (v.role != VariableRole::kUnknown) item["value"] = v.value;
    variables.push_back(std::move(item));
  }
  (*root)["joint_variables"] = std::move(variables);
  json loops = json::array();
  for (size_t l = 0; l < a.loops.size(); ++l) {
    loops.push_back({{"joints", a.loops[l]}, {"redundant", static_cast<int>(l) >= a.independent_loops}});
  }
  (*root)["loops"] = std::move(loops);
  const MobilityReport& m = a.mobility;
  (*root)["mobility"] = {{"grubler_kutzbach", m.grubler},
                         {"bodies", m.bodies},
                         {"joints", m.joints},
                         {"joint_freedoms", m.joint_freedoms},
                         {"driven", m.driven},
                         {"unknowns", m.unknowns},
                         {"free_variables", m.free_variables},
                         {"independent_loops", m.loops},
                         {"redundant_loops", m.redundant_loops},
                         {"dimension", m.dimension},
                         {"degrees_of_freedom", m.found},
                         {"dependent_conditions", m.dependent_conditions},
                         {"verdict", m.verdict}};
  json& solutions = (*root)["solutions"];
  for (size_t s = 0; s < a.configurations.size() && s < solutions.size(); ++s) {
    const AssemblyConfiguration& c = a.configurations[s];
    json joints = json::object();
    for (size_t i = 0; i < c.joint_values.size(); ++i) joints[a.joint_variables[i].name] = c.joint_values[i];
    solutions[s]["joints"] = std::move(joints);
    json poses = json::object();
    for (size_t b = 0; b < c.poses.size(); ++b) poses[a.bodies[b]] = PoseJson(c.poses[b]);
    solutions[s]["poses"] = std::move(poses);
    if (c.distance >= 0) solutions[s]["placement_distance"] = c.distance;
  }
}

// One entry per independent part: its joints, dimension, held variables and modes.
json PartsJson(const std::vector<PartReport>& parts) {
  json out = json::array();
  for (const PartReport& p : parts) {
    json modes = json::array();
    for (const PartReport::Mode& m : p.modes) {
      json joints = json::object();
      for (size_t i = 0; i < m.values.size() && i < p.variables.size(); ++i) joints[p.variables[i]] = m.values[i];
      modes.push_back({{"joints", std::move(joints)},
                       {"certified", m.certified},
                       {"placement_distance", m.distance},
                       {"residual", m.residual}});
    }
    out.push_back({{"joints", p.joints},
                   {"on_loops", p.on_loops},
                   {"dimension", p.dimension},
                   {"held", p.held},
                   {"complete", p.complete()},
                   {"message", p.message},
                   {"stats", StatsJson(p.summary)},
                   {"solutions", std::move(modes)}});
  }
  return out;
}

}  // namespace

std::string ResultJson(const SolveReport& report) {
  json root;
  root["format"] = kResultFormat;
  root["mechanism"] = report.mechanism_path;
  if (!report.name.empty()) root["name"] = report.name;
  root["variables"] = report.variables;
  root["dimension"] = report.solutions.dimension;
  root["complete"] =
      report.summary.complete() && (report.filter.empty() || report.filter_summary.complete()) &&
      (!report.two_phase() || report.reduced_summary.complete());
  root["settings"] = {{"sigma", report.sigma}, {"rho", report.rho}};
  json solutions = json::array();
  for (const Solution& s : report.solutions.solutions) {
    json joints = json::object();
    for (size_t i = 0; i < s.values.size(); ++i) joints[report.variables[i]] = s.values[i];
    json item{{"joints", joints},
              {"certified", s.certified},
              {"residual", s.residual},
              {"equation_residual", s.equation_residual},
              {"boxes", s.boxes}};
    if (s.certified) item["certified_box"] = {{"lo", s.certified_box.lo}, {"hi", s.certified_box.hi}};
    solutions.push_back(std::move(item));
  }
  root["solutions"] = std::move(solutions);
  json boxes = json::array();
  for (const JointBox& b : report.solutions.boxes) boxes.push_back(BoxJson(b));
  root["boxes"] = std::move(boxes);
  json components = json::array();
  for (const Component& c : report.solutions.components) {
    components.push_back({{"dimension", c.dimension},
                          {"boxes", c.boxes},
                          {"verified_boxes", c.verified},
                          {"certified_boxes", c.certified},
                          {"lo", c.bounds.lo},
                          {"hi", c.bounds.hi}});
  }
  root["components"] = std::move(components);
  json singular = json::array();
  for (const SingularPoint& p : report.singular_points) {
    json joints = json::object();
    for (size_t i = 0; i < p.values.size(); ++i) joints[report.variables[i]] = p.values[i];
    singular.push_back({{"joints", joints},
                        {"residual", p.residual},
                        {"singular_value_ratio", p.singular_value_ratio},
                        {"rank", p.rank}});
  }
  root["singular_points"] = std::move(singular);
  root["clusters"] = report.solutions.clusters;
  root["unresolved_clusters"] = report.solutions.unresolved_clusters;
  root["pruner"] = report.pruner;
  root["stats"] = StatsJson(report.summary);
  root["stats"]["total_time_s"] = report.total_time_s;
  root["strategy"] = {{"name", report.strategy}};
  if (report.strategy == "auto") {
    root["strategy"]["reason"] = report.strategy_reason;
    root["strategy"]["planner_boxes"] = report.planner_boxes;
    root["strategy"]["planner_time_s"] = report.planner_time_s;
    root["strategy"]["formulation_time_s"] = report.planner_formulation_time_s;
    root["strategy"]["rejected"] = report.planner_rejected;
  }
  if (report.two_phase()) {
    root["elimination"] = {{"variables", report.eliminated},
                           {"phase1_stats", StatsJson(report.reduced_summary)}};
  }
  if (!report.filter.empty()) {
    root["filter"] = report.filter;
    root["filter_stats"] = StatsJson(report.filter_summary);
  }
  if (report.assembly) AddAssembly(*report.assembly, &root);
  if (!report.parts.empty()) root["parts"] = PartsJson(report.parts);
  root["warnings"] = report.warnings;
  return root.dump(1);
}

Status WriteResultFile(const SolveReport& report, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return Status::Error(path + ": cannot open the file for writing");
  out << ResultJson(report) << '\n';
  out.close();
  if (!out) return Status::Error(path + ": write error");
  return Status::Ok();
}

}  // namespace constraint
