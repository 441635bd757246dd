// The field list of every message type, generated from idl/ (message_lists.hpp, by idl/gen_messages.py), and
// what is written once over it: the type enum, DDS and ROS names, visitFields. Converters to each vendor's
// generated type, bound checks and test helpers use these lists, so a field is added in the IDL alone.
#pragma once

#include <cstddef>
#include <string_view>
#include <type_traits>

#include "dtrrt/transport/message_lists.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::msgs {

enum class MessageType {
#define DTRRT_ENUM_(pkg, T) pkg##_##T,
  DTRRT_MESSAGE_TYPES(DTRRT_ENUM_)
#undef DTRRT_ENUM_
};

// Defined for message types only.
template <class T>
struct MessageTraits;

#define DTRRT_TRAITS_(pkg, T)                                                    \
  template <>                                                                    \
  struct MessageTraits<pkg::T> {                                                 \
    static constexpr MessageType kType = MessageType::pkg##_##T;                 \
    static constexpr std::string_view kDdsTypeName = DTRRT_DDS_NAME_##pkg##_##T; \
    static constexpr std::string_view kRosName = DTRRT_ROS_NAME_##pkg##_##T;     \
  };
DTRRT_MESSAGE_TYPES(DTRRT_TRAITS_)
#undef DTRRT_TRAITS_

template <class T>
concept Message = requires {
  MessageTraits<std::remove_cvref_t<T>>::kType;
};

// visitFields(msg, v) calls v(name, field, bound) for every field, in IDL order.
#define DTRRT_VISIT_FIELD_(name, bound) v(#name, m.name, std::size_t{bound});
#define DTRRT_VISIT_(pkg, T)                     \
  template <class V>                             \
  void visitFields(const pkg::T& m, V&& v) {     \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_VISIT_FIELD_) \
  }                                              \
  template <class V>                             \
  void visitFields(pkg::T& m, V&& v) {           \
    DTRRT_FIELDS_##pkg##_##T(DTRRT_VISIT_FIELD_) \
  }
DTRRT_MESSAGE_TYPES(DTRRT_VISIT_)
#undef DTRRT_VISIT_
#undef DTRRT_VISIT_FIELD_

}  // namespace dtrrt::msgs
