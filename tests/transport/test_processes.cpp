// DDS behaviour across real processes, on loopback, each test on its own domain (transport range 10-49).
// Every process is started here and killed by ChildProcess's destructor, pass or fail.
#include <gtest/gtest.h>

#include <csignal>
#include <regex>
#include <thread>

#include "dtrrt/proc/child_process.hpp"
#include "dtrrt/transport/options.hpp"

namespace dtrrt::testing {

using proc::ChildProcess;
namespace {

using namespace std::chrono_literals;
using transport::Vendor;

struct Pair {
  Vendor pub;
  Vendor sub;
};
std::string pairName(const Pair& p) {
  return std::string(transport::toString(p.pub)) + "_to_" + std::string(transport::toString(p.sub));
}
void PrintTo(const Pair& p, std::ostream* os) {
  *os << pairName(p);
}
const Pair kAllPairs[] = {{Vendor::kFastDds, Vendor::kFastDds},
                          {Vendor::kFastDds, Vendor::kCycloneDds},
                          {Vendor::kCycloneDds, Vendor::kFastDds},
                          {Vendor::kCycloneDds, Vendor::kCycloneDds}};
const Pair kCrossPairs[] = {{Vendor::kFastDds, Vendor::kCycloneDds}, {Vendor::kCycloneDds, Vendor::kFastDds}};

int pairIndex(const Pair& p) {
  return (p.pub == Vendor::kCycloneDds ? 2 : 0) + (p.sub == Vendor::kCycloneDds ? 1 : 0);
}

std::unique_ptr<ChildProcess> peer(Vendor v, int domain, const std::string& scenario, const std::string& role,
                                   double timeout_s = 20, const std::vector<std::string>& extra = {},
                                   int seed = -1) {
  std::vector<std::string> argv{DTRRT_TRANSPORT_PEER,
                                "--dds",
                                std::string(transport::toString(v)),
                                "--domain",
                                std::to_string(domain),
                                "--scenario",
                                scenario,
                                "--role",
                                role,
                                "--timeout-s",
                                std::to_string(timeout_s),
                                "--seed",
                                std::to_string(seed >= 0 ? seed : 1000 + domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto c = ChildProcess::spawn(argv);
  EXPECT_NE(c, nullptr) << "cannot start " << DTRRT_TRANSPORT_PEER;
  return c;
}

std::string outputs(const ChildProcess& pub, const ChildProcess& sub) {
  return "\n--- publisher:\n" + pub.output() + "--- subscriber:\n" + sub.output();
}

class AllPairs : public ::testing::TestWithParam<Pair> {};
class CrossPairs : public ::testing::TestWithParam<Pair> {};

TEST_P(AllPairs, EveryMessageTypeRoundTripsFieldForField) {
  const int domain = 10 + pairIndex(GetParam());
  auto pub = peer(GetParam().pub, domain, "roundtrip", "pub");
  ASSERT_TRUE(pub->waitForLine("PUBLISHED", 10s)) << pub->output();
  auto sub = peer(GetParam().sub, domain, "roundtrip", "sub");
  EXPECT_EQ(sub->waitExit(18s), 0) << outputs(*pub, *sub);
}

TEST_P(AllPairs, LivelinessIsLostWhenThePublisherIsKilled) {
  const int domain = 18 + pairIndex(GetParam());
  auto sub = peer(GetParam().sub, domain, "liveliness", "sub");
  ASSERT_TRUE(sub->waitForLine("READY", 10s)) << sub->output();
  auto pub = peer(GetParam().pub, domain, "liveliness", "pub");
  ASSERT_TRUE(sub->waitForLine("ALIVE", 10s)) << outputs(*pub, *sub);
  pub->kill(SIGKILL);
  ASSERT_TRUE(pub->waitExit(2s).has_value());
  // The writer's lease is 500 ms; the participant leases (10 s) are longer than this wait, so only the
  // liveliness lease can make it pass.
  EXPECT_EQ(sub->waitExit(8s), 0) << outputs(*pub, *sub);
}

// rviz2's goal tool, map_server (its map published once, before the reader exists), a volatile map, AMCL and
// sensor drivers, each with its own ROS 2 QoS: every reader the nodes create for those topics hears them.
TEST_P(AllPairs, Ros2PublishersAreHeardByTheNodesReaders) {
  const int domain = 34 + pairIndex(GetParam());
  auto pub = peer(GetParam().pub, domain, "ros2in", "pub");
  ASSERT_TRUE(pub->waitForLine("PUBLISHED", 10s)) << pub->output();
  std::this_thread::sleep_for(300ms);
  auto sub = peer(GetParam().sub, domain, "ros2in", "sub");
  EXPECT_EQ(sub->waitExit(18s), 0) << outputs(*pub, *sub);
}

// Readers with the QoS `ros2 topic echo` uses hear the map, plan, trajectory, odometry and status writers.
TEST_P(AllPairs, Ros2SubscribersHearTheNodesWriters) {
  const int domain = 38 + pairIndex(GetParam());
  auto pub = peer(GetParam().pub, domain, "ros2out", "pub");
  ASSERT_TRUE(pub->waitForLine("PUBLISHED", 10s)) << pub->output();
  auto sub = peer(GetParam().sub, domain, "ros2out", "sub");
  EXPECT_EQ(sub->waitExit(18s), 0) << outputs(*pub, *sub);
}

TEST_P(CrossPairs, LateJoiningSubscriberGetsTheLastMap) {
  const int domain = 14 + (GetParam().pub == Vendor::kFastDds ? 0 : 1);
  auto pub = peer(GetParam().pub, domain, "latemap", "pub");
  ASSERT_TRUE(pub->waitForLine("PUBLISHED", 10s)) << pub->output();
  std::this_thread::sleep_for(300ms);
  auto sub = peer(GetParam().sub, domain, "latemap", "sub");
  EXPECT_EQ(sub->waitExit(18s), 0) << outputs(*pub, *sub);
}

TEST_P(CrossPairs, DeadlineMissedWhenThePublisherStops) {
  const int domain = 16 + (GetParam().pub == Vendor::kFastDds ? 0 : 1);
  auto sub = peer(GetParam().sub, domain, "deadline", "sub");
  ASSERT_TRUE(sub->waitForLine("READY", 10s)) << sub->output();
  auto pub = peer(GetParam().pub, domain, "deadline", "pub");
  EXPECT_EQ(sub->waitExit(18s), 0) << outputs(*pub, *sub);
}

INSTANTIATE_TEST_SUITE_P(Vendors, AllPairs, ::testing::ValuesIn(kAllPairs),
                         [](const auto& tp) { return pairName(tp.param); });
INSTANTIATE_TEST_SUITE_P(Vendors, CrossPairs, ::testing::ValuesIn(kCrossPairs),
                         [](const auto& tp) { return pairName(tp.param); });

// Domain 30 has a Fast DDS writer and a Cyclone reader, domain 31 the reverse, same topic, all at once.
TEST(Domains, TwoDomainsDoNotHearEachOther) {
  auto pub30 = peer(Vendor::kFastDds, 30, "domain", "pub");
  auto pub31 = peer(Vendor::kCycloneDds, 31, "domain", "pub");
  auto sub30 = peer(Vendor::kCycloneDds, 30, "domain", "sub", 10);
  auto sub31 = peer(Vendor::kFastDds, 31, "domain", "sub", 10);
  EXPECT_EQ(sub30->waitExit(14s), 0) << outputs(*pub30, *sub30);
  EXPECT_EQ(sub31->waitExit(14s), 0) << outputs(*pub31, *sub31);
}

// ROS 2 services as rmw_fastrtps matches them: two clients call one server at once, 20 requests each; each
// gets exactly its own 20 replies, by sequence number, never the other's (every reply reaches both readers).
TEST(Services, TwoClientsGetOnlyTheirOwnReplies) {
  auto server = peer(Vendor::kFastDds, 42, "service", "pub", 25);
  ASSERT_TRUE(server->waitForLine("READY", 10s)) << server->output();
  EXPECT_NE(server->output().find("rq/navigate_to_pose/_action/get_resultRequest"), std::string::npos)
      << server->output();
  auto one = peer(Vendor::kFastDds, 42, "service", "sub", 20, {}, 1);
  auto two = peer(Vendor::kFastDds, 42, "service", "sub", 20, {}, 2);
  EXPECT_EQ(one->waitExit(18s), 0) << outputs(*server, *one);
  EXPECT_EQ(two->waitExit(18s), 0) << outputs(*server, *two);
  EXPECT_NE(server->output().find("SERVED 40"), std::string::npos) << server->output();
}

// `ros2 node list` and `ros2 node info`: the node's name, namespace and the GUIDs of exactly its endpoints
// are on ros_discovery_info, read with rmw's reader QoS, and an endpoint that goes is dropped from it.
TEST_P(AllPairs, TheRosGraphListsTheNodeWithItsEndpoints) {
  const int domain = 22 + pairIndex(GetParam());
  auto node = peer(GetParam().pub, domain, "graph", "pub", 8);
  ASSERT_TRUE(node->waitForLine("ENDPOINTS", 10s)) << node->output();
  auto reader = peer(GetParam().sub, domain, "graph", "sub", 10);
  ASSERT_TRUE(node->waitForLine("DROPPED", 10s)) << node->output();
  EXPECT_EQ(reader->waitExit(12s), 0) << outputs(*node, *reader);
  const std::regex endpoints("ENDPOINTS w:(\\S+) r:(\\S+)"), dropped("DROPPED w:(\\S+)");
  std::smatch e, d;
  const std::string out = node->output();
  ASSERT_TRUE(std::regex_search(out, e, endpoints)) << out;
  ASSERT_TRUE(std::regex_search(out, d, dropped)) << out;
  const std::string heard = reader->output();
  EXPECT_NE(heard.find("NODE /robot7 graph_test_node participant"), std::string::npos) << heard;
  EXPECT_NE(heard.find(" w:" + e[1].str() + " r:" + e[2].str()), std::string::npos)
      << "the two writers and the reader, and nothing else\n"
      << outputs(*node, *reader);
  EXPECT_NE(heard.find(" w:" + d[1].str() + " r:" + e[2].str()), std::string::npos)
      << "the writer that went is dropped\n"
      << outputs(*node, *reader);
}

// Cyclone DDS's C API carries no related sample identity: a server there is refused with the reason.
TEST(Services, TheCycloneBackendRefusesToServeAndSaysWhy) {
  auto server = peer(Vendor::kCycloneDds, 43, "service", "pub", 10);
  EXPECT_EQ(server->waitExit(8s), 1) << server->output();
  EXPECT_NE(server->output().find("Fast DDS backend only"), std::string::npos) << server->output();
}

// The explicit peer list (the opt-in for unicast discovery) builds a valid config for both vendors and still
// discovers across vendors; 127.0.0.1 is the only peer a test may name.
TEST(Peers, ExplicitPeerListStillDiscoversAcrossVendors) {
  const std::vector<std::string> peers{"--dds-peer", "127.0.0.1"};
  auto pub = peer(Vendor::kFastDds, 32, "domain", "pub", 20, peers);
  auto sub = peer(Vendor::kCycloneDds, 32, "domain", "sub", 10, peers);
  EXPECT_EQ(sub->waitExit(14s), 0) << outputs(*pub, *sub);
  auto pub2 = peer(Vendor::kCycloneDds, 33, "domain", "pub", 20, peers);
  auto sub2 = peer(Vendor::kFastDds, 33, "domain", "sub", 10, peers);
  EXPECT_EQ(sub2->waitExit(14s), 0) << outputs(*pub2, *sub2);
}

}  // namespace
}  // namespace dtrrt::testing
