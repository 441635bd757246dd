// The one return shape of everything that can fail on input it was given: a value, or an Error that says
// what was wrong (naming the field, key or file). Expected failures are values, never exceptions.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace dtrrt {

struct Error {
  std::string message;
};

template <class T = void>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}      // NOLINT(google-explicit-constructor): a return value
  Expected(Error e) : error_(std::move(e.message)) {}  // NOLINT(google-explicit-constructor)
  static Expected failure(std::string message) { return Error{std::move(message)}; }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T& operator*() const& { return *value_; }
  T& operator*() & { return *value_; }
  const T* operator->() const { return &*value_; }
  T* operator->() { return &*value_; }
  /// What was wrong; empty when ok().
  const std::string& error() const { return error_; }

 private:
  std::optional<T> value_;
  std::string error_;
};

/// Success or an Error: what a function that only checks or acts returns.
template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Error e) : error_(std::move(e.message)), failed_(true) {}  // NOLINT(google-explicit-constructor)
  static Expected failure(std::string message) { return Error{std::move(message)}; }

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const std::string& error() const { return error_; }

 private:
  std::string error_;
  bool failed_ = false;
};

/// Success, for Expected<void>.
inline Expected<void> success() {
  return {};
}

/// Problems collected one by one ("a; b"): success when there are none.
inline Expected<void> failIfAny(std::string problems) {
  if (problems.empty()) return {};
  return Error{std::move(problems)};
}

}  // namespace dtrrt
