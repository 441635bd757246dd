#include "ws_server.hpp"

#include <spdlog/spdlog.h>

#include <array>
#include <chrono>
#include <map>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "dtrrt/runtime/throttled_log.hpp"
#include "embedded_files.hpp"

namespace dtrrt::bridge {
namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using websocketpp::frame::opcode::value;

constexpr std::size_t kLargeFrameBytes = 64u << 10;

std::string contentType(std::string_view name) {
  auto ends = [&](std::string_view ext) {
    return name.size() >= ext.size() && name.substr(name.size() - ext.size()) == ext;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  if (ends(".ico")) return "image/x-icon";
  return "application/octet-stream";
}

struct Client {
  explicit Client(std::size_t maxFrame) : session(maxFrame) {}
  ClientSession session;
  std::string peer;
  std::map<std::uint32_t, std::uint64_t> droppedSinceWarning;  // channel -> frames
};

}  // namespace

struct WsServer::Impl {
  WsServerOptions options;
  ClientPublishHandler onPublish;
  asio::io_context io;
  Server server;
  asio::steady_timer warnTimer{io};
  std::thread thread;
  std::map<Hdl, Client, std::owner_less<Hdl>> clients;  // server thread only
  std::array<std::atomic<int>, kChannelCount + 1> subscribers{};
  struct Latest {
    std::shared_ptr<const std::string> payload;
    std::uint64_t stampNs = 0;
  };
  std::array<Latest, kChannelCount + 1> latest;  // server thread only
  std::atomic<std::uint16_t> port{0};
  std::atomic<std::uint64_t> framesSent{0}, framesDropped{0}, badInputs{0}, clientCount{0};
  std::string sessionId = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  runtime::ThrottledLog log;

  void sendText(Hdl h, const std::string& text) {
    std::error_code ec;
    server.send(h, text, value::text, ec);
  }

  // The one place a data frame is queued for a client: it goes only if the client's buffer has room (or is
  // empty, so that a frame larger than the bound still reaches a client who keeps up). Large frames (map,
  // trees) may fill only half of it: on a slow link they are shed first and the small ones (pose, tf,
  // status) keep coming.
  void sendData(Hdl h, Client& c, std::uint32_t channel, std::uint32_t subscription, const Latest& m) {
    std::error_code ec;
    auto con = server.get_con_from_hdl(h, ec);
    if (ec || !con || con->get_state() != websocketpp::session::state::open) return;
    const std::size_t buffered = con->get_buffered_amount();
    const std::size_t size = kMessageDataHeaderBytes + m.payload->size();
    const std::size_t room =
        size > kLargeFrameBytes ? options.clientBufferBytes / 2 : options.clientBufferBytes;
    if (buffered > 0 && buffered + size > room) {
      ++c.droppedSinceWarning[channel];
      ++framesDropped;
      return;
    }
    const std::string frame = messageDataFrame(subscription, m.stampNs, *m.payload);
    if (con->send(frame.data(), frame.size(), value::binary)) return;
    ++framesSent;
  }

  void fanOut(std::uint32_t channel, Latest m) {
    latest[channel] = m;
    for (auto& [h, c] : clients) {
      if (auto sub = c.session.subscriptionFor(channel)) sendData(h, c, channel, *sub, m);
    }
  }

  void onOpen(Hdl h) {
    std::error_code ec;
    auto con = server.get_con_from_hdl(h, ec);
    if (ec) return;
    auto [it, inserted] = clients.emplace(h, Client(options.maxClientFrameBytes));
    it->second.peer = con->get_remote_endpoint();
    ++clientCount;
    spdlog::info("client {} connected ({} in all)", it->second.peer, clients.size());
    sendText(h, serverInfoJson(options.name, sessionId));
    sendText(h, advertiseJson(channelSpecs()));
  }

  void onClose(Hdl h) {
    auto it = clients.find(h);
    if (it == clients.end()) return;
    for (std::uint32_t ch = 1; ch <= kChannelCount; ++ch) {
      if (it->second.session.subscriptionFor(ch)) --subscribers[ch];
    }
    spdlog::info("client {} disconnected ({} left)", it->second.peer, clients.size() - 1);
    clients.erase(it);
    --clientCount;
  }

