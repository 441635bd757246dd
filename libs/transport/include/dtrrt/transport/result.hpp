// Status and Result: expected failures are values that carry a readable message, never exceptions.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace dtrrt::transport {

struct Error {
  std::string message;
};

// Success, or an error message.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error e) : error_(std::move(e.message)), failed_(true) {}  // NOLINT(google-explicit-constructor)
  static Status ok() { return {}; }
  bool isOk() const { return !failed_; }
  explicit operator bool() const { return isOk(); }
  const std::string& message() const { return error_; }

 private:
  std::string error_;
  bool failed_ = false;
};

// A value, or an error message.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Error e) : v_(std::move(e)) {}      // NOLINT(google-explicit-constructor)
  bool isOk() const { return v_.index() == 0; }
  explicit operator bool() const { return isOk(); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T& operator*() & { return value(); }
  T* operator->() { return &value(); }
  const std::string& message() const {
    static const std::string kNone;
    return isOk() ? kNone : std::get<1>(v_).message;
  }

 private:
  std::variant<T, Error> v_;
};

}  // namespace dtrrt::transport
