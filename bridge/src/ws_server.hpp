// The WebSocket side of the bridge: a websocketpp server on standalone asio, in a thread of its own. It
// speaks foxglove.websocket.v1 on "/" and serves the viewer's files over HTTP on the same port.
//
// Everything that touches a socket runs on the server's thread. publish() only hands a frame over, so a DDS
// callback never waits on a client. Each client has a bounded send buffer: a frame that does not fit is
// dropped for that client alone, who is told so once a second.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "dtrrt/expected.hpp"
#include "ws_protocol.hpp"

namespace dtrrt::bridge {

struct WsServerOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: any free port (see WsServer::port())
  std::size_t clientBufferBytes = 8u << 20;
  std::size_t maxClientFrameBytes = 64u << 10;
  std::string name = "dtrrt bridge";
};

struct WsServerStats {
  std::uint64_t clients = 0;
  std::uint64_t framesSent = 0;
  std::uint64_t framesDropped = 0;
  std::uint64_t badInputs = 0;
};

class WsServer {
 public:
  // Answers a client's publish: the status to send back (info when done, error naming the problem).
  using ClientPublishHandler = std::function<std::pair<StatusLevel, std::string>(const ClientPublish&)>;

  // Starts listening; fails with a message naming the address when it cannot.
  static Expected<std::unique_ptr<WsServer>> start(const WsServerOptions& options,
                                                   ClientPublishHandler onPublish);
  ~WsServer();
  WsServer(const WsServer&) = delete;
  WsServer& operator=(const WsServer&) = delete;

  // Thread-safe, never blocks on a socket. The payload goes to every client subscribed to the channel, and is
  // kept as the channel's latest message for those who subscribe later.
  void publish(std::uint32_t channelId, std::uint64_t stampNs, std::shared_ptr<const std::string> payload);
  // Whether any client is subscribed to the channel (so that a sample nobody watches is not even encoded).
  bool wanted(std::uint32_t channelId) const;

  std::uint16_t port() const;
  WsServerStats stats() const;

  struct Impl;

 private:
  explicit WsServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace dtrrt::bridge