  void refuse(Hdl h, Client& c, const std::string& message) {
    ++badInputs;
    log.warn("bad input " + c.peer, "client " + c.peer + ": " + message);
    sendText(h, statusJson(StatusLevel::kError, message));
  }

  void onMessage(Hdl h, Server::message_ptr msg) {
    auto it = clients.find(h);
    if (it == clients.end()) return;
    Client& c = it->second;
    if (msg->get_opcode() == value::text) {
      std::array<bool, kChannelCount + 1> before{};
      for (std::uint32_t ch = 1; ch <= kChannelCount; ++ch)
        before[ch] = c.session.subscriptionFor(ch).has_value();
      TextReply reply = c.session.onText(msg->get_payload());
      for (std::uint32_t ch = 1; ch <= kChannelCount; ++ch) {
        const bool now = c.session.subscriptionFor(ch).has_value();
        if (now != before[ch]) subscribers[ch] += now ? 1 : -1;
      }
      for (const auto& s : reply.statuses) {
        ++badInputs;
        log.warn("bad input " + c.peer, "client " + c.peer + ": " + s);
        sendText(h, s);
      }
      for (std::uint32_t ch : reply.subscribedChannels) {
        if (latest[ch].payload) sendData(h, c, ch, *c.session.subscriptionFor(ch), latest[ch]);
      }
      return;
    }
    auto published = c.session.onBinary(msg->get_payload());
    if (!published) return refuse(h, c, published.error());
    auto [level, text] = onPublish(*published);
    if (level == StatusLevel::kError) return refuse(h, c, text);
    sendText(h, statusJson(level, text));
  }

  void onHttp(Hdl h) {
    std::error_code ec;
    auto con = server.get_con_from_hdl(h, ec);
    if (ec) return;
    std::string path = con->get_resource();
    path = path.substr(0, path.find('?'));
    if (path == "/") path = "/index.html";
    for (const auto& f : web::embeddedFiles()) {
      if (path.size() > 1 && f.name == path.substr(1)) {
        con->set_status(websocketpp::http::status_code::ok);
        con->append_header("Content-Type", contentType(f.name));
        con->append_header("Cache-Control", "no-cache");
        con->set_body(std::string(f.data));
        return;
      }
    }
    con->set_status(websocketpp::http::status_code::not_found);
    con->append_header("Content-Type", "text/plain; charset=utf-8");
    con->set_body("not found: " + path + " (the viewer is at /; Foxglove connects to ws://this-address/)\n");
  }

  bool onValidate(Hdl h) {
    std::error_code ec;
    auto con = server.get_con_from_hdl(h, ec);
    if (ec) return false;
    for (const auto& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol, ec);
        return !ec;
      }
    }
    spdlog::warn("refused a WebSocket client from {}: it did not offer the subprotocol {}",
                 con->get_remote_endpoint(), kSubprotocol);
    con->set_status(websocketpp::http::status_code::bad_request);
    con->set_body(std::string("this server speaks the WebSocket subprotocol ") + kSubprotocol + " only\n");
    return false;
  }

  // Once a second: tell each client that lost frames how many and where.
  void warnDrops() {
    for (auto& [h, c] : clients) {
      if (c.droppedSinceWarning.empty()) continue;
      std::string where;
      std::uint64_t total = 0;
      for (const auto& [ch, n] : c.droppedSinceWarning) {
        total += n;
        where += (where.empty() ? "" : ", ") + findChannel(ch)->topic + ": " + std::to_string(n);
      }
      c.droppedSinceWarning.clear();
      const std::string message =
          "dropped " + std::to_string(total) + " frames in the last second (" + where +
          "): this client reads slower than the data comes, and the bridge keeps at most " +
          std::to_string(options.clientBufferBytes >> 10) + " KiB queued for it";
      log.warn("slow " + c.peer, "client " + c.peer + ": " + message);
      sendText(h, statusJson(StatusLevel::kWarning, message));
    }
    warnTimer.expires_after(std::chrono::seconds(1));
    warnTimer.async_wait([this](const std::error_code& ec) {
      if (!ec) warnDrops();
    });
  }
};

