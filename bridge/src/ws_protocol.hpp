// The Foxglove WebSocket protocol (foxglove.websocket.v1) as plain functions and one per-client state, with
// no sockets: what a client may send, what the server answers, and the binary frame layouts.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "channels.hpp"
#include "dtrrt/expected.hpp"

namespace dtrrt::bridge {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

std::string serverInfoJson(const std::string& name, const std::string& sessionId);
std::string advertiseJson(const std::vector<ChannelSpec>& channels);
std::string statusJson(StatusLevel level, const std::string& message);

// Message Data: opcode 1, u32 LE subscription id, u64 LE receive time (ns), then the payload.
inline constexpr std::size_t kMessageDataHeaderBytes = 13;
std::string messageDataFrame(std::uint32_t subscriptionId, std::uint64_t stampNs, std::string_view payload);

// A channel a client advertised, to publish on (capability clientPublish).
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schemaName;
};

// A client's Client Message Data, resolved to the channel it advertised.
struct ClientPublish {
  ClientChannel channel;
  std::string payload;
};

// What the server does after a client's text frame.
struct TextReply {
  std::vector<std::string> statuses;              // status messages for that client (errors, warnings)
  std::vector<std::uint32_t> subscribedChannels;  // channels newly subscribed: send them their latest message
};

// One connected client: its subscriptions and its advertised channels. Every malformed or unexpected input is
// answered with an error status that names it, and leaves the state as it was.
class ClientSession {
 public:
  explicit ClientSession(std::size_t maxBinaryBytes) : maxBinaryBytes_(maxBinaryBytes) {}

  TextReply onText(std::string_view text);
  // A client binary frame; an error names what was wrong with it.
  Expected<ClientPublish> onBinary(std::string_view frame) const;

  // The client's subscription id for a channel, if it subscribed.
  std::optional<std::uint32_t> subscriptionFor(std::uint32_t channelId) const;
  std::size_t subscriptionCount() const { return subscriptions_.size(); }

 private:
  TextReply subscribe(const void* json);
  TextReply unsubscribe(const void* json);
  TextReply advertise(const void* json);
  TextReply unadvertise(const void* json);

  std::size_t maxBinaryBytes_;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel id
  std::map<std::uint32_t, std::uint32_t> byChannel_;      // channel id -> subscription id
  std::map<std::uint32_t, ClientChannel> clientChannels_;
};

}  // namespace dtrrt::bridge
