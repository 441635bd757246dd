// App types <-> Fast DDS's generated C++ types, written once over the field lists in message_fields.hpp.
#pragma once

#include <fastcdr/exceptions/Exception.h>

#include <array>
#include <fastrtps/utils/fixed_size_string.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "dtrrt/transport/idl_headers_fastdds.h"
#include "dtrrt/transport/message_fields.hpp"

namespace dtrrt::transport::fast {

template <class T>
concept Scalar = std::is_arithmetic_v<T> || std::is_enum_v<T>;

// Struct overloads are declared first so the generic templates below find them.
// DTRRT_F_NAME_<pkg>_<T> (idl_headers_fastdds.h) names the generated type, in msg, srv or action.
#define DTRRT_F_TYPE(pkg, T) DTRRT_F_NAME_##pkg##_##T
#define DTRRT_DECLARE_F_(pkg, T)                                    \
  inline void toF(const msgs::pkg::T& a, DTRRT_F_TYPE(pkg, T) & f); \
  inline void fromF(const DTRRT_F_TYPE(pkg, T) & f, msgs::pkg::T & a);
DTRRT_MESSAGE_TYPES(DTRRT_DECLARE_F_)
#undef DTRRT_DECLARE_F_

// ---- app -> Fast
template <Scalar A, Scalar F>
void toF(const A& a, F& f) {
  f = static_cast<F>(a);
}
inline void toF(const std::string& a, std::string& f) {
  f = a;
}
template <std::size_t N>
void toF(const std::string& a, eprosima::fastrtps::fixed_string<N>& f) {
  f.assign(a.data(), a.size());  // bounds were checked before
}
template <class A, std::size_t N, class F>
void toF(const std::array<A, N>& a, std::array<F, N>& f) {
  for (std::size_t i = 0; i < N; ++i) toF(a[i], f[i]);
}
template <class A, class F>
void toF(const std::vector<A>& a, std::vector<F>& f) {
  if constexpr (std::is_same_v<A, F> && std::is_arithmetic_v<A>) {
    f = a;
  } else {
    f.resize(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) toF(a[i], f[i]);
  }
}

// ---- Fast -> app
template <Scalar F, Scalar A>
void fromF(const F& f, A& a) {
  a = static_cast<A>(f);
}
inline void fromF(const std::string& f, std::string& a) {
  a = f;
}
template <std::size_t N>
void fromF(const eprosima::fastrtps::fixed_string<N>& f, std::string& a) {
  a.assign(f.c_str(), f.size());
}
template <class F, std::size_t N, class A>
void fromF(const std::array<F, N>& f, std::array<A, N>& a) {
  for (std::size_t i = 0; i < N; ++i) fromF(f[i], a[i]);
}
template <class F, class A>
void fromF(const std::vector<F>& f, std::vector<A>& a) {
  if constexpr (std::is_same_v<A, F> && std::is_arithmetic_v<A>) {
    a = f;
  } else {
    a.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) fromF(f[i], a[i]);
  }
}

// ---- structs, one overload pair per message type
#define DTRRT_TO_F_FIELD_(name, bound) toF(a.name, f.name());
#define DTRRT_FROM_F_FIELD_(name, bound) fromF(f.name(), a.name);
#define DTRRT_DEFINE_F_(pkg, T)                                         \
  inline void toF(const msgs::pkg::T& a, DTRRT_F_TYPE(pkg, T) & f) {    \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_TO_F_FIELD_)                         \
  }                                                                     \
  inline void fromF(const DTRRT_F_TYPE(pkg, T) & f, msgs::pkg::T & a) { \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_FROM_F_FIELD_)                       \
  }
DTRRT_MESSAGE_TYPES(DTRRT_DEFINE_F_)
#undef DTRRT_DEFINE_F_
#undef DTRRT_TO_F_FIELD_
#undef DTRRT_FROM_F_FIELD_

// ---- Fast -> app, moving: the reader's sample is refilled on the next take, so its buffers can be stolen
// (saves a copy and an allocation per received map).
#define DTRRT_MOVE_F_DECL_(pkg, T) inline void moveF(DTRRT_F_TYPE(pkg, T) & f, msgs::pkg::T & a);
DTRRT_MESSAGE_TYPES(DTRRT_MOVE_F_DECL_)
#undef DTRRT_MOVE_F_DECL_
template <class F, class A>
void moveF(F& f, A& a) {
  if constexpr (std::is_same_v<F, std::vector<A>> || std::is_same_v<F, A>) {
    a = std::move(f);
  } else {
    fromF(f, a);
  }
}
template <class F, class A>
void moveF(std::vector<F>& f, std::vector<A>& a) {
  if constexpr (std::is_same_v<F, A>) {
    a = std::move(f);
  } else {
    a.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) moveF(f[i], a[i]);
  }
}
#define DTRRT_MOVE_F_FIELD_(name, bound) moveF(f.name(), a.name);
#define DTRRT_MOVE_F_DEF_(pkg, T)                                 \
  inline void moveF(DTRRT_F_TYPE(pkg, T) & f, msgs::pkg::T & a) { \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_MOVE_F_FIELD_)                 \
  }
DTRRT_MESSAGE_TYPES(DTRRT_MOVE_F_DEF_)
#undef DTRRT_MOVE_F_DEF_
#undef DTRRT_MOVE_F_FIELD_

// fastddsgen's deserialize catches only NotEnoughMemoryException. A sample with a bad encapsulation header
// throws BadParamException out of DataReader::take, and the node dies (std::terminate): found by
// fuzz/dds_fastdds, reproduced with a raw writer against Fast DDS 2.9.1. Such a sample is now dropped, as one
// that fails to deserialize.
template <class Generated>
class GuardedPubSub : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

// The generated type and its type support for each app type.
template <class A>
struct FType;
#define DTRRT_FTYPE_(pkg, T)                                  \
  template <>                                                 \
  struct FType<msgs::pkg::T> {                                \
    using type = DTRRT_F_TYPE(pkg, T);                        \
    using pubsub = GuardedPubSub<DTRRT_F_PUBSUB_##pkg##_##T>; \
  };
DTRRT_MESSAGE_TYPES(DTRRT_FTYPE_)
#undef DTRRT_FTYPE_

}  // namespace dtrrt::transport::fast
