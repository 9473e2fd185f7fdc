#include "constraint/io/result_file.h"

#include <fstream>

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
          {"initial_boxes", s.initial_boxes},     {"time_s", s.time_s},
          {"complete", s.complete()}};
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
      report.summary.complete() && (report.filter.empty() || report.filter_summary.complete());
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
  if (!report.filter.empty()) {
    root["filter"] = report.filter;
    root["filter_stats"] = StatsJson(report.filter_summary);
  }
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
