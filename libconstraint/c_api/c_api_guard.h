// The C API's exception guard, shared by its sources (constraint_c.cc, constraint_c_ik.cc):
// no C++ exception crosses the C interface (README, "Embedding in a CAD host"). Private:
// not installed.
#ifndef CONSTRAINT_C_API_C_API_GUARD_H_
#define CONSTRAINT_C_API_C_API_GUARD_H_

#include <exception>
#include <new>
#include <string>

#include "constraint_c.h"

namespace constraint::c_api {

// Runs `body` (which returns a constraint_status) and turns any exception it throws into
// CONSTRAINT_INTERNAL with a one-line message in *error.
template <typename F>
constraint_status CatchAll(std::string* error, F&& body) {
  try {
    return body();
  } catch (const std::bad_alloc&) {
    *error = "out of memory";
  } catch (const std::exception& e) {
    *error = std::string("internal error: ") + e.what();
  } catch (...) {
    *error = "internal error";
  }
  return CONSTRAINT_INTERNAL;
}

}  // namespace constraint::c_api

#endif  // CONSTRAINT_C_API_C_API_GUARD_H_
