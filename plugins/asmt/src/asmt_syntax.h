// The syntax of an OndselSolver `.asmt` file, apart from what it means (asmt_mapping.cc):
// the indentation-structured text as a tree of items, and field access whose errors
// name the item and the field. Private to the plugin.
#ifndef CONSTRAINT_ASMT_SRC_ASMT_SYNTAX_H_
#define CONSTRAINT_ASMT_SRC_ASMT_SYNTAX_H_

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace constraint::asmt_internal {

// An error inside the reader, without the file's name; ParseAsmt turns it into a Status
// naming the file.
class AsmtError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws "where: problem (line N)" (without the line when `line` is 0).
[[noreturn]] void Fail(const std::string& where, const std::string& problem, int line);

// One line of the file and the lines indented one level deeper under it: an item
// ("Part") and its fields ("Name", "Position3D"), a field and its value rows.
struct Node {
  std::string text;  // without indentation and trailing blanks
  int line = 0;      // 1-based
  std::vector<Node> children;

  // The first child whose text is `key`, or null.
  const Node* Child(std::string_view key) const {
    for (const Node& c : children) {
      if (c.text == key) return &c;
    }
    return nullptr;
  }
};

// A file's syntax: its header checked, and the assembly's tree.
struct AsmtSyntax {
  Node assembly;      // "Assembly" and everything indented under it
  int last_line = 0;  // the number of the file's last non-blank line
};

// Splits `text` into items by its tab indentation. Checks the header ("OndselSolver" or
// "freeCAD: …", then "Assembly") and the indentation (one level at a time, at most 32
// deep); stops at the first item after the assembly (the TimeSeries). Throws AsmtError.
AsmtSyntax ParseAsmtSyntax(const std::string& text);

// Coordinates beyond this are corruption (products of them would overflow).
inline constexpr double kMaxCoordinate = 1e15;

// Field access; each throws AsmtError naming `where` and the field.
const Node& Field(const Node& item, std::string_view key, const std::string& where);  // the field
const Node& Value(const Node& field, const std::string& where);  // its first value row
std::string TextValue(const Node& item, std::string_view key, const std::string& where);
// The blank-separated numbers of a row, each finite and at most kMaxCoordinate in size.
std::vector<double> Numbers(const Node& row, const std::string& where);
std::vector<double> Row(const Node& row, size_t count, const std::string& where);  // exactly `count`
double NumberValue(const Node& item, std::string_view key, const std::string& where);

}  // namespace constraint::asmt_internal

#endif  // CONSTRAINT_ASMT_SRC_ASMT_SYNTAX_H_