Expected<std::unique_ptr<WsServer>> WsServer::start(const WsServerOptions& options,
                                                    ClientPublishHandler onPublish) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->onPublish = std::move(onPublish);
  Impl* p = impl.get();
  Server& s = p->server;
  s.clear_access_channels(websocketpp::log::alevel::all);
  s.clear_error_channels(websocketpp::log::elevel::all);
  std::error_code ec;
  s.init_asio(&p->io, ec);
  if (ec) return Error{"WebSocket server: " + ec.message()};
  s.set_reuse_addr(true);
  // Above our own bound, so that an oversized client frame is answered with a status rather than a close.
  s.set_max_message_size(std::max<std::size_t>(16u << 20, options.maxClientFrameBytes * 4));
  s.set_open_handler([p](Hdl h) { p->onOpen(h); });
  s.set_close_handler([p](Hdl h) { p->onClose(h); });
  s.set_fail_handler([p](Hdl h) { p->onClose(h); });
  s.set_message_handler([p](Hdl h, Server::message_ptr m) { p->onMessage(h, std::move(m)); });
  s.set_http_handler([p](Hdl h) { p->onHttp(h); });
  // Without TCP_NODELAY a small frame (a pose) after a large one waits for the peer's delayed ACK: tens of
  // ms.
  s.set_socket_init_handler([](Hdl, asio::ip::tcp::socket& socket) {
    std::error_code ignored;
    socket.set_option(asio::ip::tcp::no_delay(true), ignored);
  });
  s.set_validate_handler([p](Hdl h) { return p->onValidate(h); });
  const auto address = asio::ip::make_address(options.bind, ec);
  if (ec) return Error{"--bind '" + options.bind + "' is not an IP address (" + ec.message() + ")"};
  s.listen(asio::ip::tcp::endpoint(address, options.port), ec);
  if (ec) {
    return Error{"cannot listen on " + options.bind + ":" + std::to_string(options.port) + ": " +
                 ec.message()};
  }
  s.start_accept(ec);
  if (ec)
    return Error{"cannot accept on " + options.bind + ":" + std::to_string(options.port) + ": " +
                 ec.message()};
  auto local = s.get_local_endpoint(ec);
  p->port = ec ? options.port : local.port();
  p->warnDrops();
  p->thread = std::thread([p] {
    try {
      p->io.run();
    } catch (const std::exception& e) {
      spdlog::critical("WebSocket server stopped: {}", e.what());
    }
  });
  return std::unique_ptr<WsServer>(new WsServer(std::move(impl)));
}

WsServer::WsServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

WsServer::~WsServer() {
  Impl* p = impl_.get();
  asio::post(p->io, [p] {
    std::error_code ec;
    p->server.stop_listening(ec);
    p->warnTimer.cancel();
    for (auto& [h, c] : p->clients)
      p->server.close(h, websocketpp::close::status::going_away, "bridge stopping", ec);
  });
  // Give the closing handshakes a moment, then stop whatever is left.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  p->io.stop();
  if (p->thread.joinable()) p->thread.join();
}

void WsServer::publish(std::uint32_t channelId, std::uint64_t stampNs,
                       std::shared_ptr<const std::string> payload) {
  if (channelId < 1 || channelId > kChannelCount || !payload) return;
  Impl* p = impl_.get();
  asio::post(p->io, [p, channelId, stampNs, payload = std::move(payload)]() mutable {
    p->fanOut(channelId, Impl::Latest{std::move(payload), stampNs});
  });
}

bool WsServer::wanted(std::uint32_t channelId) const {
  return channelId >= 1 && channelId <= kChannelCount && impl_->subscribers[channelId] > 0;
}

std::uint16_t WsServer::port() const {
  return impl_->port;
}

WsServerStats WsServer::stats() const {
  return {impl_->clientCount, impl_->framesSent, impl_->framesDropped, impl_->badInputs};
}

}  // namespace dtrrt::bridge
