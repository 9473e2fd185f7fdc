// The syntax of an .asmt file: its lines into a tree of items by their indentation, the
// header, and field access (asmt_syntax.h).
#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "asmt_syntax.h"

namespace constraint::asmt_internal {
namespace {

// Deeper indentation than any OndselSolver file uses is corruption (and would cost stack).
constexpr int kMaxDepth = 32;

struct Line {
  int depth;
  std::string text;
  int number;
};

std::string Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<Line> SplitLines(const std::string& text) {
  std::vector<Line> lines;
  size_t start = 0;
  int number = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++number;
    std::string_view raw(text.data() + start, end - start);
    int depth = 0;
    while (static_cast<size_t>(depth) < raw.size() && raw[static_cast<size_t>(depth)] == '\t') {
      ++depth;
    }
    std::string t = Trim(raw.substr(static_cast<size_t>(depth)));
    if (!t.empty()) lines.push_back({depth, std::move(t), number});
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

// Builds the subtree of lines[*i] (whose depth is `depth`) and advances *i past it.
Node BuildNode(const std::vector<Line>& lines, size_t* i, int depth) {
  Node node{lines[*i].text, lines[*i].number, {}};
  ++*i;
  while (*i < lines.size() && lines[*i].depth > depth) {
    if (lines[*i].depth != depth + 1) {
      Fail("structure",
           fmt::format("'{}' is indented {} levels under '{}' (one expected)", lines[*i].text,
                       lines[*i].depth - depth, node.text),
           lines[*i].number);
    }
    if (depth + 1 > kMaxDepth) Fail("structure", "indented too deep", lines[*i].number);
    node.children.push_back(BuildNode(lines, i, depth + 1));
  }
  return node;
}

}  // namespace

[[noreturn]] void Fail(const std::string& where, const std::string& problem, int line) {
  if (line > 0) throw AsmtError(fmt::format("{}: {} (line {})", where, problem, line));
  throw AsmtError(fmt::format("{}: {}", where, problem));
}

AsmtSyntax ParseAsmtSyntax(const std::string& text) {
  const std::vector<Line> lines = SplitLines(text);
  if (lines.empty()) Fail("header", "the file is empty", 0);
  if (lines[0].depth != 0 ||
      (lines[0].text != "OndselSolver" && lines[0].text.rfind("freeCAD:", 0) != 0)) {
    Fail("header",
         fmt::format("expected 'OndselSolver' or 'freeCAD: …' on the first line, got "
                     "'{}'; not an .asmt file",
                     lines[0].text.substr(0, 60)),
         lines[0].number);
  }
  if (lines.size() < 2 || lines[1].depth != 0 || lines[1].text != "Assembly") {
    Fail("header", "expected 'Assembly' on the second line",
         lines.size() < 2 ? 0 : lines[1].number);
  }
  size_t i = 1;
  AsmtSyntax syntax;
  syntax.assembly = BuildNode(lines, &i, 0);  // stops at TimeSeries (depth 0)
  syntax.last_line = lines.back().number;
  return syntax;
}

const Node& Field(const Node& item, std::string_view key, const std::string& where) {
  const Node* f = item.Child(key);
  if (!f) Fail(where, fmt::format("missing {}", key), item.line);
  return *f;
}

const Node& Value(const Node& field, const std::string& where) {
  if (field.children.empty())
    Fail(where, fmt::format("{}: missing its value", field.text), field.line);
  return field.children.front();
}

std::string TextValue(const Node& item, std::string_view key, const std::string& where) {
  return Value(Field(item, key, where), where).text;
}

std::vector<double> Numbers(const Node& row, const std::string& where) {
  std::vector<double> out;
  std::istringstream tokens(row.text);
  std::string token;
  while (tokens >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) {
      Fail(where, fmt::format("expected a number, got '{}'", token), row.line);
    }
    if (!std::isfinite(v) || std::abs(v) > kMaxCoordinate) {
      Fail(
          where,
          fmt::format("'{}' is not a finite number of at most {:g} in size", token, kMaxCoordinate),
          row.line);
    }
    out.push_back(v);
  }
  return out;
}

std::vector<double> Row(const Node& row, size_t count, const std::string& where) {
  std::vector<double> v = Numbers(row, where);
  if (v.size() != count) {
    Fail(where, fmt::format("expected {} numbers, got {}", count, v.size()), row.line);
  }
  return v;
}

double NumberValue(const Node& item, std::string_view key, const std::string& where) {
  const Node& f = Field(item, key, where);
  return Row(Value(f, where), 1, fmt::format("{}: {}", where, key))[0];
}
}  // namespace constraint::asmt_internal
