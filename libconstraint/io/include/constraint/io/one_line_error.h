#ifndef CONSTRAINT_IO_ONE_LINE_ERROR_H_
#define CONSTRAINT_IO_ONE_LINE_ERROR_H_

#include <string>

#include "constraint/status.h"

namespace constraint {

/// An error Status whose message stays one line when it echoes a key or a name that
/// holds a line break (a JSON string may): each break is written as its escape. For the
/// readers, whose errors are one line naming the file, the item and the field.
inline Status OneLineError(const std::string& message) {
  std::string line;
  for (char c : message) {
    if (c == '\n') {
      line += "\\n";
    } else if (c == '\r') {
      line += "\\r";
    } else {
      line += c;
    }
  }
  return Status::Error(line);
}

}  // namespace constraint

#endif  // CONSTRAINT_IO_ONE_LINE_ERROR_H_
