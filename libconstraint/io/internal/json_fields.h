// The readers' JSON field access, written once for the mechanism file (io), the STEP
// joints file (plugins/step) and the result file that `constraint plot` reads (tools):
// each reads one typed field or fails with one line naming the file, the item and the
// field ("f.json: joints[1] (B).range[0]: expected a number, got string").
//
// Private: the header-only CMake target constraint_json_fields, linked PRIVATE and
// BUILD_INTERFACE only; neither installed nor exported.
#ifndef CONSTRAINT_IO_INTERNAL_JSON_FIELDS_H_
#define CONSTRAINT_IO_INTERNAL_JSON_FIELDS_H_

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "constraint/io/one_line_error.h"
#include "constraint/status.h"

namespace constraint::json_fields {

using Json = nlohmann::json;

// A reader's error with its one-line message "where: what"; Guarded turns it into a
// Status at the file boundary.
struct FieldError {
  std::string message;
};

[[noreturn]] inline void Fail(const std::string& where, const std::string& what) {
  throw FieldError{where + ": " + what};
}

inline std::string TypeName(const Json& j) { return j.type_name(); }  // "null", "string", …

// The field `key` of the item at `where`: "f.json: key" at the top level (`where` is the
// file's name and a colon, "f.json:"), "f.json: item.key" below it.
inline std::string Member(const std::string& where, std::string_view key) {
  return !where.empty() && where.back() == ':' ? where + " " + std::string(key)
                                               : where + "." + std::string(key);
}

// object[key], or "where.key: missing".
inline const Json& Required(const Json& object, const char* key, const std::string& where) {
  if (!object.contains(key)) Fail(Member(where, key), "missing");
  return object[key];
}

// Refuses a key of `object` that is not one of `known`, listing those in the order given.
inline void CheckKeys(const Json& object, const std::string& where,
                      std::initializer_list<std::string_view> known) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool found = false;
    for (std::string_view k : known) found = found || it.key() == k;
    if (found) continue;
    std::string list;
    for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    Fail(Member(where, it.key()), "unknown field (expected one of: " + list + ")");
  }
}

inline double Number(const Json& j, const std::string& where) {
  if (!j.is_number()) Fail(where, "expected a number, got " + TypeName(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) Fail(where, "expected a finite number");
  return x;
}

inline double NumberOr(const Json& object, const char* key, const std::string& where, double fallback) {
  return object.contains(key) ? Number(object[key], Member(where, key)) : fallback;
}

// An array of exactly `n` finite numbers; `note` follows the count in the message
// (" (one per variable)").
inline std::vector<double> Numbers(const Json& j, size_t n, const std::string& where,
                                   std::string_view note = "") {
  if (!j.is_array() || j.size() != n) {
    Fail(where, "expected an array of " + std::to_string(n) + " numbers" + std::string(note) + ", got " +
                    (j.is_array() ? std::to_string(j.size()) + " entries" : TypeName(j)));
  }
  std::vector<double> values;
  for (size_t i = 0; i < n; ++i) values.push_back(Number(j[i], where + "[" + std::to_string(i) + "]"));
  return values;
}

inline bool Bool(const Json& j, const std::string& where) {
  if (!j.is_boolean()) Fail(where, "expected true or false, got " + TypeName(j));
  return j.get<bool>();
}

inline bool BoolOr(const Json& object, const char* key, const std::string& where, bool fallback) {
  return object.contains(key) ? Bool(object[key], Member(where, key)) : fallback;
}

inline std::string String(const Json& j, const std::string& where) {
  if (!j.is_string()) Fail(where, "expected a string, got " + TypeName(j));
  return j.get<std::string>();
}

// A parser's exception as text for a message: without the library's
// "[json.exception.parse_error.101] " tag; a number that overflows a double (1e999,
// out_of_range.406) says so.
inline std::string JsonErrorText(const Json::exception& e) {
  std::string what = e.what();
  if (auto p = what.find("] "); what.rfind("[json.exception.", 0) == 0 && p != std::string::npos) {
    what = what.substr(p + 2);
  }
  if (e.id == 406) what += " (not a finite number)";
  return what;
}

// read(), with a FieldError as its one-line message and any other exception as one
// line naming `source`.
template <typename Read>
auto Guarded(const std::string& source, Read&& read) -> StatusOr<decltype(read())> {
  try {
    return read();
  } catch (const FieldError& e) {
    return OneLineError(e.message);
  } catch (const std::exception& e) {
    return OneLineError(source + ": " + e.what());
  }
}

// parse(root) of the JSON document `text`, as Guarded. A syntax error (or a number that
// overflows a double) is "source: malformed JSON: …", or the line `syntax_error` makes.
template <typename Parse>
auto ParseJson(const std::string& text, const std::string& source, Parse&& parse,
               const std::function<std::string(const Json::exception&)>& syntax_error = {})
    -> StatusOr<decltype(parse(std::declval<const Json&>()))> {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {
    return OneLineError(syntax_error ? syntax_error(e) : source + ": malformed JSON: " + JsonErrorText(e));
  }
  return Guarded(source, [&] { return parse(static_cast<const Json&>(root)); });
}

// The text of the file at `path`; an error names it and what it should be ("the
// result file"): a directory, a file that cannot be opened (with the system's reason),
// a read error.
inline StatusOr<std::string> ReadTextFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Status::Error(path + ": cannot read " + what + ": is a directory");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    return Status::Error(path + ": cannot open " + what + " for reading" +
                         (error != 0 ? std::string(" (") + std::strerror(error) + ")" : ""));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": cannot read " + what + ": read error");
  return std::move(text).str();
}

}  // namespace constraint::json_fields

#endif  // CONSTRAINT_IO_INTERNAL_JSON_FIELDS_H_
