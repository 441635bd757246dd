#include "peer_scenarios.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "dtrrt/transport/transport.hpp"
#include "samples.hpp"

namespace dtrrt::testing {
namespace {

using namespace std::chrono_literals;
using transport::Participant;
using transport::QosProfile;

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

// Everything a subscriber callback reports, guarded for the DDS threads.
struct Outcome {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  bool ok = false;
  std::string message;

  void finish(bool success, std::string msg) {
    std::lock_guard l(m);
    if (done) return;
    done = true;
    ok = success;
    message = std::move(msg);
    cv.notify_all();
  }
  int wait(double timeout_s) {
    std::unique_lock l(m);
    if (!cv.wait_for(l, std::chrono::duration<double>(timeout_s), [&] { return done; })) {
      say("FAIL timed out");
      return 1;
    }
    say((ok ? "OK " : "FAIL ") + message);
    return ok ? 0 : 1;
  }
};

std::unique_ptr<Participant> open(const PeerArgs& a) {
  auto p = Participant::create(a.transport);
  if (!p) {
    say("FAIL " + p.error());
    return nullptr;
  }
  return std::move(p.value());
}

void sleepForever() {
  for (;;) std::this_thread::sleep_for(1h);
}

// ---- roundtrip: every type, published once (transient-local), compared field by field
int roundtrip(const PeerArgs& a, Participant& p) {
  std::vector<std::shared_ptr<void>> keep;
  if (a.role == "pub") {
#define DTRRT_PUB_(pkg, T)                                                                  \
  {                                                                                         \
    auto pub = p.createPublisher<msgs::pkg::T>("roundtrip/" #pkg "/" #T, QosProfile::kMap); \
    if (!pub) return say("FAIL " + pub.error()), 1;                                         \
    if (auto s = pub.value()->publish(makeSample<msgs::pkg::T>(a.seed)); !s)                \
      return say("FAIL " + s.error()), 1;                                                   \
    keep.emplace_back(std::move(pub.value()));                                              \
  }
    DTRRT_MESSAGE_TYPES(DTRRT_PUB_)
#undef DTRRT_PUB_
    say("PUBLISHED");
    sleepForever();
  }
  Outcome out;
  std::mutex m;
  std::set<std::string> pending;
#define DTRRT_NAME_(pkg, T) pending.insert(#pkg "/" #T);
  DTRRT_MESSAGE_TYPES(DTRRT_NAME_)
#undef DTRRT_NAME_
  const std::size_t total = pending.size();
#define DTRRT_SUB_(pkg, T)                                                                        \
  {                                                                                               \
    auto sub = p.createSubscriber<msgs::pkg::T>(                                                  \
        "roundtrip/" #pkg "/" #T, QosProfile::kMap, [&](const msgs::pkg::T& got) {                \
          const auto diff = firstDifference(makeSample<msgs::pkg::T>(a.seed), got);               \
          if (!diff.empty()) return out.finish(false, "mismatch " + diff);                        \
          std::lock_guard l(m);                                                                   \
          pending.erase(#pkg "/" #T);                                                             \
          if (pending.empty()) out.finish(true, "all " + std::to_string(total) + " types equal"); \
        });                                                                                       \
    if (!sub) return say("FAIL " + sub.error()), 1;                                               \
    keep.emplace_back(std::move(sub.value()));                                                    \
  }
  DTRRT_MESSAGE_TYPES(DTRRT_SUB_)
#undef DTRRT_SUB_
  say("READY");
  const int rc = out.wait(a.timeout_s - 2);
  if (rc != 0) {
    std::lock_guard l(m);
    for (const auto& t : pending) say("MISSING " + t);
  }
  return rc;
}

msgs::nav_msgs::OccupancyGrid makeMap(uint64_t seed, uint32_t side) {
  msgs::nav_msgs::OccupancyGrid map;
  map.header.frame_id = "map";
  map.header.stamp.sec = static_cast<int32_t>(seed);
  map.info.width = map.info.height = side;
  map.info.resolution = 0.05F;
  map.data.resize(static_cast<std::size_t>(side) * side);
  std::mt19937 rng(static_cast<uint32_t>(seed));
  for (auto& c : map.data) c = static_cast<int8_t>(static_cast<int>(rng() % 102) - 1);
  return map;
}

// ---- latemap: two maps published before the subscriber exists; it must get the second, whole
int lateMap(const PeerArgs& a, Participant& p) {
  constexpr uint32_t kSide = 1024;  // 1 Mi cells, fragmented on the wire
  if (a.role == "pub") {
    auto pub = p.createPublisher<msgs::nav_msgs::OccupancyGrid>("map", QosProfile::kMap);
    if (!pub) return say("FAIL " + pub.error()), 1;
    for (uint64_t s : {a.seed, a.seed + 1}) {
      if (auto st = pub.value()->publish(makeMap(s, kSide)); !st) return say("FAIL " + st.error()), 1;
    }
    say("PUBLISHED");
    sleepForever();
  }
  Outcome out;
  const auto expected = makeMap(a.seed + 1, kSide);
  auto sub = p.createSubscriber<msgs::nav_msgs::OccupancyGrid>(
      "map", QosProfile::kMap, [&](const msgs::nav_msgs::OccupancyGrid& got) {
        const auto diff = firstDifference(expected, got);
        out.finish(diff.empty(), diff.empty() ? "got the last map" : "not the last map: " + diff);
      });
  if (!sub) return say("FAIL " + sub.error()), 1;
  say("READY");
  return out.wait(a.timeout_s - 2);
}

transport::QosSettings deadlineQos() {
  auto q = transport::qos(QosProfile::kTrajectory);
  q.deadline = 200ms;
  return q;
}

// ---- deadline: 20 trajectories at 20 Hz, then silence; the reader must report a missed deadline after the
// last
int deadline(const PeerArgs& a, Participant& p) {
  constexpr uint64_t kCount = 20;
  if (a.role == "pub") {
    auto pub = p.createPublisher<msgs::dtrrt_msgs::Trajectory>("trajectory", deadlineQos());
    if (!pub) return say("FAIL " + pub.error()), 1;
    while (pub.value()->matchedCount() == 0) std::this_thread::sleep_for(10ms);
    for (uint64_t i = 1; i <= kCount; ++i) {
      auto t = makeSample<msgs::dtrrt_msgs::Trajectory>(a.seed);
      t.id = i;
      if (auto s = pub.value()->publish(t); !s) return say("FAIL " + s.error()), 1;
      std::this_thread::sleep_for(50ms);
    }
    say("STOPPED");
    sleepForever();
  }
  Outcome out;
  std::atomic<uint64_t> last{0};
  transport::ReaderEvents ev;
  ev.on_deadline_missed = [&](const transport::DeadlineMissedStatus& s) {
    say("EVENT deadline_missed total=" + std::to_string(s.total_count) + " after id " +
        std::to_string(last.load()));
    if (last.load() == kCount) out.finish(true, "deadline missed after the last sample");
  };
  auto sub = p.createSubscriber<msgs::dtrrt_msgs::Trajectory>(
      "trajectory", deadlineQos(), [&](const msgs::dtrrt_msgs::Trajectory& t) { last = t.id; }, ev);
  if (!sub) return say("FAIL " + sub.error()), 1;
  say("READY");
  return out.wait(a.timeout_s - 2);
}

// ---- liveliness: odometry at 10 Hz with a 500 ms lease; the test kills the writer with SIGKILL
int liveliness(const PeerArgs& a, Participant& p) {
  auto q = transport::qos(QosProfile::kCommand);
  q.liveliness_lease = 500ms;
  if (a.role == "pub") {
    auto pub = p.createPublisher<msgs::nav_msgs::Odometry>("odom", q);
    if (!pub) return say("FAIL " + pub.error()), 1;
    say("PUBLISHING");
    for (;;) {
      (void)pub.value()->publish(makeSample<msgs::nav_msgs::Odometry>(a.seed));
      std::this_thread::sleep_for(100ms);
    }
  }
  Outcome out;
  std::atomic<bool> alive{false};
  transport::ReaderEvents ev;
  ev.on_liveliness_changed = [&](const transport::LivelinessChangedStatus& s) {
    say("EVENT liveliness alive=" + std::to_string(s.alive_count) + " not_alive=" +
        std::to_string(s.not_alive_count) + " alive_change=" + std::to_string(s.alive_count_change));
    if (s.alive_count_change > 0 && s.alive_count > 0 && !alive.exchange(true)) say("ALIVE");
    if (s.alive_count_change < 0 && alive.load()) out.finish(true, "liveliness lost");
  };
  auto sub = p.createSubscriber<msgs::nav_msgs::Odometry>(
      "odom", q, [](const msgs::nav_msgs::Odometry&) {}, ev);
  if (!sub) return say("FAIL " + sub.error()), 1;
  say("READY");
  return out.wait(a.timeout_s - 2);
}

// ---- domain: a header naming the sender's domain at 20 Hz; the reader must only ever see its own domain
int domain(const PeerArgs& a, Participant& p) {
  const std::string mine = "domain" + std::to_string(a.transport.domain);
  auto q = transport::qos(QosProfile::kCommand);
  if (a.role == "pub") {
    auto pub = p.createPublisher<msgs::std_msgs::Header>("crosstalk", q);
    if (!pub) return say("FAIL " + pub.error()), 1;
    say("PUBLISHING");
    msgs::std_msgs::Header h;
    h.frame_id = mine;
    for (;;) {
      (void)pub.value()->publish(h);
      std::this_thread::sleep_for(50ms);
    }
  }
  std::mutex m;
  int own = 0;
  std::set<std::string> foreign;
  auto sub = p.createSubscriber<msgs::std_msgs::Header>("crosstalk", q, [&](const msgs::std_msgs::Header& h) {
    std::lock_guard l(m);
    if (h.frame_id == mine)
      ++own;
    else
      foreign.insert(h.frame_id);
  });
  if (!sub) return say("FAIL " + sub.error()), 1;
  say("READY");
  std::this_thread::sleep_for(std::chrono::duration<double>(a.timeout_s / 2));  // listen for a while
  std::lock_guard l(m);
  if (!foreign.empty()) return say("FAIL heard " + *foreign.begin() + " on " + mine), 1;
  if (own == 0) return say("FAIL heard nothing from my own domain"), 1;
  say("OK " + std::to_string(own) + " samples, all from " + mine);
  return 0;
}

}  // namespace

int runScenario(const PeerArgs& args) {
  PeerArgs a = args;
  if (a.scenario == "graph" && a.role == "pub") {
    a.transport.participant_name = "graph_test_node";
    a.transport.ns = "robot7";
  }
  auto p = open(a);
  if (!p) return 1;
  if (a.scenario == "roundtrip") return roundtrip(a, *p);
  if (a.scenario == "latemap") return lateMap(a, *p);
  if (a.scenario == "deadline") return deadline(a, *p);
  if (a.scenario == "liveliness") return liveliness(a, *p);
  if (a.scenario == "domain") return domain(a, *p);
  if (a.scenario == "ros2in") return ros2In(a, *p);
  if (a.scenario == "ros2out") return ros2Out(a, *p);
  if (a.scenario == "service") return services(a, *p);
  if (a.scenario == "graph") return graph(a, *p);
  say("FAIL unknown scenario " + a.scenario);
  return 1;
}

}  // namespace dtrrt::testing
