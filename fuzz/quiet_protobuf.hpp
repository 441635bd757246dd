// Protobuf logs an ERROR line for every string field with invalid UTF-8 that it parses or serializes: for a
// fuzzer, millions of lines (a quarter of a gigabyte in three minutes) and nothing worth reading.
#pragma once

#include <google/protobuf/stubs/logging.h>

namespace dtrrt::fuzz {

inline void quietProtobuf() {
  google::protobuf::SetLogHandler(nullptr);  // nullptr discards
}

}  // namespace dtrrt::fuzz
