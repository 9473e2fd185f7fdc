#include "plot_data.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "json_fields.h"

namespace constraint::cli {
namespace {

using nlohmann::json;
using namespace json_fields;

// One value per variable.
std::vector<double> Values(const json& j, size_t n, const std::string& where) {
  return Numbers(j, n, where, " (one per variable)");
}

PlotData Parse(const json& root, const std::string& source) {
  const std::string top = source + ": ";
  const std::string file = source + ":";
  if (!root.is_object()) Fail(source, "expected a JSON object at the top level (a result file of constraint solve --json)");
  PlotData data;
  data.source = source;
  if (root.contains("name") && root["name"].is_string()) data.name = root["name"].get<std::string>();

  const json& variables = Required(root, "variables", file);
  if (!variables.is_array() || variables.empty()) Fail(top + "variables", "expected a non-empty array of names");
  for (size_t i = 0; i < variables.size(); ++i) {
    data.variables.push_back(String(variables[i], fmt::format("{}variables[{}]", top, i)));
  }
  const size_t n = data.variables.size();

  if (root.contains("dimension")) {
    if (!root["dimension"].is_number_integer()) Fail(top + "dimension", "expected an integer, got " + TypeName(root["dimension"]));
    data.dimension = root["dimension"].get<int>();
  }

  if (root.contains("boxes")) {
    const json& boxes = root["boxes"];
    if (!boxes.is_array()) Fail(top + "boxes", "expected an array, got " + TypeName(boxes));
    for (size_t i = 0; i < boxes.size(); ++i) {
      const std::string where = fmt::format("{}boxes[{}]", top, i);
      const json& b = boxes[i];
      if (!b.is_object()) Fail(where, "expected an object, got " + TypeName(b));
      PlotBox box;
      box.lo = Values(Required(b, "lo", where), n, where + ".lo");
      box.hi = Values(Required(b, "hi", where), n, where + ".hi");
      for (size_t k = 0; k < n; ++k) {
        if (box.lo[k] > box.hi[k]) Fail(fmt::format("{}.lo[{}]", where, k), fmt::format("lo > hi ({} > {})", box.lo[k], box.hi[k]));
      }
      box.verified = BoolOr(b, "verified", where, false);
      box.certified = BoolOr(b, "certified", where, false);
      if (b.contains("component")) {
        if (!b["component"].is_number_integer()) Fail(where + ".component", "expected an integer, got " + TypeName(b["component"]));
        box.component = b["component"].get<int>();
      }
      data.boxes.push_back(std::move(box));
    }
  }

  if (root.contains("solutions")) {
    const json& solutions = root["solutions"];
    if (!solutions.is_array()) Fail(top + "solutions", "expected an array, got " + TypeName(solutions));
    for (size_t i = 0; i < solutions.size(); ++i) {
      const std::string where = fmt::format("{}solutions[{}]", top, i);
      const json& s = solutions[i];
      if (!s.is_object()) Fail(where, "expected an object, got " + TypeName(s));
      const json& joints = Required(s, "joints", where);
      if (!joints.is_object()) Fail(where + ".joints", "expected an object {name: value}, got " + TypeName(joints));
      PlotSolution solution;
      for (const std::string& name : data.variables) {
        const std::string at = where + ".joints." + name;
        if (!joints.contains(name)) Fail(at, "missing");
        solution.values.push_back(Number(joints[name], at));
      }
      solution.certified = BoolOr(s, "certified", where, false);
      data.solutions.push_back(std::move(solution));
    }
  }
  return data;
}

}  // namespace

StatusOr<PlotData> ParsePlotData(const std::string& text, const std::string& source) {
  return ParseJson(text, source, [&](const json& root) { return Parse(root, source); });
}

StatusOr<PlotData> ReadPlotData(const std::string& path) {
  StatusOr<std::string> text = ReadTextFile(path, "the result file");
  if (!text.ok()) return text.status();
  return ParsePlotData(*text, path);
}

bool IsAngleVariable(const std::string& name) {
  const size_t dot = name.rfind('.');
  const std::string last = dot == std::string::npos ? name : name.substr(dot + 1);
  return last.rfind("theta", 0) == 0;
}

}  // namespace constraint::cli
