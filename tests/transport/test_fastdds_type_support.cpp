// The Fast DDS backend's type support drops a malformed sample instead of throwing through DataReader::take
// (which killed the reading node): the regression test of what fuzz/dds_fastdds found.
#include <gtest/gtest.h>

#include "fastdds/convert.hpp"  // libs/transport/src

namespace dtrrt::transport::fast {
namespace {

using Header = FType<msgs::std_msgs::Header>;

eprosima::fastrtps::rtps::SerializedPayload_t serializedHeader(Header::pubsub& type) {
  Header::type sample;
  sample.frame_id("map");
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return payload;
}

TEST(FastDdsTypeSupport, AGoodSampleStillDeserializes) {
  Header::pubsub type;
  auto payload = serializedHeader(type);
  Header::type out;
  ASSERT_TRUE(type.deserialize(&payload, &out));
  EXPECT_EQ(out.frame_id(), "map");
}

TEST(FastDdsTypeSupport, ABadEncapsulationHeaderIsRefusedNotThrown) {
  Header::pubsub type;
  auto payload = serializedHeader(type);
  payload.data[0] = 0xFF;  // no such encapsulation kind: fastcdr throws BadParamException
  payload.data[1] = 0xFF;
  Header::type out;
  bool ok = true;
  EXPECT_NO_THROW(ok = type.deserialize(&payload, &out));
  EXPECT_FALSE(ok);
}

TEST(FastDdsTypeSupport, ATruncatedSampleIsRefusedNotThrown) {
  Header::pubsub type;
  auto payload = serializedHeader(type);
  payload.length = 6;  // the header and two bytes of the stamp
  Header::type out;
  bool ok = true;
  EXPECT_NO_THROW(ok = type.deserialize(&payload, &out));
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace dtrrt::transport::fast
