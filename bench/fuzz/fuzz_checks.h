#ifndef CONSTRAINT_BENCH_FUZZ_FUZZ_CHECKS_H_
#define CONSTRAINT_BENCH_FUZZ_FUZZ_CHECKS_H_

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace constraint::fuzz {

// A finding: printed, then abort() so that libFuzzer keeps the input as a crash.
[[noreturn]] inline void Finding(std::string_view what, std::string_view message) {
  std::fprintf(stderr, "FINDING: %.*s: %.*s\n", static_cast<int>(what.size()), what.data(),
               static_cast<int>(message.size()), message.data());
  std::abort();
}

// Whether `text` begins as nlohmann::json's exceptions do: "[json.exception.<kind>.<id>] ".
inline bool IsJsonExceptionText(std::string_view text) {
  constexpr std::string_view kTag = "[json.exception.";
  if (text.substr(0, kTag.size()) != kTag) return false;
  size_t i = kTag.size();
  const size_t kind = i;
  while (i < text.size() && (std::islower(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;
  if (i == kind || i >= text.size() || text[i] != '.') return false;
  const size_t id = ++i;
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
  return i > id && text.substr(i, 2) == "] ";
}

// An error Status is a fine outcome of bad input, if its message is the one line the
// readers promise: it names the file first, and it is not an exception's text that a
// catch-all turned into a message (a library bug hidden as bad input). With
// FUZZ_PRINT_ERRORS set, every message is printed (to read a reproduced input's).
inline void CheckErrorMessage(const std::string& message, const std::string& path) {
  if (std::getenv("FUZZ_PRINT_ERRORS")) std::fprintf(stderr, "error: %s\n", message.c_str());
  if (message.rfind(path + ": ", 0) != 0) Finding("the error does not name the file", message);
  if (message.find('\n') != std::string::npos) Finding("the error is not one line", message);
  // What a reader's catch-all makes of an exception: the path, then its what(),
  // "[json.exception.type_error.302] …" (a key echoed there lacks the whole tag, which
  // libFuzzer does not learn from one comparison), or std::bad_alloc's.
  if (IsJsonExceptionText(message.substr(path.size() + 2)) ||
      message == path + ": std::bad_alloc") {
    Finding("an internal error as a message", message);
  }
}

}  // namespace constraint::fuzz

#endif  // CONSTRAINT_BENCH_FUZZ_FUZZ_CHECKS_H_
