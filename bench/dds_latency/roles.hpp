// The two halves of one ping-pong measurement, each run in its own process (the bench re-executes itself).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "dtrrt/transport/options.hpp"

namespace dtrrt::bench {

struct SizeResult {
  std::size_t size_bytes = 0;
  std::vector<double> one_way_us;  // RTT / 2 of every completed round trip
  double elapsed_s = 0;            // wall time of the measured round trips
  int lost = 0;                    // round trips that timed out
};

struct PingConfig {
  std::vector<std::size_t> sizes;
  int iterations_small = 3000;  // sizes up to 64 KB
  int iterations_large = 300;   // larger sizes
  int warmup = 50;
};

int iterationsFor(const PingConfig& c, std::size_t size);

// DDS: the pinger publishes OccupancyGrid samples whose data holds `size` bytes; the ponger echoes each back.
int runDdsPong(const transport::TransportOptions& options);
int runDdsPing(const transport::TransportOptions& options, const PingConfig& config);

// Raw UDP on 127.0.0.1, chunked into datagrams of at most 60000 bytes.
int runUdpPong();
int runUdpPing(int port, const PingConfig& config);

// The map to a late joiner: the writer publishes one map of `cells` cells (transient-local) and stays; the
// reader, started afterwards, prints "LATE cells discovery_ms delivery_ms" (participant start -> matched,
// matched -> the map in its callback).
int runMapWriter(const transport::TransportOptions& options, std::size_t cells);
int runMapReader(const transport::TransportOptions& options);

// Ping roles print one "RESULT size p50 p90 p99 msgs_per_s lost" line per size.
void printResult(const SizeResult& r);

}  // namespace dtrrt::bench
