// The bridge process: a DDS participant that turns the node set's topics into Foxglove channels, and clients'
// goals into goal_pose.
#pragma once

#include <algorithm>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "bridge_params.hpp"
#include "dtrrt/expected.hpp"
#include "dtrrt/runtime/throttled_log.hpp"
#include "dtrrt/transport/transport.hpp"
#include "foxglove_adapter.hpp"
#include "ws_server.hpp"

namespace dtrrt::bridge {

class BridgeNode {
 public:
  static Expected<std::unique_ptr<BridgeNode>> create(const BridgeParams& params,
                                                      const transport::TransportOptions& transport);
  int run();

 private:
  explicit BridgeNode(BridgeParams params) : params_(std::move(params)) {}
  Expected<void> connect(const transport::TransportOptions& transport);
  std::pair<StatusLevel, std::string> onClientPublish(const ClientPublish& message);
  void send(Channel channel, const msgs::builtin_interfaces::Time& stamp, std::string payload);
  bool wanted(Channel channel) const { return server_->wanted(static_cast<std::uint32_t>(channel)); }
  // The throttled channels (map, trees), from the latest samples, at their rates.
  void flushThrottled(double now);

  BridgeParams params_;
  std::unique_ptr<WsServer> server_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Publisher<msgs::geometry_msgs::PoseStamped>> goalPub_;
  std::vector<std::shared_ptr<void>> subscriptions_;

  std::mutex mutex_;  // guards what DDS callbacks hand to the run loop
  std::optional<msgs::nav_msgs::OccupancyGrid> map_;
  bool mapDirty_ = false;
  std::optional<msgs::dtrrt_msgs::PlannerTrees> trees_;
  msgs::geometry_msgs::Transform laserMount_;  // base_link -> laser, from tf_static
  // At most `hz` on average. A slot is a period after the previous slot, not after the previous send, so a
  // source at the limit rate with some jitter is sent at once rather than a period late.
  struct RateSlot {
    double next = -1e9;
    bool take(double now, double hz) {
      if (now < next) return false;
      next = std::max(next + 1.0 / hz, now - 0.5 / hz);
      return true;
    }
  };
  RateSlot mapSlot_;
  RateSlot treesSlot_;
  std::uint64_t goalsSent_ = 0;
  runtime::ThrottledLog refusals_;
};

}  // namespace dtrrt::bridge
