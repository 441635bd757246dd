// ros_discovery_info as `ros2 node list` reads it: the "pub" peer is a node (graph_test_node in /robot7) with
// two writers and a reader, then drops one writer; the "sub" peer reads the graph with rmw's reader QoS and
// prints every entry it hears for that node.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dtrrt/transport/transport.hpp"
#include "peer_scenarios.hpp"

namespace dtrrt::testing {
namespace {

using namespace std::chrono_literals;
using Info = msgs::rmw_dds_common::ParticipantEntitiesInfo;

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

template <class Bytes>
std::string hex(const Bytes& b) {
  std::string s;
  char buf[3];
  for (auto v : b) {
    std::snprintf(buf, sizeof buf, "%02x", v);
    s += buf;
  }
  return s;
}

std::string joined(std::vector<std::string> ids) {
  std::sort(ids.begin(), ids.end());
  std::string s;
  for (const auto& i : ids) s += (s.empty() ? "" : ",") + i;
  return s;
}

int node(const PeerArgs& a, transport::Participant& p) {
  auto odom = p.createPublisher<msgs::nav_msgs::Odometry>("odom", transport::QosProfile::kSensor);
  auto status =
      p.createPublisher<msgs::dtrrt_msgs::NodeStatus>("graph_status", transport::QosProfile::kCommand);
  auto goals = p.createSubscriber<msgs::geometry_msgs::PoseStamped>(
      "goal_pose", transport::qos(transport::QosProfile::kCommand),
      std::function<void(const msgs::geometry_msgs::PoseStamped&)>([](const auto&) {}));
  if (!odom || !status || !goals) return say("FAIL cannot create the endpoints"), 1;
  say("ENDPOINTS w:" + joined({odom.value()->guid().str(), status.value()->guid().str()}) +
      " r:" + goals.value()->guid().str());
  std::this_thread::sleep_for(std::chrono::duration<double>(a.timeout_s / 2));
  status.value().reset();
  say("DROPPED w:" + odom.value()->guid().str());
  std::this_thread::sleep_for(std::chrono::duration<double>(a.timeout_s / 2 - 1));
  return 0;
}

int read(const PeerArgs& a, transport::Participant& p) {
  // rmw's reader: reliable, transient-local (keep-all there; a deep keep-last here).
  transport::QosSettings q;
  q.durability = transport::Durability::kTransientLocal;
  q.depth = 100;
  std::mutex m;
  auto sub = p.createSubscriber<Info>(
      transport::TopicKind::kVerbatim, "ros_discovery_info", q,
      std::function<void(const Info&, const transport::SampleInfo&)>([&](const Info& info, const auto&) {
        for (const auto& n : info.node_entities_info_seq) {
          if (n.node_name != "graph_test_node") continue;
          std::vector<std::string> w, r;
          for (const auto& g : n.writer_gid_seq) w.push_back(hex(g.data));
          for (const auto& g : n.reader_gid_seq) r.push_back(hex(g.data));
          std::lock_guard l(m);
          say("NODE " + n.node_namespace + " " + n.node_name + " participant " + hex(info.gid.data) +
              " w:" + joined(w) + " r:" + joined(r));
        }
      }));
  if (!sub) return say("FAIL " + sub.error()), 1;
  say("READY");
  std::this_thread::sleep_for(std::chrono::duration<double>(a.timeout_s - 1));
  return 0;
}

}  // namespace

int graph(const PeerArgs& a, transport::Participant& p) {
  return a.role == "pub" ? node(a, p) : read(a, p);
}

}  // namespace dtrrt::testing
