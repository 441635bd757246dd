// DDS ping and pong over dtrrt::transport, OccupancyGrid samples (the map is the large message we care
// about).
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "dtrrt/transport/transport.hpp"
#include "roles.hpp"

namespace dtrrt::bench {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Grid = msgs::nav_msgs::OccupancyGrid;

// One sample in flight at a time; reliable, volatile, keep-last 1 (no queueing behind a late sample).
transport::QosSettings benchQos() {
  auto q = transport::qos(transport::QosProfile::kCommand);
  q.depth = 1;
  return q;
}

// Sequence numbers travel in header.stamp: sec = size class, nanosec = sequence.
class Replies {
 public:
  void arrived(uint32_t seq) {
    {
      std::lock_guard l(m_);
      last_ = seq;
    }
    cv_.notify_one();
  }
  bool waitFor(uint32_t seq, std::chrono::milliseconds timeout) {
    std::unique_lock l(m_);
    return cv_.wait_for(l, timeout, [&] { return last_ == seq; });
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  uint32_t last_ = 0;
};

bool waitMatched(const auto& pub, const auto& sub, std::chrono::seconds timeout) {
  const auto end = Clock::now() + timeout;
  while (pub.matchedCount() == 0 || sub.matchedCount() == 0) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(10ms);
  }
  return true;
}

}  // namespace

int runDdsPong(const transport::TransportOptions& options) {
  auto p = transport::Participant::create(options);
  if (!p) return std::printf("FAIL %s\n", p.message().c_str()), 1;
  auto pub = p.value()->createPublisher<Grid>("bench/pong", benchQos());
  if (!pub) return std::printf("FAIL %s\n", pub.message().c_str()), 1;
  auto* echo = pub.value().get();
  auto sub = p.value()->createSubscriber<Grid>("bench/ping", benchQos(), [echo](const Grid& g) {
    if (auto s = echo->publish(g); !s) spdlog::warn("pong: {}", s.message());
  });
  if (!sub) return std::printf("FAIL %s\n", sub.message().c_str()), 1;
  std::printf("READY\n");
  std::fflush(stdout);
  for (;;) std::this_thread::sleep_for(1h);  // the bench kills this process
}

int runDdsPing(const transport::TransportOptions& options, const PingConfig& config) {
  auto p = transport::Participant::create(options);
  if (!p) return std::printf("FAIL %s\n", p.message().c_str()), 1;
  Replies replies;
  auto sub = p.value()->createSubscriber<Grid>(
      "bench/pong", benchQos(), [&](const Grid& g) { replies.arrived(g.header.stamp.nanosec); });
  auto pub = p.value()->createPublisher<Grid>("bench/ping", benchQos());
  if (!sub || !pub) return std::printf("FAIL %s%s\n", sub.message().c_str(), pub.message().c_str()), 1;
  if (!waitMatched(*pub.value(), *sub.value(), 15s)) return std::printf("FAIL no match in 15 s\n"), 1;

  uint32_t seq = 0;
  Grid msg;
  msg.header.frame_id = "map";
  // Warm-up: "matched" on one side does not mean the other side has matched, so early pings may vanish.
  for (int ok = 0, tries = 0; ok < config.warmup; ++tries) {
    if (tries > 2000) return std::printf("FAIL warm-up: no pongs\n"), 1;
    msg.header.stamp.nanosec = ++seq;
    if (!pub.value()->publish(msg)) continue;
    ok = replies.waitFor(seq, 100ms) ? ok + 1 : 0;
  }
  for (const std::size_t size : config.sizes) {
    msg.data.assign(size, 42);
    msg.info.width = static_cast<uint32_t>(size);
    msg.info.height = 1;
    // A few untimed round trips at this size first (allocations, fragment buffers).
    for (int i = 0; i < 5; ++i) {
      msg.header.stamp.nanosec = ++seq;
      (void)pub.value()->publish(msg);
      (void)replies.waitFor(seq, 1000ms);
    }
    SizeResult r;
    r.size_bytes = size;
    const int n = iterationsFor(config, size);
    r.one_way_us.reserve(static_cast<std::size_t>(n));
    const auto start = Clock::now();
    for (int i = 0; i < n; ++i) {
      msg.header.stamp.nanosec = ++seq;
      const auto t0 = Clock::now();
      if (auto s = pub.value()->publish(msg); !s) return std::printf("FAIL %s\n", s.message().c_str()), 1;
      if (!replies.waitFor(seq, 1000ms)) {
        ++r.lost;
        continue;
      }
      r.one_way_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2);
    }
    r.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    printResult(r);
  }
  std::printf("DONE\n");
  std::fflush(stdout);
  return 0;
}

}  // namespace dtrrt::bench
