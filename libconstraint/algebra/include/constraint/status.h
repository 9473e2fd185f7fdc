#ifndef CONSTRAINT_STATUS_H_
#define CONSTRAINT_STATUS_H_

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace constraint {

/// What kind of outcome a Status is, so that a caller (the C API, a host) can act on it
/// without reading its message.
enum class StatusCode {
  kOk,                  ///< Success.
  kInvalidArgument,     ///< A bad name, field or value; a file that cannot be read.
  kNotFound,            ///< No such body, joint variable or mode.
  kFailedPrecondition,  ///< The call needs another state first (e.g. a solve before a drag).
  kCancelled,           ///< Stopped by a cancel request (CancelToken); nothing was changed.
  kInternal,            ///< A broken invariant: a bug.
};

/// Success, or a code and a one-line message for a recoverable error (a bad file, a bad
/// field, a cancelled solve). Copyable value type, in the manner of absl::Status.
class Status {
 public:
  static Status Ok() { return Status(); }
  /// An invalid argument (the most common error: bad input).
  static Status Error(std::string message) {
    return Status(StatusCode::kInvalidArgument, std::move(message));
  }
  /// @throws std::invalid_argument for StatusCode::kOk (an error needs an error code).
  static Status Error(StatusCode code, std::string message) {
    if (code == StatusCode::kOk) throw std::invalid_argument("Status::Error: kOk is not an error");
    return Status(code, std::move(message));
  }
  static Status NotFound(std::string message) {
    return Status(StatusCode::kNotFound, std::move(message));
  }
  /// The call needs another state first (StatusCode::kFailedPrecondition).
  static Status BadState(std::string message) {
    return Status(StatusCode::kFailedPrecondition, std::move(message));
  }
  static Status Cancelled(std::string message) {
    return Status(StatusCode::kCancelled, std::move(message));
  }
  static Status Internal(std::string message) {
    return Status(StatusCode::kInternal, std::move(message));
  }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  /// "" when ok().
  const std::string& message() const { return message_; }

 private:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

/// A value of type T, or the Status that explains why there is none.
template <typename T>
class StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)), status_(Status::Ok()) {}  // NOLINT
  StatusOr(Status status) : status_(std::move(status)) {                 // NOLINT
    if (status_.ok()) throw std::invalid_argument("StatusOr: an OK status carries no value");
  }

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  /// @pre ok().
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }
  const T& operator*() const { return *value_; }
  T& operator*() { return *value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace constraint

#endif  // CONSTRAINT_STATUS_H_
