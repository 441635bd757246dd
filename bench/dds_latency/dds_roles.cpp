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

// Sequence numbers travel in header.stamp.nanosec. The reply callback sends the next ping itself, so a round
// trip costs no extra thread wake-up on the ping side (the pong side echoes from its callback too).
class PingLoop {
 public:
  explicit PingLoop(transport::Publisher<Grid>* pub) : pub_(pub) {}

  // Runs n timed round trips of msg; returns the one-way times and how many pings got no reply in 1 s.
  SizeResult run(Grid msg, int n) {
    SizeResult r;
    r.size_bytes = msg.data.size();
    std::unique_lock l(m_);
    msg_ = std::move(msg);
    result_ = &r;
    remaining_ = n;
    const auto start = Clock::now();
    sendLocked();
    while (remaining_ > 0) {
      const int before = remaining_;
      if (!cv_.wait_for(l, 1s, [&] { return remaining_ == 0; }) && remaining_ == before) {
        ++r.lost;  // the ping or its pong vanished: count it and go on
        --remaining_;
        if (remaining_ > 0) sendLocked();
      }
    }
    r.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    result_ = nullptr;
    return r;
  }

  void onReply(const Grid& g) {
    const auto now = Clock::now();
    std::lock_guard l(m_);
    if (result_ == nullptr || g.header.stamp.nanosec != seq_) return;  // warm-up leftovers, late replies
    result_->one_way_us.push_back(std::chrono::duration<double, std::micro>(now - sent_at_).count() / 2);
    if (--remaining_ > 0)
      sendLocked();
    else
      cv_.notify_one();
  }

 private:
  void sendLocked() {
    msg_.header.stamp.nanosec = ++seq_;
    sent_at_ = Clock::now();
    if (auto s = pub_->publish(msg_); !s) spdlog::warn("ping: {}", s.error());
  }

  transport::Publisher<Grid>* pub_;
  std::mutex m_;
  std::condition_variable cv_;
  Grid msg_;
  SizeResult* result_ = nullptr;
  int remaining_ = 0;
  uint32_t seq_ = 0;
  Clock::time_point sent_at_;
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
  if (!p) return std::printf("FAIL %s\n", p.error().c_str()), 1;
  auto pub = p.value()->createPublisher<Grid>("bench/pong", benchQos());
  if (!pub) return std::printf("FAIL %s\n", pub.error().c_str()), 1;
  auto* echo = pub.value().get();
  auto sub = p.value()->createSubscriber<Grid>("bench/ping", benchQos(), [echo](const Grid& g) {
    if (auto s = echo->publish(g); !s) spdlog::warn("pong: {}", s.error());
  });
  if (!sub) return std::printf("FAIL %s\n", sub.error().c_str()), 1;
  std::printf("READY\n");
  std::fflush(stdout);
  for (;;) std::this_thread::sleep_for(1h);  // the bench kills this process
}

int runDdsPing(const transport::TransportOptions& options, const PingConfig& config) {
  auto p = transport::Participant::create(options);
  if (!p) return std::printf("FAIL %s\n", p.error().c_str()), 1;
  auto pub = p.value()->createPublisher<Grid>("bench/ping", benchQos());
  if (!pub) return std::printf("FAIL %s\n", pub.error().c_str()), 1;
  PingLoop loop(pub.value().get());
  auto sub =
      p.value()->createSubscriber<Grid>("bench/pong", benchQos(), [&](const Grid& g) { loop.onReply(g); });
  if (!sub) return std::printf("FAIL %s\n", sub.error().c_str()), 1;
  if (!waitMatched(*pub.value(), *sub.value(), 15s)) return std::printf("FAIL no match in 15 s\n"), 1;

  Grid msg;
  msg.header.frame_id = "map";
  // Warm-up: "matched" on one side does not mean the other side has matched, so early pings may vanish.
  SizeResult warm = loop.run(msg, config.warmup);
  if (warm.one_way_us.empty()) return std::printf("FAIL warm-up: no pongs\n"), 1;
  for (const std::size_t size : config.sizes) {
    msg.data.assign(size, 42);
    msg.info.width = static_cast<uint32_t>(size);
    msg.info.height = 1;
    (void)loop.run(msg, 5);  // untimed: allocations, fragment buffers
    printResult(loop.run(msg, iterationsFor(config, size)));
  }
  std::printf("DONE\n");
  std::fflush(stdout);
  return 0;
}

}  // namespace dtrrt::bench
