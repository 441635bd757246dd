#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "dtrrt/atomic_file.hpp"

namespace dtrrt::bench {
namespace {

const Row* find(const std::vector<Row>& rows, const std::string& pair, std::size_t size) {
  for (const auto& r : rows) {
    if (r.pair == pair && r.size_bytes == size) return &r;
  }
  return nullptr;
}

std::string sizeLabel(std::size_t s) {
  if (s >= 1048576 && s % 1048576 == 0) return std::to_string(s / 1048576) + " MiB";
  if (s >= 1024 && s % 1024 == 0) return std::to_string(s / 1024) + " KiB";
  return std::to_string(s) + " B";
}

}  // namespace

void printTable(const std::vector<Row>& rows, bool shm) {
  std::printf("\nOne-way latency = round trip / 2, loopback, two processes%s.\n",
              shm ? ", Fast DDS with shared memory" : ", UDP only");
  std::printf("%-22s %9s %9s %9s %9s %11s %8s %8s %5s\n", "pair", "size", "p50 us", "p90 us", "p99 us",
              "msgs/s", "p50/raw", "p99/raw", "lost");
  for (const auto& r : rows) {
    const Row* raw = find(rows, "raw_udp", r.size_bytes);
    auto ratio = [&](double v, double base) { return raw && base > 0 ? v / base : NAN; };
    std::printf("%-22s %9s %9.1f %9.1f %9.1f %11.0f %8.2f %8.2f %5d\n", r.pair.c_str(),
                sizeLabel(r.size_bytes).c_str(), r.p50_us, r.p90_us, r.p99_us, r.throughput_msgs_s,
                ratio(r.p50_us, raw ? raw->p50_us : 0), ratio(r.p99_us, raw ? raw->p99_us : 0), r.lost);
  }
  std::printf("\nTargets: 1 KiB p50 <= 1.5 x raw UDP and p99 <= 100 us; 1 MiB p99 <= 5 ms.\n");
  for (const auto& r : rows) {
    if (r.pair == "raw_udp") continue;
    if (r.size_bytes == 1024) {
      const Row* raw = find(rows, "raw_udp", 1024);
      const double ratio = raw && raw->p50_us > 0 ? r.p50_us / raw->p50_us : NAN;
      std::printf("  %-22s 1 KiB: p50 %.2f x raw %s, p99 %.1f us %s\n", r.pair.c_str(), ratio,
                  ratio <= 1.5 ? "met" : "MISSED", r.p99_us, r.p99_us <= 100 ? "met" : "MISSED");
    }
    if (r.size_bytes == 1048576) {
      std::printf("  %-22s 1 MiB: p99 %.0f us %s\n", r.pair.c_str(), r.p99_us,
                  r.p99_us <= 5000 ? "met" : "MISSED");
    }
  }
  std::fflush(stdout);
}

std::string writeCsv(const std::string& path, const std::vector<Row>& rows) {
  std::string text = "pair,size_bytes,p50_us,p90_us,p99_us,throughput_msgs_s\n";
  for (const auto& r : rows) {
    char line[256];
    std::snprintf(line, sizeof line, "%s,%zu,%.2f,%.2f,%.2f,%.1f\n", r.pair.c_str(), r.size_bytes, r.p50_us,
                  r.p90_us, r.p99_us, r.throughput_msgs_s);
    text += line;
  }
  auto written = writeFileAtomically(path, text);
  return written ? "" : written.error();
}

}  // namespace dtrrt::bench
