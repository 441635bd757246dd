#include "ws_protocol.hpp"

#include <nlohmann/json.hpp>

namespace dtrrt::bridge {
namespace {

using nlohmann::json;

// Topics a client may publish on; anything else is refused when advertised.
bool isGoalTopic(const std::string& topic) {
  return topic == "/goal_pose" || topic == "goal_pose";
}

const json& asJson(const void* p) {
  return *static_cast<const json*>(p);
}

// An unsigned 32-bit id at json[key], or why not.
Expected<std::uint32_t> idField(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) return Error{where + ": '" + key + "' is missing"};
  const json& v = j.at(key);
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xffffffffULL) {
    return Error{where + ": '" + key + "' must be an unsigned 32-bit integer, got " + v.dump()};
  }
  return static_cast<std::uint32_t>(v.get<std::uint64_t>());
}

Expected<std::string> stringField(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j.at(key).is_string()) return Error{where + ": '" + key + "' must be a string"};
  return j.at(key).get<std::string>();
}

const json* arrayField(const json& j, const char* key) {
  auto it = j.find(key);
  return it != j.end() && it->is_array() ? &*it : nullptr;
}

TextReply error(const std::string& message) {
  TextReply r;
  r.statuses.push_back(statusJson(StatusLevel::kError, message));
  return r;
}

void putLe(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}

}  // namespace

std::string serverInfoJson(const std::string& name, const std::string& sessionId) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", {"clientPublish"}},
              {"supportedEncodings", {"json", "protobuf"}},
              {"metadata", json::object()},
              {"sessionId", sessionId}}
      .dump();
}

std::string advertiseJson(const std::vector<ChannelSpec>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schemaName},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schemaEncoding}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string statusJson(StatusLevel level, const std::string& message) {
  // replace: a message quoting a client's bad bytes must still be valid UTF-8 JSON.
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string messageDataFrame(std::uint32_t subscriptionId, std::uint64_t stampNs, std::string_view payload) {
  std::string out;
  out.reserve(kMessageDataHeaderBytes + payload.size());
  out += '\x01';
  putLe(out, subscriptionId, 4);
  putLe(out, stampNs, 8);
  out.append(payload);
  return out;
}

TextReply ClientSession::onText(std::string_view text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) {
    return error("malformed JSON: not a JSON text (" + std::to_string(text.size()) +
                 " bytes); nothing was done");
  }
  if (!j.is_object() || !j.contains("op") || !j.at("op").is_string()) {
    return error("a text message must be a JSON object with a string field 'op'");
  }
  const std::string op = j.at("op").get<std::string>();
  if (op == "subscribe") return subscribe(&j);
  if (op == "unsubscribe") return unsubscribe(&j);
  if (op == "advertise") return advertise(&j);
  if (op == "unadvertise") return unadvertise(&j);
  return error(
      "unknown op '" + op +
      "': this server takes subscribe, unsubscribe, advertise and unadvertise (capability clientPublish)");
}

TextReply ClientSession::subscribe(const void* p) {
  const json* subs = arrayField(asJson(p), "subscriptions");
  if (!subs) return error("subscribe: 'subscriptions' must be an array of {id, channelId}");
  TextReply reply;
  for (const json& s : *subs) {
    auto id = idField(s, "id", "subscribe");
    auto channel = idField(s, "channelId", "subscribe");
    if (!id || !channel) {
      reply.statuses.push_back(statusJson(StatusLevel::kError, !id ? id.error() : channel.error()));
      continue;
    }
    if (!findChannel(*channel)) {
      reply.statuses.push_back(statusJson(
          StatusLevel::kError,
          "subscribe: unknown channel " + std::to_string(*channel) + " (not advertised by this server)"));
      continue;
    }
    if (subscriptions_.count(*id)) {
      reply.statuses.push_back(statusJson(
          StatusLevel::kError, "subscribe: subscription id " + std::to_string(*id) + " is already in use"));
      continue;
    }
    if (byChannel_.count(*channel)) {
      reply.statuses.push_back(
          statusJson(StatusLevel::kError, "subscribe: channel " + std::to_string(*channel) +
                                              " is already subscribed (subscription " +
                                              std::to_string(byChannel_[*channel]) + ")"));
      continue;
    }
    subscriptions_[*id] = *channel;
    byChannel_[*channel] = *id;
    reply.subscribedChannels.push_back(*channel);
  }
  return reply;
}

