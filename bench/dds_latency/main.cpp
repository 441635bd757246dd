// dds_latency_bench: one-way latency (RTT / 2) and message rate of a ping-pong between two processes on
// loopback, for every vendor pair and a raw UDP baseline, in one run. It re-executes itself for each side
// (hidden --role) and kills every child it starts.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "dtrrt/proc/child_process.hpp"
#include "dtrrt/transport/cli.hpp"
#include "report.hpp"
#include "roles.hpp"

namespace {

using namespace std::chrono_literals;
using namespace dtrrt::bench;
using dtrrt::proc::ChildProcess;
namespace tr = dtrrt::transport;

const std::vector<std::string> kAllPairs = {"raw_udp", "fastdds-fastdds", "fastdds-cyclonedds",
                                            "cyclonedds-fastdds", "cyclonedds-cyclonedds"};

struct Args {
  std::vector<std::size_t> sizes{64, 1024, 102400, 1048576};
  std::string pairs = "all";
  std::string csv;
  PingConfig ping;
  int domain_base = 200;  // tests use 10..119; the demo keeps clear of them
  bool shm = false;
  double pair_timeout_s = 120;
  int late_map_readers = 0;          // > 0: the late-joiner map measurement instead of the ping-pong
  std::size_t late_map_cells = 16'000'000;
  // hidden roles
  std::string role;
  tr::TransportOptions dds;
  int port = 0;
};

std::string self() {
  return "/proc/self/exe";
}

std::string joinSizes(const std::vector<std::size_t>& s) {
  std::string out;
  for (auto v : s) out += (out.empty() ? "" : ",") + std::to_string(v);
  return out;
}

std::vector<Row> parseResults(const std::string& pair, const std::string& output) {
  std::vector<Row> rows;
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("RESULT ", 0) != 0) continue;
    Row r;
    r.pair = pair;
    std::istringstream f(line.substr(7));
    f >> r.size_bytes >> r.p50_us >> r.p90_us >> r.p99_us >> r.throughput_msgs_s >> r.lost;
    rows.push_back(r);
  }
  return rows;
}

std::vector<std::string> pingArgs(const Args& a) {
  return {"--sizes",
          joinSizes(a.sizes),
          "--iterations",
          std::to_string(a.ping.iterations_small),
          "--iterations-large",
          std::to_string(a.ping.iterations_large)};
}

// Runs one pair; an empty result means it failed (the reason is logged).
std::vector<Row> runPair(const Args& a, const std::string& pair, int domain) {
  std::vector<std::string> pong_argv{self(), "--role"};
  std::vector<std::string> ping_argv{self(), "--role"};
  if (pair == "raw_udp") {
    pong_argv.push_back("udp-pong");
    ping_argv.push_back("udp-ping");
  } else {
    const auto dash = pair.find('-');
    pong_argv.insert(pong_argv.end(),
                     {"pong", "--dds", pair.substr(dash + 1), "--domain", std::to_string(domain)});
    ping_argv.insert(ping_argv.end(),
                     {"ping", "--dds", pair.substr(0, dash), "--domain", std::to_string(domain)});
    if (a.shm) pong_argv.push_back("--dds-shm"), ping_argv.push_back("--dds-shm");
  }
  auto pong = ChildProcess::spawn(pong_argv);
  if (!pong || !pong->waitForLine("READY", 15s)) {
    spdlog::error("{}: the pong process did not start: {}", pair, pong ? pong->output() : "spawn failed");
    return {};
  }
  if (pair == "raw_udp") {
    const auto at = pong->output().find("READY ");
    ping_argv.insert(ping_argv.end(),
                     {"--port", pong->output().substr(at + 6, pong->output().find('\n', at) - at - 6)});
  }
  for (auto& s : pingArgs(a)) ping_argv.push_back(s);
  auto ping = ChildProcess::spawn(ping_argv);
  if (!ping) return {};
  const auto rc = ping->waitExit(std::chrono::milliseconds(static_cast<int>(a.pair_timeout_s * 1000)));
  if (rc != 0) {
    spdlog::error("{}: the ping process {} : {}", pair,
                  rc ? "failed (exit " + std::to_string(*rc) + ")" : "timed out", ping->output());
  }
  return parseResults(pair, ping->output());
}

