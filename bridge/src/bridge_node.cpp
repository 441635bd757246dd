#include "bridge_node.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>

#include "dtrrt/runtime/grid_msgs.hpp"
#include "dtrrt/runtime/node_runtime.hpp"

namespace dtrrt::bridge {
namespace {

template <typename T>
std::string keep(Expected<std::unique_ptr<T>>&& r, std::vector<std::shared_ptr<void>>& into,
                 const char* what) {
  if (!r) return std::string(what) + ": " + r.error() + "; ";
  into.push_back(std::shared_ptr<T>(std::move(r).value()));
  return "";
}

}  // namespace

Expected<std::unique_ptr<BridgeNode>> BridgeNode::create(const BridgeParams& params,
                                                         const transport::TransportOptions& transport) {
  using R = Expected<std::unique_ptr<BridgeNode>>;
  std::unique_ptr<BridgeNode> node(new BridgeNode(params));
  WsServerOptions ws;
  ws.bind = params.bind;
  ws.port = static_cast<std::uint16_t>(params.port);
  ws.clientBufferBytes = std::size_t(params.client_buffer_kib) << 10;
  ws.maxClientFrameBytes = std::size_t(params.max_client_frame_kib) << 10;
  ws.name = "dtrrt bridge (" + transport.ns + ")";
  BridgeNode* self = node.get();
  auto server = WsServer::start(ws, [self](const ClientPublish& m) { return self->onClientPublish(m); });
  if (!server) return R::failure(server.error());
  node->server_ = std::move(server.value());
  if (auto err = node->connect(transport); !err) return R::failure(err.error());
  return node;
}

void BridgeNode::send(Channel channel, const msgs::builtin_interfaces::Time& stamp, std::string payload) {
  const std::int64_t ns = runtime::toNs(stamp);
  server_->publish(static_cast<std::uint32_t>(channel), ns > 0 ? std::uint64_t(ns) : 0,
                   std::make_shared<const std::string>(std::move(payload)));
}

Expected<void> BridgeNode::connect(const transport::TransportOptions& transport) {
  auto participant = transport::Participant::create(transport);
  if (!participant) return Error{"DDS participant: " + participant.error()};
  participant_ = std::move(participant.value());
  auto& p = *participant_;
  using transport::QosProfile;
  using namespace msgs;
  auto goal = p.createPublisher<geometry_msgs::PoseStamped>("goal_pose", QosProfile::kGoal);
  if (!goal) return Error{"goal_pose: " + goal.error()};
  goalPub_ = std::move(goal.value());

  std::string err;
  err +=
      keep(p.createSubscriber<nav_msgs::OccupancyGrid>(
               "map", QosProfile::kMap,
               std::function<void(const nav_msgs::OccupancyGrid&)>([this](const nav_msgs::OccupancyGrid& m) {
                 if (auto ok = runtime::gridFromMsg(m); !ok) {
                   refusals_.warn("map", "map ignored: " + ok.error());
                   return;
                 }
                 {
                   std::lock_guard<std::mutex> lock(mutex_);
                   map_ = m;
                   mapDirty_ = true;
                 }
                 runtime::wakeSleepers();
               })),
           subscriptions_, "map");
  transport::QosSettings updatesQos = transport::readerQos(QosProfile::kMap);
  updatesQos.depth = 64;
  err += keep(p.createSubscriber<map_msgs::OccupancyGridUpdate>(
                  "map_updates", updatesQos,
                  std::function<void(const map_msgs::OccupancyGridUpdate&)>(
                      [this](const map_msgs::OccupancyGridUpdate& u) {
                        std::lock_guard<std::mutex> lock(mutex_);
                        if (!map_) return;
                        if (auto ok = patchMap(*map_, u); !ok) {
                          refusals_.warn("map_updates", ok.error());
                          return;
                        }
                        mapDirty_ = true;
                      })),
              subscriptions_, "map_updates");
  err +=
      keep(p.createSubscriber<geometry_msgs::PoseWithCovarianceStamped>(
               params_.pose_topic, QosProfile::kSensor,
               std::function<void(const geometry_msgs::PoseWithCovarianceStamped&)>(
                   [this](const geometry_msgs::PoseWithCovarianceStamped& m) {
                     if (!runtime::isFinite(m.pose.pose)) {
                       refusals_.warn("pose", params_.pose_topic + " ignored: a coordinate is not finite");
                       return;
                     }
                     if (wanted(Channel::kTf)) {
                       send(Channel::kTf, m.header.stamp, frameTransformMessage(m, params_.robot_frame_id));
                     }
                     if (wanted(Channel::kRobotPose))
                       send(Channel::kRobotPose, m.header.stamp, poseInFrameMessage(m));
                   })),
           subscriptions_, "pose");
  err += keep(p.createSubscriber<tf2_msgs::TFMessage>(
                  "tf_static", QosProfile::kMap,
                  std::function<void(const tf2_msgs::TFMessage&)>([this](const tf2_msgs::TFMessage& m) {
                    for (const auto& t : m.transforms) {
                      if (t.header.frame_id != params_.robot_frame_id) continue;
                      std::lock_guard<std::mutex> lock(mutex_);
                      laserMount_ = t.transform;
                    }
                  })),
              subscriptions_, "tf_static");
  err += keep(p.createSubscriber<sensor_msgs::LaserScan>(
                  "scan", QosProfile::kSensor,
                  std::function<void(const sensor_msgs::LaserScan&)>([this](const sensor_msgs::LaserScan& m) {
                    if (!wanted(Channel::kScan)) return;
                    geometry_msgs::Transform mount;
                    {
                      std::lock_guard<std::mutex> lock(mutex_);
                      mount = laserMount_;
                    }
                    send(Channel::kScan, m.header.stamp, laserScanMessage(m, params_.robot_frame_id, mount));
                  })),
              subscriptions_, "scan");
  err += keep(p.createSubscriber<dtrrt_msgs::Trajectory>(
                  "trajectory", QosProfile::kTrajectory,
                  std::function<void(const dtrrt_msgs::Trajectory&)>([this](const dtrrt_msgs::Trajectory& m) {
                    send(Channel::kTrajectory, m.header.stamp, trajectoryMessage(m, params_.frame_id));
                  })),
              subscriptions_, "trajectory");
  err += keep(p.createSubscriber<nav_msgs::Path>(
                  "plan", QosProfile::kTrajectory,
                  std::function<void(const nav_msgs::Path&)>([this](const nav_msgs::Path& m) {
                    send(Channel::kPlan, m.header.stamp, pathMessage(m));
                  })),
              subscriptions_, "plan");
  err += keep(
      p.createSubscriber<dtrrt_msgs::PlannerTrees>(
          "planner_trees", QosProfile::kMap,
          std::function<void(const dtrrt_msgs::PlannerTrees&)>([this](const dtrrt_msgs::PlannerTrees& m) {
            {
              std::lock_guard<std::mutex> lock(mutex_);
              trees_ = m;
            }
            runtime::wakeSleepers();  // the run loop sends it now, if its rate allows
          })),
      subscriptions_, "planner_trees");
  err += keep(
      p.createSubscriber<dtrrt_msgs::PlannerStatus>(
          "planner_status", QosProfile::kCommand,
          std::function<void(const dtrrt_msgs::PlannerStatus&)>([this](const dtrrt_msgs::PlannerStatus& m) {
            send(Channel::kPlannerStatus, m.header.stamp, plannerStatusJson(m));
          })),
      subscriptions_, "planner_status");
  err += keep(p.createSubscriber<dtrrt_msgs::SimStatus>(
                  "sim_status", QosProfile::kSensor,
                  std::function<void(const dtrrt_msgs::SimStatus&)>([this](const dtrrt_msgs::SimStatus& m) {
                    send(Channel::kSimStatus, m.header.stamp, simStatusJson(m));
                  })),
              subscriptions_, "sim_status");
  err += keep(p.createSubscriber<dtrrt_msgs::ControllerStatus>(
                  "controller_status", QosProfile::kSensor,
                  std::function<void(const dtrrt_msgs::ControllerStatus&)>(
                      [this](const dtrrt_msgs::ControllerStatus& m) {
                        send(Channel::kControllerStatus, m.header.stamp, controllerStatusJson(m));
                      })),
              subscriptions_, "controller_status");
  return failIfAny(err);
}

std::pair<StatusLevel, std::string> BridgeNode::onClientPublish(const ClientPublish& message) {
  std::optional<MapExtent> extent;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (map_) extent = extentOf(*map_);
  }
  auto goal = goalFromClient(message, extent);
  if (!goal) return {StatusLevel::kError, goal.error() + "; no goal was sent"};
  if (auto sent = goalPub_->publish(*goal); !sent) {
    return {StatusLevel::kError, "goal: could not publish on goal_pose: " + sent.error()};
  }
  ++goalsSent_;
  const auto& p = goal->pose;
  const std::string text =
      fmt::format("goal sent: ({:.2f}, {:.2f}, {:.2f} rad) on goal_pose{}", p.position.x, p.position.y,
                  runtime::yawOf(p.orientation), extent ? "" : " (no map yet: not checked against one)");
  spdlog::info("{}", text);
  return {StatusLevel::kInfo, text};
}