TextReply ClientSession::unsubscribe(const void* p) {
  const json* ids = arrayField(asJson(p), "subscriptionIds");
  if (!ids) return error("unsubscribe: 'subscriptionIds' must be an array of numbers");
  TextReply reply;
  for (const json& v : *ids) {
    if (!v.is_number_unsigned()) {
      reply.statuses.push_back(
          statusJson(StatusLevel::kError, "unsubscribe: bad subscription id " + v.dump()));
      continue;
    }
    const auto it = subscriptions_.find(static_cast<std::uint32_t>(v.get<std::uint64_t>()));
    if (it == subscriptions_.end()) {
      reply.statuses.push_back(
          statusJson(StatusLevel::kError, "unsubscribe: unknown subscription " + v.dump()));
      continue;
    }
    byChannel_.erase(it->second);
    subscriptions_.erase(it);
  }
  return reply;
}

TextReply ClientSession::advertise(const void* p) {
  const json* channels = arrayField(asJson(p), "channels");
  if (!channels) return error("advertise: 'channels' must be an array");
  TextReply reply;
  for (const json& c : *channels) {
    auto id = idField(c, "id", "advertise");
    auto topic = stringField(c, "topic", "advertise");
    auto encoding = stringField(c, "encoding", "advertise");
    auto schemaName = stringField(c, "schemaName", "advertise");
    std::string bad = !id           ? id.error()
                      : !topic      ? topic.error()
                      : !encoding   ? encoding.error()
                      : !schemaName ? schemaName.error()
                                    : "";
    if (bad.empty() && !isGoalTopic(*topic)) {
      bad =
          "advertise: topic '" + *topic + "' cannot be published to; clients may publish goals on /goal_pose";
    }
    if (bad.empty() && *encoding != "json" && *encoding != "protobuf") {
      bad = "advertise: encoding '" + *encoding + "' is not supported (json or protobuf)";
    }
    if (!bad.empty()) {
      reply.statuses.push_back(statusJson(StatusLevel::kError, bad));
      continue;
    }
    clientChannels_[*id] = ClientChannel{*id, *topic, *encoding, *schemaName};
  }
  return reply;
}

TextReply ClientSession::unadvertise(const void* p) {
  const json* ids = arrayField(asJson(p), "channelIds");
  if (!ids) return error("unadvertise: 'channelIds' must be an array of numbers");
  TextReply reply;
  for (const json& v : *ids) {
    if (!v.is_number_unsigned() ||
        !clientChannels_.erase(static_cast<std::uint32_t>(v.get<std::uint64_t>()))) {
      reply.statuses.push_back(
          statusJson(StatusLevel::kError, "unadvertise: unknown client channel " + v.dump()));
    }
  }
  return reply;
}

Expected<ClientPublish> ClientSession::onBinary(std::string_view frame) const {
  if (frame.size() > maxBinaryBytes_) {
    return Error{"binary frame of " + std::to_string(frame.size()) + " bytes is too big (at most " +
                 std::to_string(maxBinaryBytes_) + "); dropped"};
  }
  if (frame.empty()) return Error{"empty binary frame: it needs a 1-byte opcode"};
  if (static_cast<std::uint8_t>(frame[0]) != 1) {
    return Error{"binary opcode " + std::to_string(static_cast<std::uint8_t>(frame[0])) +
                 " is not supported (1: client message data)"};
  }
  if (frame.size() < 5) {
    return Error{"truncated client message data: " + std::to_string(frame.size()) +
                 " bytes, the header alone is 5 (opcode, u32 channel id)"};
  }
  std::uint32_t channel = 0;
  for (int i = 0; i < 4; ++i) channel |= std::uint32_t(std::uint8_t(frame[1 + i])) << (8 * i);
  const auto it = clientChannels_.find(channel);
  if (it == clientChannels_.end()) {
    return Error{"client message data on channel " + std::to_string(channel) +
                 ", which this client never advertised"};
  }
  return ClientPublish{it->second, std::string(frame.substr(5))};
}

std::optional<std::uint32_t> ClientSession::subscriptionFor(std::uint32_t channelId) const {
  const auto it = byChannel_.find(channelId);
  if (it == byChannel_.end()) return std::nullopt;
  return it->second;
}

}  // namespace dtrrt::bridge
