#include "constraint/io/ik_files.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "json_fields.h"

namespace constraint {

using json_fields::Json;

namespace {

Eigen::Matrix4d ReadTarget(const Json& t, const std::string& where) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (t.is_array()) {
    if (t.size() != 4) json_fields::Fail(where, "expected 4 rows of 4 numbers, got " + std::to_string(t.size()) + " rows");
    for (int r = 0; r < 4; ++r) {
      const std::vector<double> row = json_fields::Numbers(t[static_cast<size_t>(r)], 4, where + "[" + std::to_string(r) + "]");
      for (int c = 0; c < 4; ++c) m(r, c) = row[static_cast<size_t>(c)];
    }
    const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
    const double defect = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (defect > 1e-9 || rot.determinant() < 0) {
      json_fields::Fail(where, "the rotation is not orthonormal (off by " + std::to_string(defect) + ")");
    }
    if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1) {
      json_fields::Fail(where + "[3]", "the last row must be 0 0 0 1");
    }
    return m;
  }
  if (!t.is_object()) json_fields::Fail(where, "expected a 4x4 array or {position, quaternion}, got " + json_fields::TypeName(t));
  json_fields::CheckKeys(t, where, {"position", "quaternion"});
  const std::vector<double> p = json_fields::Numbers(json_fields::Required(t, "position", where), 3, json_fields::Member(where, "position"));
  const std::vector<double> q = json_fields::Numbers(json_fields::Required(t, "quaternion", where), 4, json_fields::Member(where, "quaternion"));
  Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
  if (!(quaternion.norm() > 1e-12)) json_fields::Fail(json_fields::Member(where, "quaternion"), "zero");
  quaternion.normalize();
  m.topLeftCorner<3, 3>() = quaternion.toRotationMatrix();
  m.topRightCorner<3, 1>() << p[0], p[1], p[2];
  return m;
}

}  // namespace

StatusOr<std::vector<Eigen::Matrix4d>> ParseTargets(const std::string& text, const std::string& path) {
  return json_fields::ParseJson(text, path, [&](const Json& root) {
    const std::string top = path + ":";
    if (!root.is_object()) json_fields::Fail(path, "expected a JSON object");
    json_fields::CheckKeys(root, top, {"format", "targets", "name", "description"});
    const std::string format = json_fields::String(json_fields::Required(root, "format", top), json_fields::Member(top, "format"));
    if (format != kTargetsFormat) {
      json_fields::Fail(json_fields::Member(top, "format"), "expected \"" + std::string(kTargetsFormat) + "\", got \"" + format + "\"");
    }
    const Json& list = json_fields::Required(root, "targets", top);
    if (!list.is_array()) json_fields::Fail(json_fields::Member(top, "targets"), "expected an array, got " + json_fields::TypeName(list));
    std::vector<Eigen::Matrix4d> targets;
    for (size_t i = 0; i < list.size(); ++i) {
      targets.push_back(ReadTarget(list[i], path + ": targets[" + std::to_string(i) + "]"));
    }
    return targets;
  });
}

StatusOr<std::vector<Eigen::Matrix4d>> ReadTargetsFile(const std::string& path) {
  StatusOr<std::string> text = json_fields::ReadTextFile(path, "the targets file");
  if (!text.ok()) return text.status();
  return ParseTargets(*text, path);
}

std::string IkResultsJson(const IkSolver& solver, const std::vector<StatusOr<IkResult>>& results,
                          double time_s, int threads) {
  const std::vector<std::string> names = solver.variable_names();
  Json out;
  out["format"] = kIkResultFormat;
  out["variables"] = names;
  out["plan"] = solver.plan();
  Json targets = Json::array();
  size_t solved = 0, unreachable = 0;
  for (const StatusOr<IkResult>& r : results) {
    Json t;
    if (!r.ok()) {
      t["error"] = r.status().message();
      targets.push_back(std::move(t));
      continue;
    }
    ++solved;
    unreachable += r->unreachable;
    Json solutions = Json::array();
    for (const IkSolution& s : r->solutions) {
      Json joints;
      for (size_t k = 0; k < names.size() && k < s.joints.size(); ++k) joints[names[k]] = s.joints[k];
      solutions.push_back({{"joints", joints}, {"certified", s.certified}, {"residual", s.residual}});
    }
    t["solutions"] = std::move(solutions);
    t["reachable"] = r->reachable();
    t["unreachable_proven"] = r->unreachable;
    t["complete"] = r->complete;
    t["unresolved_clusters"] = r->unresolved_clusters;
    t["self_motion_components"] = r->self_motion_components;
    t["boxes"] = r->boxes;
    t["time_s"] = r->time_s;
    targets.push_back(std::move(t));
  }
  out["targets"] = std::move(targets);
  out["stats"] = {{"time_s", time_s}, {"targets", results.size()}, {"solved", solved},
                  {"unreachable", unreachable}, {"threads", threads}};
  return out.dump(1);
}

Status WriteIkResultsFile(const IkSolver& solver, const std::vector<StatusOr<IkResult>>& results,
                          double time_s, int threads, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) return Status::Error(path + ": cannot open the result file for writing (" + std::strerror(errno) + ")");
  f << IkResultsJson(solver, results, time_s, threads) << "\n";
  if (!f) return Status::Error(path + ": cannot write the result file");
  return Status::Ok();
}

}  // namespace constraint
