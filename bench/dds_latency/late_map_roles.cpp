// The map to a late joiner: a writer publishes one 16 MiB OccupancyGrid with the map QoS (reliable,
// transient-local), and a reader process that starts afterwards times how long the map takes to reach it.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "dtrrt/transport/transport.hpp"
#include "roles.hpp"

namespace dtrrt::bench {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Grid = msgs::nav_msgs::OccupancyGrid;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

int runMapWriter(const transport::TransportOptions& options, std::size_t cells) {
  auto p = transport::Participant::create(options);
  if (!p) return std::printf("FAIL %s\n", p.error().c_str()), 1;
  auto pub = p.value()->createPublisher<Grid>("bench/map", transport::qos(transport::QosProfile::kMap));
  if (!pub) return std::printf("FAIL %s\n", pub.error().c_str()), 1;
  Grid map;
  map.header.frame_id = "map";
  map.info.resolution = 0.025F;
  map.info.width = 4000;
  map.info.height = static_cast<uint32_t>(cells / 4000);
  map.data.assign(static_cast<std::size_t>(map.info.width) * map.info.height, 0);
  for (std::size_t k = 0; k < map.data.size(); k += 97) map.data[k] = 100;
  if (auto s = pub.value()->publish(map); !s) return std::printf("FAIL %s\n", s.error().c_str()), 1;
  std::printf("READY\n");
  std::fflush(stdout);
  for (;;) std::this_thread::sleep_for(1h);  // the bench kills this process
}

int runMapReader(const transport::TransportOptions& options) {
  const auto t0 = Clock::now();
  auto p = transport::Participant::create(options);
  if (!p) return std::printf("FAIL %s\n", p.error().c_str()), 1;
  std::atomic<double> gotMs{-1.0};
  std::atomic<std::size_t> cells{0};
  auto sub = p.value()->createSubscriber<Grid>("bench/map", transport::qos(transport::QosProfile::kMap),
                                               [&](const Grid& g) {
                                                 cells = g.data.size();
                                                 gotMs = msSince(t0);
                                               });
  if (!sub) return std::printf("FAIL %s\n", sub.error().c_str()), 1;
  double matchedMs = -1.0;
  while (msSince(t0) < 20000.0 && gotMs.load() < 0.0) {
    if (matchedMs < 0.0 && sub.value()->matchedCount() > 0) matchedMs = msSince(t0);
    std::this_thread::sleep_for(200us);
  }
  if (gotMs.load() < 0.0) return std::printf("FAIL no map within 20 s\n"), 1;
  if (matchedMs < 0.0) matchedMs = gotMs.load();
  // matched -> sample is the delivery; start -> matched is discovery.
  std::printf("LATE %zu %.2f %.2f\n", cells.load(), matchedMs, gotMs.load() - matchedMs);
  std::fflush(stdout);
  return 0;
}

}  // namespace dtrrt::bench
