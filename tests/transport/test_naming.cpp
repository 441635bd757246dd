// Topic names and options: no DDS involved.
#include <gtest/gtest.h>

#include "dtrrt/transport/message_fields.hpp"
#include "dtrrt/transport/options.hpp"
#include "dtrrt/transport/qos.hpp"

namespace dtrrt::transport {
namespace {

TEST(TopicName, NamespaceIsOptional) {
  EXPECT_EQ(topicName("", "map").value(), "rt/map");
  EXPECT_EQ(topicName("robot1", "map").value(), "rt/robot1/map");
  EXPECT_EQ(topicName("/robot1/", "/map").value(), "rt/robot1/map");
  EXPECT_EQ(topicName("fleet/robot1", "goal_pose").value(), "rt/fleet/robot1/goal_pose");
}

TEST(TopicName, RejectsBadNames) {
  EXPECT_FALSE(topicName("", ""));
  EXPECT_FALSE(topicName("robot 1", "map"));
  EXPECT_FALSE(topicName("", "a//b"));
  EXPECT_NE(topicName("r", "m-ap").message().find("m-ap"), std::string::npos);
}

TEST(TypeNames, FollowRos2) {
  EXPECT_EQ(msgs::MessageTraits<msgs::nav_msgs::OccupancyGrid>::kDdsTypeName,
            "nav_msgs::msg::dds_::OccupancyGrid_");
  EXPECT_EQ(msgs::MessageTraits<msgs::dtrrt_msgs::Trajectory>::kDdsTypeName,
            "dtrrt_msgs::msg::dds_::Trajectory_");
}

TEST(Options, ValidateNamesTheProblem) {
  TransportOptions o;
  o.domain = 300;
  EXPECT_NE(validate(o).message().find("300"), std::string::npos);
  o.domain = 5;
  EXPECT_TRUE(validate(o));
  EXPECT_EQ(parseVendor("cyclonedds"), Vendor::kCycloneDds);
  EXPECT_FALSE(parseVendor("opendds"));
}

TEST(Qos, ProfilesByPurpose) {
  EXPECT_EQ(qos(QosProfile::kMap).durability, Durability::kTransientLocal);
  EXPECT_EQ(qos(QosProfile::kMap).depth, 1);
  EXPECT_TRUE(qos(QosProfile::kTrajectory).deadline.has_value());
  EXPECT_EQ(qos(QosProfile::kSensor).reliability, Reliability::kBestEffort);
  EXPECT_EQ(qos(QosProfile::kGoal).reliability, Reliability::kReliable);
}

}  // namespace
}  // namespace dtrrt::transport
