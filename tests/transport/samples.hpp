// Seeded sample messages filled through the field lists, and a field-by-field comparison that names the first
// difference. Both peers of a test build the same sample from the same seed.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "dtrrt/transport/message_fields.hpp"

namespace dtrrt::testing {

template <class T>
struct IsVector : std::false_type {};
template <class E>
struct IsVector<std::vector<E>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class E, std::size_t N>
struct IsArray<std::array<E, N>> : std::true_type {};

class Filler {
 public:
  explicit Filler(uint64_t seed) : rng_(seed) {}

  template <class F>
  void operator()(std::string_view, F& field, std::size_t bound) {
    fill(field, bound);
  }

  template <class F>
  void fill(F& f, std::size_t bound) {
    if constexpr (msgs::Message<F>) {
      msgs::visitFields(f, *this);
    } else if constexpr (std::is_same_v<F, bool>) {
      f = (rng_() & 1U) != 0;
    } else if constexpr (std::is_enum_v<F>) {
      f = static_cast<F>(rng_() % 10);
    } else if constexpr (std::is_integral_v<F>) {
      f = static_cast<F>(rng_());  // whole range, negative values included
    } else if constexpr (std::is_floating_point_v<F>) {
      f = static_cast<F>(std::uniform_real_distribution<double>(-1000.0, 1000.0)(rng_));
    } else if constexpr (std::is_same_v<F, std::string>) {
      // Every fourth string is exactly at its bound, to catch off-by-one truncation.
      std::size_t n = (bound != 0 && rng_() % 4 == 0) ? bound : 1 + rng_() % 40;
      if (bound != 0) n = std::min(n, bound);
      f.resize(n);
      for (auto& c : f) c = kChars[rng_() % (sizeof(kChars) - 1)];
    } else if constexpr (IsArray<F>::value) {
      for (auto& e : f) fill(e, 0);
    } else if constexpr (IsVector<F>::value) {
      using E = typename F::value_type;
      std::size_t n = msgs::Message<E> ? 1 + rng_() % 4 : 1 + rng_() % 64;
      if (bound != 0) n = std::min(n, bound);
      f.resize(n);
      for (auto& e : f) fill(e, 0);
    }
  }

 private:
  static constexpr char kChars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_/";
  std::mt19937_64 rng_;
};

template <msgs::Message T>
T makeSample(uint64_t seed) {
  T msg{};
  Filler filler(seed);
  filler.fill(msg, 0);
  return msg;
}

// ---- comparison: "" when equal, else the path of the first differing field
template <class F>
void diffField(const std::string& path, const F& a, const F& b, std::string& out);

#define DTRRT_DIFF_FIELD_(name, bound) \
  if (out.empty()) diffField(path + "." #name, a.name, b.name, out);
#define DTRRT_DIFF_DECL_(pkg, T)                                                                 \
  inline void diffMessage(const std::string& path, const msgs::pkg::T& a, const msgs::pkg::T& b, \
                          std::string& out);
DTRRT_MESSAGE_TYPES(DTRRT_DIFF_DECL_)
#define DTRRT_DIFF_DEF_(pkg, T)                                                                  \
  inline void diffMessage(const std::string& path, const msgs::pkg::T& a, const msgs::pkg::T& b, \
                          std::string& out) {                                                    \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_DIFF_FIELD_)                                                  \
  }

template <class F>
void diffField(const std::string& path, const F& a, const F& b, std::string& out) {
  if constexpr (msgs::Message<F>) {
    diffMessage(path, a, b, out);
  } else if constexpr (IsVector<F>::value || IsArray<F>::value) {
    if (a.size() != b.size()) {
      out = path + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " elements";
      return;
    }
    for (std::size_t i = 0; i < a.size() && out.empty(); ++i)
      diffField(path + "[" + std::to_string(i) + "]", a[i], b[i], out);
  } else if (!(a == b)) {
    if constexpr (std::is_same_v<F, std::string>) {
      out = path + ": '" + a + "' vs '" + b + "'";
    } else if constexpr (std::is_enum_v<F>) {
      out = path + ": " + std::to_string(static_cast<int>(a)) + " vs " + std::to_string(static_cast<int>(b));
    } else {
      out = path + ": " + std::to_string(a) + " vs " + std::to_string(b);
    }
  }
}

DTRRT_MESSAGE_TYPES(DTRRT_DIFF_DEF_)
#undef DTRRT_DIFF_DEF_
#undef DTRRT_DIFF_DECL_
#undef DTRRT_DIFF_FIELD_

template <msgs::Message T>
std::string firstDifference(const T& expected, const T& got) {
  std::string out;
  diffMessage(std::string(msgs::MessageTraits<T>::kRosName), expected, got, out);
  return out;
}

}  // namespace dtrrt::testing
