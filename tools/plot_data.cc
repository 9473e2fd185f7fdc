#include "plot_data.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace constraint::cli {
namespace {

using nlohmann::json;

// A parse failure carrying its one-line message; caught at the file boundary.
struct ParseError {
  std::string message;
};

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw ParseError{where + ": " + what};
}

std::string TypeName(const json& j) { return j.is_null() ? "null" : j.type_name(); }

const json& Field(const json& object, const char* key, const std::string& where) {
  if (!object.contains(key)) Fail(where + key, "missing");
  return object[key];
}

std::vector<double> Numbers(const json& j, size_t n, const std::string& where) {
  if (!j.is_array() || j.size() != n) {
    Fail(where, fmt::format("expected an array of {} numbers (one per variable), got {}", n,
                            j.is_array() ? fmt::format("{} entries", j.size()) : TypeName(j)));
  }
  std::vector<double> values;
  for (size_t i = 0; i < n; ++i) {
    if (!j[i].is_number()) Fail(fmt::format("{}[{}]", where, i), "expected a number, got " + TypeName(j[i]));
    values.push_back(j[i].get<double>());
    if (!std::isfinite(values.back())) Fail(fmt::format("{}[{}]", where, i), "expected a finite number");
  }
  return values;
}

bool BoolOr(const json& object, const char* key, const std::string& where) {
  if (!object.contains(key)) return false;
  if (!object[key].is_boolean()) Fail(where + "." + key, "expected true or false, got " + TypeName(object[key]));
  return object[key].get<bool>();
}

PlotData Parse(const json& root, const std::string& source) {
  const std::string top = source + ": ";
  if (!root.is_object()) Fail(source, "expected a JSON object at the top level (a result file of constraint solve --json)");
  PlotData data;
  data.source = source;
  if (root.contains("name") && root["name"].is_string()) data.name = root["name"].get<std::string>();

  const json& variables = Field(root, "variables", top);
  if (!variables.is_array() || variables.empty()) Fail(top + "variables", "expected a non-empty array of names");
  for (size_t i = 0; i < variables.size(); ++i) {
    if (!variables[i].is_string()) Fail(fmt::format("{}variables[{}]", top, i), "expected a string, got " + TypeName(variables[i]));
    data.variables.push_back(variables[i].get<std::string>());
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
      box.lo = Numbers(Field(b, "lo", where + "."), n, where + ".lo");
      box.hi = Numbers(Field(b, "hi", where + "."), n, where + ".hi");
      for (size_t k = 0; k < n; ++k) {
        if (box.lo[k] > box.hi[k]) Fail(fmt::format("{}.lo[{}]", where, k), fmt::format("lo > hi ({} > {})", box.lo[k], box.hi[k]));
      }
      box.verified = BoolOr(b, "verified", where);
      box.certified = BoolOr(b, "certified", where);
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
      const json& joints = Field(s, "joints", where + ".");
      if (!joints.is_object()) Fail(where + ".joints", "expected an object {name: value}, got " + TypeName(joints));
      PlotSolution solution;
      for (const std::string& name : data.variables) {
        const std::string at = where + ".joints." + name;
        if (!joints.contains(name)) Fail(at, "missing");
        const json& v = joints[name];
        if (!v.is_number() || !std::isfinite(v.get<double>())) Fail(at, "expected a finite number, got " + TypeName(v));
        solution.values.push_back(v.get<double>());
      }
      solution.certified = BoolOr(s, "certified", where);
      data.solutions.push_back(std::move(solution));
    }
  }
  return data;
}

}  // namespace

StatusOr<PlotData> ParsePlotData(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {
    std::string what = e.what();
    if (auto p = what.find("] "); what.rfind("[json.exception.", 0) == 0 && p != std::string::npos) {
      what = what.substr(p + 2);
    }
    return Status::Error(source + ": malformed JSON: " + what);
  }
  try {
    return Parse(root, source);
  } catch (const ParseError& e) {
    return Status::Error(e.message);
  } catch (const json::exception& e) {
    return Status::Error(source + ": " + e.what());
  }
}

StatusOr<PlotData> ReadPlotData(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Status::Error(path + ": cannot read the result file: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot read the result file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": cannot read the result file: read error");
  return ParsePlotData(text.str(), path);
}

bool IsAngleVariable(const std::string& name) {
  const size_t dot = name.rfind('.');
  const std::string last = dot == std::string::npos ? name : name.substr(dot + 1);
  return last.rfind("theta", 0) == 0;
}

}  // namespace constraint::cli
