// App types <-> Cyclone's generated C types, written once over the field lists in message_fields.hpp.
#pragma once

#include <array>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "dtrrt/transport/idl_headers_cyclonedds.h"
#include "dtrrt/transport/message_fields.hpp"

namespace dtrrt::transport::cyclone {

// Memory for the C sample of one write; freed when the write has returned (dds_write serializes first).
class Arena {
 public:
  template <class E>
  E* alloc(std::size_t n) {
    void* p = std::calloc(n == 0 ? 1 : n, sizeof(E));
    if (p == nullptr) throw std::bad_alloc();
    blocks_.emplace_back(p, &std::free);
    return static_cast<E*>(p);
  }

 private:
  std::vector<std::unique_ptr<void, void (*)(void*)>> blocks_;
};

template <class S>
concept CSequence = requires(S s) {
  s._maximum;
  s._length;
  s._buffer;
  s._release;
};

template <class T>
concept Scalar = std::is_arithmetic_v<T> || std::is_enum_v<T>;

// Struct overloads are declared first so the generic templates below find them.
// DTRRT_C_NAME_<pkg>_<T> (idl_headers_cyclonedds.h) names the generated type, in msg, srv or action.
#define DTRRT_C_TYPE(pkg, T) DTRRT_C_NAME_##pkg##_##T
#define DTRRT_DECLARE_C_(pkg, T)                                                   \
  inline void toC(const msgs::pkg::T& a, DTRRT_C_TYPE(pkg, T) & c, Arena & arena); \
  inline void fromC(const DTRRT_C_TYPE(pkg, T) & c, msgs::pkg::T & a);
DTRRT_MESSAGE_TYPES(DTRRT_DECLARE_C_)
#undef DTRRT_DECLARE_C_

// ---- app -> C
template <Scalar A, Scalar C>
void toC(const A& a, C& c, Arena&) {
  c = static_cast<C>(a);
}
template <std::size_t N>
void toC(const std::string& a, char (&c)[N], Arena&) {
  const auto n = std::min(a.size(), N - 1);  // bounds were checked before
  std::memcpy(c, a.data(), n);
  c[n] = '\0';
}
inline void toC(const std::string& a, char*& c, Arena& arena) {
  c = arena.alloc<char>(a.size() + 1);
  std::memcpy(c, a.data(), a.size());
}
template <class A, std::size_t N, class C>
void toC(const std::array<A, N>& a, C (&c)[N], Arena& arena) {
  for (std::size_t i = 0; i < N; ++i) toC(a[i], c[i], arena);
}
template <class A, CSequence S>
void toC(const std::vector<A>& a, S& s, Arena& arena) {
  using E = std::remove_pointer_t<decltype(s._buffer)>;
  const auto n = static_cast<uint32_t>(a.size());
  if constexpr (std::is_same_v<A, E> && std::is_arithmetic_v<A>) {
    // No copy: the writer only reads the buffer, and it does so before dds_write returns.
    s._buffer = const_cast<E*>(a.data());
  } else {
    s._buffer = arena.alloc<E>(n);
    for (uint32_t i = 0; i < n; ++i) toC(a[i], s._buffer[i], arena);
  }
  s._length = s._maximum = n;
  s._release = false;
}

// ---- C -> app
template <Scalar C, Scalar A>
void fromC(const C& c, A& a) {
  a = static_cast<A>(c);
}
template <std::size_t N>
void fromC(const char (&c)[N], std::string& a) {
  a.assign(c, strnlen(c, N));
}
inline void fromC(const char* c, std::string& a) {
  if (c == nullptr)
    a.clear();
  else
    a.assign(c);
}
template <class C, std::size_t N, class A>
void fromC(const C (&c)[N], std::array<A, N>& a) {
  for (std::size_t i = 0; i < N; ++i) fromC(c[i], a[i]);
}
template <CSequence S, class A>
void fromC(const S& s, std::vector<A>& a) {
  using E = std::remove_pointer_t<decltype(s._buffer)>;
  if constexpr (std::is_same_v<A, E> && std::is_arithmetic_v<A>) {
    a.assign(s._buffer, s._buffer + s._length);
  } else {
    a.resize(s._length);
    for (uint32_t i = 0; i < s._length; ++i) fromC(s._buffer[i], a[i]);
  }
}

// ---- structs, one overload pair per message type
#define DTRRT_TO_C_FIELD_(name, bound) toC(a.name, c.name, arena);
#define DTRRT_FROM_C_FIELD_(name, bound) fromC(c.name, a.name);
#define DTRRT_DEFINE_C_(pkg, T)                                                     \
  inline void toC(const msgs::pkg::T& a, DTRRT_C_TYPE(pkg, T) & c, Arena & arena) { \
    (void)arena;                                                                    \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_TO_C_FIELD_)                                     \
  }                                                                                 \
  inline void fromC(const DTRRT_C_TYPE(pkg, T) & c, msgs::pkg::T & a) {             \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_FROM_C_FIELD_)                                   \
  }
DTRRT_MESSAGE_TYPES(DTRRT_DEFINE_C_)
#undef DTRRT_DEFINE_C_
#undef DTRRT_TO_C_FIELD_
#undef DTRRT_FROM_C_FIELD_

// The C type and topic descriptor of each app type.
template <class A>
struct CType;
#define DTRRT_CTYPE_(pkg, T)                                                                \
  template <>                                                                               \
  struct CType<msgs::pkg::T> {                                                              \
    using type = DTRRT_C_TYPE(pkg, T);                                                      \
    static const dds_topic_descriptor_t* descriptor() { return &DTRRT_C_DESC_##pkg##_##T; } \
  };
DTRRT_MESSAGE_TYPES(DTRRT_CTYPE_)
#undef DTRRT_CTYPE_

}  // namespace dtrrt::transport::cyclone
