// A message over an IDL bound is refused at the sender, with the field and the bound in the message, and
// nothing reaches the wire. Real DDS, in this process; one domain per vendor.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "dtrrt/transport/transport.hpp"

namespace dtrrt::transport {
namespace {

using namespace std::chrono_literals;

class BoundsTest : public ::testing::TestWithParam<Vendor> {};

TEST_P(BoundsTest, OverlongSequenceIsRefusedAtTheSender) {
  TransportOptions o;
  o.vendor = GetParam();
  o.domain = GetParam() == Vendor::kFastDds ? 36 : 37;
  auto p = Participant::create(o);
  ASSERT_TRUE(p) << p.error();
  std::atomic<int> received{0};
  std::atomic<std::size_t> last_size{0};
  auto sub = p.value()->createSubscriber<msgs::nav_msgs::Path>("plan", QosProfile::kMap,
                                                               [&](const msgs::nav_msgs::Path& path) {
                                                                 last_size = path.poses.size();
                                                                 ++received;
                                                               });
  ASSERT_TRUE(sub) << sub.error();
  auto pub = p.value()->createPublisher<msgs::nav_msgs::Path>("plan", QosProfile::kMap);
  ASSERT_TRUE(pub) << pub.error();

  msgs::nav_msgs::Path path;
  path.poses.resize(65537);
  const Expected<void> too_long = pub.value()->publish(path);
  ASSERT_FALSE(too_long);
  EXPECT_NE(too_long.error().find("nav_msgs/msg/Path.poses"), std::string::npos) << too_long.error();
  EXPECT_NE(too_long.error().find("65536"), std::string::npos) << too_long.error();

  path.poses.resize(3);
  path.poses[2].header.frame_id = std::string(256, 'x');
  const Expected<void> long_name = pub.value()->publish(path);
  ASSERT_FALSE(long_name);
  EXPECT_NE(long_name.error().find("poses[2].header.frame_id"), std::string::npos) << long_name.error();
  EXPECT_NE(long_name.error().find("255"), std::string::npos) << long_name.error();

  // At the bound is fine, and it is the only thing the reader ever sees.
  path.poses[2].header.frame_id = std::string(255, 'x');
  path.poses.resize(65536);
  ASSERT_TRUE(pub.value()->publish(path));
  for (int i = 0; i < 200 && received == 0; ++i) std::this_thread::sleep_for(25ms);
  EXPECT_EQ(received.load(), 1);
  EXPECT_EQ(last_size.load(), 65536U);
}

INSTANTIATE_TEST_SUITE_P(Vendors, BoundsTest, ::testing::Values(Vendor::kFastDds, Vendor::kCycloneDds),
                         [](const auto& tp) { return std::string(toString(tp.param)); });

}  // namespace
}  // namespace dtrrt::transport
