// transport_peer: one side of a DDS test, run as its own process by transport_tests.
// It prints one line per fact (READY, PUBLISHED, OK ..., FAIL ...) and exits 0 on success, 1 on failure,
// 3 when its own watchdog fires.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/transport.hpp"
#include "peer_scenarios.hpp"

int main(int argc, char** argv) {
  CLI::App app{"transport test peer"};
  dtrrt::testing::PeerArgs args;
  dtrrt::transport::addTransportOptions(app, args.transport);
  app.add_option("--scenario", args.scenario,
                 "roundtrip, latemap, deadline, liveliness, domain, ros2in, ros2out, service, graph")
      ->required();
  app.add_option("--role", args.role, "pub or sub (service: server or client)")
      ->required()
      ->check(CLI::IsMember({"pub", "sub"}));
  app.add_option("--seed", args.seed, "sample seed");
  app.add_option("--timeout-s", args.timeout_s, "watchdog: exit 3 after this long");
  CLI11_PARSE(app, argc, argv);

  // Whatever happens (a DDS call that hangs included), the process is gone after the timeout.
  std::thread([t = args.timeout_s] {
    std::this_thread::sleep_for(std::chrono::duration<double>(t));
    std::printf("FAIL watchdog after %.1f s\n", t);
    std::fflush(stdout);
    std::_Exit(3);
  }).detach();

  const int rc = dtrrt::testing::runScenario(args);
  std::fflush(stdout);
  std::_Exit(rc);  // skip DDS teardown: the tests check behaviour, not shutdown
}
