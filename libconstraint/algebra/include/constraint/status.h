#ifndef CONSTRAINT_STATUS_H_
#define CONSTRAINT_STATUS_H_

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace constraint {

/// Success, or a one-line message for a recoverable error (a bad file, a bad field).
/// Copyable value type, in the manner of absl::Status.
class Status {
 public:
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !message_.has_value(); }
  const std::string& message() const {
    static const std::string kEmpty;
    return message_ ? *message_ : kEmpty;
  }

 private:
  Status() = default;
  explicit Status(std::string message) : message_(std::move(message)) {}
  std::optional<std::string> message_;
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