// The map to late joiners: per DDS pair (writer vendor first), one writer and `late_map_readers` readers
// started one after another, each a new process.
int lateMap(const Args& a, const std::vector<std::string>& pairs) {
  std::printf("%-22s %8s %14s %14s %14s  target: delivery <= 250 ms\n", "writer-reader", "cells",
              "discovery p50", "delivery p50", "delivery max");
  bool ok = true;
  int domain = a.domain_base;
  for (const auto& pair : pairs) {
    if (pair == "raw_udp") continue;
    const auto dash = pair.find('-');
    const std::string d = std::to_string(domain++);
    auto writer = ChildProcess::spawn({self(), "--role", "map-writer", "--dds", pair.substr(0, dash), "--domain", d,
                                       "--late-map-cells", std::to_string(a.late_map_cells)});
    if (!writer || !writer->waitForLine("READY", 15s)) {
      spdlog::error("{}: the map writer did not start: {}", pair, writer ? writer->output() : "spawn failed");
      ok = false;
      continue;
    }
    std::vector<double> discovery, delivery;
    std::size_t cells = 0;
    for (int k = 0; k < a.late_map_readers; ++k) {
      auto reader = ChildProcess::spawn({self(), "--role", "map-reader", "--dds", pair.substr(dash + 1), "--domain", d});
      if (!reader) continue;
      (void)reader->waitExit(30s);
      std::istringstream in(reader->output());
      for (std::string line; std::getline(in, line);) {
        if (line.rfind("LATE ", 0) != 0) continue;
        double disc = 0, del = 0;
        std::istringstream(line.substr(5)) >> cells >> disc >> del;
        discovery.push_back(disc);
        delivery.push_back(del);
      }
    }
    if (delivery.empty()) {
      spdlog::error("{}: no reader got the map", pair);
      ok = false;
      continue;
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const double worst = *std::max_element(delivery.begin(), delivery.end());
    std::printf("%-22s %8zu %11.1f ms %11.1f ms %11.1f ms  %s (%zu readers)\n", pair.c_str(), cells,
                median(discovery), median(delivery), worst, median(delivery) <= 250.0 ? "met" : "MISSED",
                delivery.size());
  }
  return ok ? 0 : 1;
}

int orchestrate(const Args& a) {
  std::vector<std::string> pairs;
  if (a.pairs == "all") {
    pairs = kAllPairs;
  } else {
    std::istringstream in(a.pairs);
    for (std::string p; std::getline(in, p, ',');) {
      if (std::find(kAllPairs.begin(), kAllPairs.end(), p) == kAllPairs.end()) {
        spdlog::error(
            "unknown pair '{}'; pairs are all or a list of: raw_udp, fastdds-fastdds, fastdds-cyclonedds, "
            "cyclonedds-fastdds, cyclonedds-cyclonedds",
            p);
        return 2;
      }
      pairs.push_back(p);
    }
  }
  if (a.late_map_readers > 0) return lateMap(a, pairs);
  std::vector<Row> rows;
  bool all_ok = true;
  int domain = a.domain_base;
  for (const auto& pair : pairs) {
    std::fprintf(stderr, "running %s ...\n", pair.c_str());
    auto r = runPair(a, pair, domain++);  // a fresh domain per pair: no stale endpoints from the last one
    all_ok = all_ok && r.size() == a.sizes.size();
    rows.insert(rows.end(), r.begin(), r.end());
  }
  printTable(rows, a.shm);
  if (!a.csv.empty()) {
    if (auto s = writeCsv(a.csv, rows); !s.empty()) {
      spdlog::error("{}", s);
      return 1;
    }
    std::printf("CSV written to %s\n", a.csv.c_str());
  }
  return all_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS ping-pong latency on loopback, every vendor pair plus raw UDP"};
  Args a;
  app.add_option("--sizes", a.sizes, "payload sizes in bytes")->delimiter(',');
  app.add_option("--pairs", a.pairs,
                 "all, or a comma list of raw_udp, fastdds-fastdds, fastdds-cyclonedds, "
                 "cyclonedds-fastdds, cyclonedds-cyclonedds (ping side first)");
  app.add_option("--csv", a.csv, "write pair,size_bytes,p50_us,p90_us,p99_us,throughput_msgs_s to this file");
  app.add_option("--iterations", a.ping.iterations_small, "round trips per size up to 64 KB");
  app.add_option("--iterations-large", a.ping.iterations_large, "round trips per size above 64 KB");
  app.add_option("--domain-base", a.domain_base, "first DDS domain id (one per pair)")
      ->check(CLI::Range(0, 228));
  app.add_flag("--dds-shm", a.shm, "Fast DDS: add the shared-memory transport");
  app.add_option("--pair-timeout-s", a.pair_timeout_s, "give up on a pair after this long");
  app.add_option("--late-map", a.late_map_readers,
                 "instead of the ping-pong: a 16 MiB map to this many late-joining readers per pair "
                 "(writer vendor first)")
      ->check(CLI::Range(1, 100));
  app.add_option("--late-map-cells", a.late_map_cells, "cells of that map")->check(CLI::Range(4000, 16'000'000));
  app.add_option("--role", a.role)->group("");  // hidden: the child processes
  app.add_option("--dds", a.dds.vendor)
      ->transform(CLI::CheckedTransformer(std::map<std::string, tr::Vendor>{
          {"fastdds", tr::Vendor::kFastDds}, {"cyclonedds", tr::Vendor::kCycloneDds}}))
      ->group("");
  app.add_option("--domain", a.dds.domain)->group("");
  app.add_option("--port", a.port)->group("");
  CLI11_PARSE(app, argc, argv);

  if (a.role.empty()) return orchestrate(a);
  // Children: die with the parent, and never outlive a generous timeout.
  std::thread([t = a.pair_timeout_s + 30] {
    std::this_thread::sleep_for(std::chrono::duration<double>(t));
    std::_Exit(3);
  }).detach();
  a.ping.sizes = a.sizes;
  a.dds.shared_memory = a.shm;
  a.dds.participant_name = "dds_latency_bench_" + a.role;
  int rc = 2;
  if (a.role == "pong") rc = runDdsPong(a.dds);
  if (a.role == "ping") rc = runDdsPing(a.dds, a.ping);
  if (a.role == "map-writer") rc = runMapWriter(a.dds, a.late_map_cells);
  if (a.role == "map-reader") rc = runMapReader(a.dds);
  if (a.role == "udp-pong") rc = runUdpPong();
  if (a.role == "udp-ping") rc = runUdpPing(a.port, a.ping);
  std::fflush(stdout);
  std::_Exit(rc);  // skip DDS teardown (it has hung before); the parent kills the pong side anyway
}
