#ifndef CONSTRAINT_BENCH_FUZZ_FUZZ_CHECKS_H_
#define CONSTRAINT_BENCH_FUZZ_FUZZ_CHECKS_H_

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

// An error Status is a fine outcome of bad input, if its message is the one line the
// readers promise: it names the file first, and it is not an exception's text that a
// catch-all turned into a message (a library bug hidden as bad input). With
// FUZZ_PRINT_ERRORS set, every message is printed (to read a reproduced input's).
inline void CheckErrorMessage(const std::string& message, const std::string& path) {
  if (std::getenv("FUZZ_PRINT_ERRORS")) std::fprintf(stderr, "error: %s\n", message.c_str());
  if (message.rfind(path + ": ", 0) != 0) Finding("the error does not name the file", message);
  if (message.find('\n') != std::string::npos) Finding("the error is not one line", message);
  // What a reader's catch-all makes of an exception: the path, then its what(), whose tag
  // a message's echo of the input cannot produce (libFuzzer learns such strings from
  // this very comparison, and the only echo of a key there is an unknown field's).
  const std::string rest = message.substr(path.size() + 2);
  if ((rest.rfind("[json.exception.", 0) == 0 &&
       message.find(": unknown field (") == std::string::npos) ||
      rest == "std::bad_alloc") {
    Finding("an internal error as a message", message);
  }
}

}  // namespace constraint::fuzz

#endif  // CONSTRAINT_BENCH_FUZZ_FUZZ_CHECKS_H_
