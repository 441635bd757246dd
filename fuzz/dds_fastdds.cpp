// libFuzzer target: raw CDR bytes through Fast DDS's generated deserializer (fastddsgen's PubSubType, as the
// DataReader calls it on take), the transport's conversion to the app type (libs/transport's moveF), and
// every node's checks (dds_consumers.cpp). The input's first byte picks the message type.
#include <cstring>

#include "dds_consumers.hpp"
#include "fastdds/convert.hpp"  // libs/transport/src: the conversion the Fast DDS backend applies
#include "quiet_protobuf.hpp"

namespace {

struct FastDds {
  template <class A>
  static bool decode(const std::uint8_t* bytes, std::size_t size, A& out) {
    using Traits = dtrrt::transport::fast::FType<A>;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
    if (size != 0) std::memcpy(payload.data, bytes, size);
    payload.length = static_cast<std::uint32_t>(size);
    static typename Traits::pubsub type;  // one per type, as a reader's type support
    typename Traits::type sample;
    // The transport's type support (GuardedPubSub) turns the fastcdr exceptions of a malformed sample into a
    // refusal, as the nodes' readers get it.
    if (!type.deserialize(&payload, &sample)) return false;
    dtrrt::transport::fast::moveF(sample, out);
    return true;
  }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dtrrt::fuzz::quietProtobuf();  // the bridge's Foxglove encoders
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtrrt::fuzz::dispatch<FastDds>(data, size);
  return 0;
}
