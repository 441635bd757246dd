// ROS 2 services as rmw_fastrtps matches them (transport/service.hpp), across processes: one server, clients
// started at once. Each request's UUID names its client and index; the server answers with the UUID in the
// reply, so a client that got another client's reply, or a reply twice, or none, says so.
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "dtrrt/transport/service.hpp"
#include "dtrrt/transport/transport.hpp"
#include "peer_scenarios.hpp"

namespace dtrrt::testing {
namespace {

using namespace std::chrono_literals;
using Request = msgs::nav2_msgs::NavigateToPose_GetResult_Request;
using Reply = msgs::nav2_msgs::NavigateToPose_GetResult_Response;
constexpr const char* kService = "navigate_to_pose/_action/get_result";
constexpr int kRequests = 20;

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

std::string hex(const std::array<std::uint8_t, 16>& b) {
  std::string s;
  char buf[3];
  for (auto v : b) {
    std::snprintf(buf, sizeof buf, "%02x", v);
    s += buf;
  }
  return s;
}

// Answers every request, from its own thread (a reply may wait for the client's reader to match).
int serve(const PeerArgs& a, transport::Participant& p) {
  std::mutex m;
  std::deque<std::pair<Request, transport::RequestId>> queue;
  auto server = transport::ServiceServer<Request, Reply>::create(
      p, kService, [&](const Request& req, const transport::RequestId& id) {
        std::lock_guard l(m);
        queue.emplace_back(req, id);
      });
  if (!server) return say("FAIL " + server.error()), 1;
  say("READY " + server.value()->requestTopic());
  int served = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout_s - 2);
  while (std::chrono::steady_clock::now() < end) {
    std::optional<std::pair<Request, transport::RequestId>> next;
    {
      std::lock_guard l(m);
      if (!queue.empty()) {
        next = queue.front();
        queue.pop_front();
      }
    }
    if (!next) {
      std::this_thread::sleep_for(2ms);
      continue;
    }
    Reply rep;
    rep.status = static_cast<std::int8_t>(next->first.goal_id.uuid[1]);
    rep.result.error_msg = hex(next->first.goal_id.uuid);
    if (auto r = server.value()->reply(next->second, rep, 1000ms); !r) return say("FAIL " + r.error()), 1;
    say("SERVED " + std::to_string(++served));
  }
  return 0;
}

int call(const PeerArgs& a, transport::Participant& p) {
  const auto me = static_cast<std::uint8_t>(a.seed);
  std::mutex m;
  std::map<std::int64_t, std::string> sent;  // sequence -> UUID of the request
  std::set<std::int64_t> answered;
  std::string failure;
  auto client =
      transport::ServiceClient<Request, Reply>::create(p, kService, [&](const Reply& rep, std::int64_t seq) {
        std::lock_guard l(m);
        const auto it = sent.find(seq);
        if (it == sent.end()) {
          failure = "a reply to sequence " + std::to_string(seq) + ", which this client never sent (" +
                    rep.result.error_msg + ")";
        } else if (it->second != rep.result.error_msg) {
          failure = "the reply to sequence " + std::to_string(seq) + " answers " + rep.result.error_msg +
                    ", not " + it->second;
        } else if (!answered.insert(seq).second) {
          failure = "two replies to sequence " + std::to_string(seq);
        }
      });
  if (!client) return say("FAIL " + client.error()), 1;
  if (!client.value()->waitForServer(10s)) return say("FAIL no server"), 1;
  say("READY");
  for (int i = 0; i < kRequests; ++i) {
    Request req;
    req.goal_id.uuid[0] = me;
    req.goal_id.uuid[1] = static_cast<std::uint8_t>(i);
    std::lock_guard l(m);  // the reply must not overtake the bookkeeping of its request
    auto seq = client.value()->call(req);
    if (!seq) return say("FAIL " + seq.error()), 1;
    sent[*seq] = hex(req.goal_id.uuid);
  }  // a burst on purpose: the replies to both clients reach both readers, faster than they are acknowledged
  const auto end = std::chrono::steady_clock::now() + 8s;
  while (std::chrono::steady_clock::now() < end) {
    {
      std::lock_guard l(m);
      if (!failure.empty()) return say("FAIL " + failure), 1;
      if (static_cast<int>(answered.size()) == kRequests) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::this_thread::sleep_for(300ms);  // a stray reply after the last would show here
  std::lock_guard l(m);
  if (!failure.empty()) return say("FAIL " + failure), 1;
  if (static_cast<int>(answered.size()) != kRequests) {
    std::string missing;
    for (const auto& [seq, uuid] : sent) {
      if (!answered.count(seq)) missing.append(" ").append(std::to_string(seq));
    }
    return say("FAIL " + std::to_string(answered.size()) + " of " + std::to_string(kRequests) +
               " replies; none to sequence" + missing),
           1;
  }
  say("OK " + std::to_string(kRequests) + " replies, each to its own request");
  return 0;
}

}  // namespace

int services(const PeerArgs& a, transport::Participant& p) {
  return a.role == "pub" ? serve(a, p) : call(a, p);
}

}  // namespace dtrrt::testing
