#pragma once
// A value or a readable error: the return shape of everything that reads files or validates input.
#include <optional>
#include <string>
#include <utility>

namespace dtrrt::core {

template <typename T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor): value-like
  static Expected failure(std::string error) {
    Expected e;
    e.error_ = std::move(error);
    return e;
  }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return *value_; }
  T& value() & { return *value_; }
  T&& value() && { return std::move(*value_); }
  const T& operator*() const { return *value_; }
  const T* operator->() const { return &*value_; }
  const std::string& error() const { return error_; }

 private:
  Expected() = default;
  std::optional<T> value_;
  std::string error_;
};

}  // namespace dtrrt::core
