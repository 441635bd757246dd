// Topic names and options: no DDS involved.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <cstdlib>

#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/message_fields.hpp"
#include "dtrrt/transport/options.hpp"
#include "dtrrt/transport/participant.hpp"
#include "dtrrt/transport/qos.hpp"
#include "socket_buffers.hpp"

namespace dtrrt::transport {
namespace {

TEST(TopicName, NamespaceIsOptional) {
  EXPECT_EQ(topicName("", "map").value(), "rt/map");
  EXPECT_EQ(topicName("robot1", "map").value(), "rt/robot1/map");
  EXPECT_EQ(topicName("/robot1/", "map").value(), "rt/robot1/map");
  EXPECT_EQ(topicName("/robot1/", "map/").value(), "rt/robot1/map");
  EXPECT_EQ(topicName("fleet/robot1", "goal_pose").value(), "rt/fleet/robot1/goal_pose");
}

// As ROS 2 resolves names: a leading '/' makes a name absolute, outside the namespace.
TEST(TopicName, AnAbsoluteNameIgnoresTheNamespace) {
  EXPECT_EQ(topicName("robot1", "/fleet/bodies").value(), "rt/fleet/bodies");
  EXPECT_EQ(topicName("", "/map").value(), "rt/map");
  EXPECT_FALSE(topicName("robot1", "/"));
}

TEST(TopicName, RejectsBadNames) {
  EXPECT_FALSE(topicName("", ""));
  EXPECT_FALSE(topicName("robot 1", "map"));
  EXPECT_FALSE(topicName("", "a//b"));
  EXPECT_NE(topicName("r", "m-ap").error().find("m-ap"), std::string::npos);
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
  EXPECT_NE(validate(o).error().find("300"), std::string::npos);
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

TEST(Cli, FlagsWinOverEnvironmentWhichWinsOverDefaults) {
  setenv("DTRRT_DDS", "cyclonedds", 1);
  setenv("DTRRT_NAMESPACE", "robot7", 1);
  CLI::App app;
  TransportOptions o;
  addTransportOptions(app, o);
  const char* argv[] = {"x", "--domain", "12", "--namespace", "robot1", "--dds-peer", "127.0.0.1"};
  app.parse(7, const_cast<char**>(argv));
  unsetenv("DTRRT_DDS");
  unsetenv("DTRRT_NAMESPACE");
  EXPECT_EQ(o.vendor, Vendor::kCycloneDds);
  EXPECT_EQ(o.domain, 12);
  EXPECT_EQ(o.ns, "robot1");
  ASSERT_EQ(o.peers.size(), 1U);
  EXPECT_TRUE(o.interfaces.empty());  // loopback only unless asked
}

TEST(Cli, RejectsAnUnknownVendor) {
  CLI::App app;
  TransportOptions o;
  addTransportOptions(app, o);
  const char* argv[] = {"x", "--dds", "opendds"};
  EXPECT_THROW(app.parse(3, const_cast<char**>(argv)), CLI::ValidationError);
}

}  // namespace
}  // namespace dtrrt::transport

namespace dtrrt::testing {
namespace {

// The test-only IDL type (idl/test/dtrrt_test_msgs.idl) has a field written nowhere but in the IDL: it is in
// the generated struct and field list, and the round-trip test (EveryMessageTypeRoundTripsFieldForField,
// every type on all four vendor pairs) carries it field for field.
TEST(GeneratedTypes, AFieldWrittenOnlyInTheIdlIsInTheFieldList) {
  msgs::dtrrt_test_msgs::Probe probe;
  probe.added_field = 7;
  std::vector<std::string> names;
  msgs::visitFields(probe, [&](std::string_view name, auto&, std::size_t) { names.emplace_back(name); });
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.back(), "added_field");
  EXPECT_EQ(msgs::MessageTraits<msgs::dtrrt_test_msgs::Probe>::kDdsTypeName,
            "dtrrt_test_msgs::msg::dds_::Probe_");
  std::size_t labelBound = 0;
  msgs::visitFields(probe, [&](std::string_view name, auto&, std::size_t bound) {
    if (name == "label") labelBound = bound;
  });
  EXPECT_EQ(labelBound, 31u);
}

}  // namespace
}  // namespace dtrrt::testing