void BridgeNode::flushThrottled(double now) {
  std::optional<msgs::nav_msgs::OccupancyGrid> map;
  std::optional<msgs::dtrrt_msgs::PlannerTrees> trees;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (mapDirty_ && mapSlot_.take(now, params_.map_rate_hz)) {
      map = map_;
      mapDirty_ = false;
    }
    if (trees_ && treesSlot_.take(now, params_.trees_rate_hz)) {
      trees = std::move(trees_);
      trees_.reset();
    }
  }
  // Encoded here, on the run loop, so that a 16 MiB map never holds up a DDS thread.
  if (map) send(Channel::kMap, map->header.stamp, gridMessage(*map));
  if (trees) {
    send(Channel::kTrees, trees->header.stamp,
         treesMessage(*trees, params_.frame_id, static_cast<std::size_t>(params_.trees_max_points)));
  }
}

int BridgeNode::run() {
  const std::string host =
      params_.bind.find(':') != std::string::npos ? "[" + params_.bind + "]" : params_.bind;
  const std::string address = host + ":" + std::to_string(server_->port());
  spdlog::info("bridge ready: Foxglove ws://{} (subprotocol {}), viewer http://{}/", address, kSubprotocol,
               address);
  auto lastStats = std::chrono::steady_clock::now();
  while (!runtime::stopRequested()) {
    flushThrottled(runtime::wallSeconds());
    if (std::chrono::steady_clock::now() - lastStats > std::chrono::seconds(30)) {
      lastStats = std::chrono::steady_clock::now();
      const auto s = server_->stats();
      spdlog::info(
          "clients {} | frames sent {} | dropped for slow clients {} | bad client inputs {} | goals {}",
          s.clients, s.framesSent, s.framesDropped, s.badInputs, goalsSent_);
    }
    runtime::sleepUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(20));
  }
  spdlog::info("bridge stopping");
  return 0;
}

}  // namespace dtrrt::bridge
