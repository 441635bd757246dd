// bridge_bench_feed: the DDS side of the bridge benchmark.
//   feed:   publishes a map once, the robot's pose at --pose-hz and synthetic trees at --trees-hz, each
//   stamped
//           with the wall-clock time it is sent (the bridge puts that stamp in its frames).
//   listen: a plain DDS subscriber of the same topics; prints the sample -> callback latency (the baseline
//   the
//           bridge's sample -> WebSocket frame latency is compared with) as one JSON line when stopped.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>
#include <vector>

#include "dtrrt/runtime/node_runtime.hpp"
#include "dtrrt/transport/cli.hpp"
#include "dtrrt/transport/transport.hpp"

namespace {

using namespace dtrrt;
using msgs::dtrrt_msgs::PlannerTrees;
using msgs::geometry_msgs::PoseWithCovarianceStamped;

PlannerTrees syntheticTrees(int nodes, int edgePoints, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 20.0f);
  PlannerTrees t;
  t.header.frame_id = "map";
  for (int i = 0; i < nodes; ++i) {
    msgs::dtrrt_msgs::WorkspaceNode w;
    w.x = u(rng);
    w.y = u(rng);
    w.parent = i == 0 ? -1 : static_cast<int>(rng() % i);
    t.workspace_nodes.push_back(w);
    msgs::dtrrt_msgs::StateNode s;
    s.x = w.x;
    s.y = w.y;
    s.parent = w.parent;
    s.edge_begin = static_cast<std::uint32_t>(t.edge_points.size());
    s.edge_count = i == 0 ? 0 : static_cast<std::uint32_t>(edgePoints);
    for (int k = 0; i > 0 && k < edgePoints; ++k) t.edge_points.push_back({w.x + 0.01f * k, w.y});
    t.state_nodes.push_back(s);
  }
  return t;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

int feed(transport::Participant& p, double poseHz, double treesHz, int treeNodes, int edgePoints) {
  using transport::QosProfile;
  auto map = p.createPublisher<msgs::nav_msgs::OccupancyGrid>("map", QosProfile::kMap);
  auto pose = p.createPublisher<PoseWithCovarianceStamped>("pose", QosProfile::kSensor);
  auto trees = p.createPublisher<PlannerTrees>("planner_trees", QosProfile::kMap);
  if (!map || !pose || !trees) {
    spdlog::error("cannot create publishers: {}{}{}", map.error(), pose.error(), trees.error());
    return 2;
  }
  msgs::nav_msgs::OccupancyGrid grid;
  grid.header.frame_id = "map";
  grid.info.width = grid.info.height = 400;
  grid.info.resolution = 0.05f;
  grid.data.assign(400 * 400, 0);
  for (std::size_t i = 0; i < grid.data.size(); i += 7) grid.data[i] = 100;
  grid.header.stamp = runtime::wallNow();
  (void)map.value()->publish(grid);
  std::mt19937 rng(1);
  PlannerTrees tree = syntheticTrees(treeNodes, edgePoints, rng);
  spdlog::info("feed ready: pose {} Hz, trees {} Hz ({} nodes, {} edge points)", poseHz, treesHz, treeNodes,
               tree.edge_points.size());
  const auto start = std::chrono::steady_clock::now();
  const auto posePeriod = std::chrono::duration<double>(1.0 / poseHz);
  const auto treesPeriod = std::chrono::duration<double>(1.0 / treesHz);
  auto nextPose = start, nextTrees = start;
  PoseWithCovarianceStamped msg;
  msg.header.frame_id = "map";
  std::uint64_t k = 0;
  while (!runtime::stopRequested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= nextPose) {
      msg.header.stamp = runtime::wallNow();
      msg.pose.pose.position.x = 10.0 + 5.0 * std::cos(0.01 * static_cast<double>(k));
      msg.pose.pose.position.y = 10.0 + 5.0 * std::sin(0.01 * static_cast<double>(k++));
      (void)pose.value()->publish(msg);
      nextPose += std::chrono::duration_cast<std::chrono::steady_clock::duration>(posePeriod);
    }
    if (now >= nextTrees) {
      tree.header.stamp = runtime::wallNow();
      (void)trees.value()->publish(tree);
      nextTrees += std::chrono::duration_cast<std::chrono::steady_clock::duration>(treesPeriod);
    }
    runtime::sleepUntil(std::min(nextPose, nextTrees));
  }
  return 0;
}

int listen(transport::Participant& p) {
  using transport::QosProfile;
  std::mutex mutex;
  std::vector<double> poseMs, treesMs;
  auto age = [](const msgs::builtin_interfaces::Time& stamp) {
    return (runtime::wallSeconds() - runtime::toSeconds(stamp)) * 1e3;
  };
  auto pose = p.createSubscriber<PoseWithCovarianceStamped>(
      "pose", QosProfile::kSensor, std::function<void(const PoseWithCovarianceStamped&)>([&](const auto& m) {
        std::lock_guard<std::mutex> lock(mutex);
        poseMs.push_back(age(m.header.stamp));
      }));
  auto trees = p.createSubscriber<PlannerTrees>("planner_trees", QosProfile::kMap,
                                                std::function<void(const PlannerTrees&)>([&](const auto& m) {
                                                  std::lock_guard<std::mutex> lock(mutex);
                                                  treesMs.push_back(age(m.header.stamp));
                                                }));
  if (!pose || !trees) {
    spdlog::error("cannot create subscribers: {}{}", pose.error(), trees.error());
    return 2;
  }
  spdlog::info("listener ready");
  while (runtime::sleepUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(100))) {
  }
  std::lock_guard<std::mutex> lock(mutex);
  // The first second is discovery and the late-joiner history: not a steady-state latency.
  fmt::print(
      "{{\"listener\": {{\"pose_n\": {}, \"pose_p50_ms\": {:.3f}, \"pose_p99_ms\": {:.3f}, \"trees_n\": {}, "
      "\"trees_p50_ms\": {:.3f}, \"trees_p99_ms\": {:.3f}}}}}\n",
      poseMs.size(), percentile(poseMs, 0.5), percentile(poseMs, 0.99), treesMs.size(),
      percentile(treesMs, 0.5), percentile(treesMs, 0.99));
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  runtime::installStopSignals();
  CLI::App app{
      "bridge_bench_feed: synthetic pose and trees for the bridge benchmark, or a plain DDS listener"};
  std::string mode = "feed";
  double poseHz = 50.0, treesHz = 10.0;
  int treeNodes = 3000, edgePoints = 10;
  app.add_option("mode", mode, "feed or listen")->check(CLI::IsMember({"feed", "listen"}));
  app.add_option("--pose-hz", poseHz, "Pose rate (Hz)")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--trees-hz", treesHz, "Trees rate (Hz)")->check(CLI::Range(0.1, 100.0));
  app.add_option("--tree-nodes", treeNodes, "Nodes per tree")->check(CLI::Range(1, 200000));
  app.add_option("--edge-points", edgePoints, "Points per state edge")->check(CLI::Range(0, 20));
  transport::TransportOptions options;
  options.participant_name = "bridge_bench_" + mode;
  transport::addTransportOptions(app, options);
  CLI11_PARSE(app, argc, argv);
  runtime::setupLogging(options.participant_name, "info");
  auto participant = transport::Participant::create(options);
  if (!participant) {
    spdlog::error("DDS participant: {}", participant.error());
    return 2;
  }
  return mode == "feed" ? feed(*participant.value(), poseHz, treesHz, treeNodes, edgePoints)
                        : listen(*participant.value());
}