namespace dtrrt::testing {
namespace {

// Fast DDS 2.9.1 silently falls back to another address when its whitelist matches nothing: an interface
// that does not exist must be refused before any participant is made, naming it and what there is.
TEST(Interfaces, AnUnknownInterfaceIsAnErrorThatNamesIt) {
  transport::TransportOptions o;
  o.interfaces = {"nosuchif0"};
  auto v = transport::validate(o);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.error().find("'nosuchif0' does not exist"), std::string::npos) << v.error();
  EXPECT_NE(v.error().find("lo 127.0.0.1"), std::string::npos) << v.error();
  o.interfaces = {"127.254.254.254"};  // in the loopback range, but no interface has it
  EXPECT_FALSE(transport::validate(o).ok());
  for (auto vendor : {transport::Vendor::kFastDds, transport::Vendor::kCycloneDds}) {
    o.vendor = vendor;
    auto p = transport::Participant::create(o);
    EXPECT_FALSE(p.ok()) << "a participant was made on an interface that does not exist";
  }
}

TEST(Interfaces, LoopbackByNameOrAddressIsKnown) {
  EXPECT_EQ(transport::localInterfaceAddress("lo").value(), "127.0.0.1");
  EXPECT_EQ(transport::localInterfaceAddress("127.0.0.1").value(), "127.0.0.1");
}

}  // namespace
}  // namespace dtrrt::testing

// No test looks up a name that is not in /etc/hosts: that would send a DNS query off this machine.
TEST(Peers, AnAddressIsKeptAndAHostNameIsResolved) {
  EXPECT_EQ(dtrrt::transport::resolvePeer("127.0.0.1", 0.0).value(), "127.0.0.1");
  const auto local = dtrrt::transport::resolvePeer("localhost", 0.0);
  ASSERT_TRUE(local.ok()) << local.error();
  EXPECT_EQ(local.value().rfind("127.", 0), 0U) << local.value();
}

// A name the container engine's DNS is slow to give back must not keep a node down while another peer
// resolves.
TEST(Peers, APeerThatDoesNotResolveIsLeftOutWhileAnotherResolves) {
  auto resolve = [](const std::string& p) -> dtrrt::Expected<std::string> {
    if (p == "sim")
      return dtrrt::Error{"discovery peer 'sim' does not resolve to an IPv4 address (Temporary failure)"};
    return std::string("10.0.0.") + (p == "planner" ? "2" : "3");
  };
  std::vector<std::string> left_out;
  const auto some = dtrrt::transport::resolvePeers({"planner", "sim", "mapping"}, resolve, &left_out);
  ASSERT_TRUE(some.ok()) << some.error();
  EXPECT_EQ(some.value(), (std::vector<std::string>{"10.0.0.2", "10.0.0.3"}));
  ASSERT_EQ(left_out.size(), 1U);
  EXPECT_NE(left_out[0].find("'sim'"), std::string::npos);
  const auto none = dtrrt::transport::resolvePeers({"sim"}, resolve);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().find("'sim' does not resolve"), std::string::npos) << none.error();
  EXPECT_TRUE(dtrrt::transport::resolvePeers({}, resolve).ok()) << "no peers: nothing to resolve";
}

TEST(Interfaces, ARunningInterfaceIsThereAtOnceAndAMissingOneIsNamed) {
  EXPECT_TRUE(dtrrt::transport::waitInterfaceRunning("lo", 0.0).ok());
  EXPECT_TRUE(dtrrt::transport::waitInterfaceRunning("127.0.0.1", 0.0).ok());
  const auto missing = dtrrt::transport::waitInterfaceRunning("dtrrt-none0", 0.0);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("'dtrrt-none0' does not exist"), std::string::npos) << missing.error();
}

// The product never changes kernel settings; where a limit is too low for large samples it names the command.
TEST(SocketBuffers, TooLowKernelLimitsGiveTheExactSysctlCommand) {
  EXPECT_EQ(dtrrt::transport::detail::socketBufferAdvice(4194304, 8388608), "");
  const std::string both = dtrrt::transport::detail::socketBufferAdvice(212992, 212992);
  EXPECT_NE(both.find("sudo sysctl -w net.core.rmem_max=4194304 (now 212992)"), std::string::npos) << both;
  EXPECT_NE(both.find("sudo sysctl -w net.core.wmem_max=4194304"), std::string::npos) << both;
  const std::string one = dtrrt::transport::detail::socketBufferAdvice(4194304, 1000);
  EXPECT_EQ(one.find("rmem_max"), std::string::npos) << one;
  EXPECT_NE(one.find("wmem_max=4194304 (now 1000)"), std::string::npos) << one;
}
