// Checks every bounded string and sequence of a message against its IDL bound, before anything is sent.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "dtrrt/transport/message_fields.hpp"

namespace dtrrt::transport::detail {

template <class T>
struct IsVector : std::false_type {};
template <class E, class A>
struct IsVector<std::vector<E, A>> : std::true_type {};

// True when T holds a bounded field somewhere, so that long sequences of plain structs are not walked.
template <class T>
bool hasBoundedFields() {
  if constexpr (msgs::Message<T>) {
    static const bool kHas = [] {
      bool has = false;
      T sample{};
      msgs::visitFields(sample, [&](std::string_view, auto& field, std::size_t bound) {
        using F = std::remove_cvref_t<decltype(field)>;
        if (bound != 0) has = true;
        if constexpr (msgs::Message<F>) has = has || hasBoundedFields<F>();
        if constexpr (IsVector<F>::value) has = has || hasBoundedFields<typename F::value_type>();
      });
      return has;
    }();
    return kHas;
  } else {
    return false;
  }
}

class BoundChecker {
 public:
  explicit BoundChecker(std::string root) : path_(std::move(root)) {}
  const std::string& error() const { return error_; }

  template <class F>
  void operator()(std::string_view name, const F& field, std::size_t bound) {
    if (!error_.empty()) return;
    const auto len = path_.size();
    path_.append(".").append(name);
    check(field, bound);
    path_.resize(len);
  }

  template <class F>
  void check(const F& field, std::size_t bound) {
    if constexpr (msgs::Message<F>) {
      msgs::visitFields(field, *this);
    } else if constexpr (std::is_same_v<F, std::string>) {
      if (bound != 0 && field.size() > bound)
        fail(std::to_string(field.size()) + " characters, more than its bound of " + std::to_string(bound));
    } else if constexpr (IsVector<F>::value) {
      if (bound != 0 && field.size() > bound) {
        fail(std::to_string(field.size()) + " elements, more than its bound of " + std::to_string(bound));
        return;
      }
      using E = typename F::value_type;
      if constexpr (msgs::Message<E>) {
        if (!hasBoundedFields<E>()) return;
        for (std::size_t i = 0; i < field.size() && error_.empty(); ++i) {
          const auto len = path_.size();
          path_.append("[").append(std::to_string(i)).append("]");
          msgs::visitFields(field[i], *this);
          path_.resize(len);
        }
      }
    }
  }

 private:
  void fail(const std::string& what) { error_ = path_ + " has " + what; }
  std::string path_;
  std::string error_;
};

// Empty when msg fits its bounds, else e.g. "nav_msgs/msg/Path.poses has 70000 elements, more than its bound
// of 65536".
template <msgs::Message T>
std::string checkBounds(const T& msg) {
  BoundChecker checker{std::string(msgs::MessageTraits<T>::kRosName)};
  checker.check(msg, 0);
  return checker.error();
}

}  // namespace dtrrt::transport::detail
