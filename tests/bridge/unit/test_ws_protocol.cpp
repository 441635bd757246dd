// The Foxglove protocol without sockets: what a client may send, what it is told when it sends junk.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "channels.hpp"
#include "ws_protocol.hpp"

namespace dtrrt::bridge {
namespace {

using nlohmann::json;

std::string onlyError(const TextReply& r) {
  EXPECT_EQ(r.statuses.size(), 1u);
  if (r.statuses.empty()) return "";
  const json s = json::parse(r.statuses.front());
  EXPECT_EQ(s.at("op"), "status");
  EXPECT_EQ(s.at("level"), 2);
  return s.at("message").get<std::string>();
}

std::string binary(std::uint32_t channel, std::string_view payload) {
  std::string f(1, '\x01');
  for (int i = 0; i < 4; ++i) f += static_cast<char>((channel >> (8 * i)) & 0xff);
  return f + std::string(payload);
}

TEST(WsProtocol, ServerInfoOffersClientPublishAndBothEncodings) {
  const json info = json::parse(serverInfoJson("x", "1"));
  EXPECT_EQ(info.at("op"), "serverInfo");
  EXPECT_EQ(info.at("capabilities"), json::array({"clientPublish"}));
  EXPECT_EQ(info.at("supportedEncodings"), json::array({"json", "protobuf"}));
}

TEST(WsProtocol, MessageDataIsOpcodeSubscriptionAndStampLittleEndian) {
  const std::string f = messageDataFrame(0x01020304u, 0x1122334455667788ull, "ab");
  ASSERT_EQ(f.size(), kMessageDataHeaderBytes + 2);
  EXPECT_EQ(f[0], '\x01');
  EXPECT_EQ(f.substr(1, 4), std::string("\x04\x03\x02\x01", 4));
  EXPECT_EQ(f.substr(5, 8), std::string("\x88\x77\x66\x55\x44\x33\x22\x11", 8));
  EXPECT_EQ(f.substr(13), "ab");
}

TEST(WsProtocol, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

TEST(ClientSession, SubscribesAndUnsubscribes) {
  ClientSession s(1024);
  auto r = s.onText(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":8,"channelId":6}]})");
  EXPECT_TRUE(r.statuses.empty());
  EXPECT_EQ(r.subscribedChannels, (std::vector<std::uint32_t>{1, 6}));
  EXPECT_EQ(s.subscriptionFor(1), 7u);
  EXPECT_EQ(s.subscriptionFor(6), 8u);
  EXPECT_FALSE(s.subscriptionFor(2));
  r = s.onText(R"({"op":"unsubscribe","subscriptionIds":[7]})");
  EXPECT_TRUE(r.statuses.empty());
  EXPECT_FALSE(s.subscriptionFor(1));
  EXPECT_EQ(s.subscriptionCount(), 1u);
}

TEST(ClientSession, MalformedJsonIsNamed) {
  ClientSession s(1024);
  EXPECT_NE(onlyError(s.onText("{\"op\": \"subscribe\", ")).find("malformed JSON"), std::string::npos);
  EXPECT_NE(onlyError(s.onText("[1,2]")).find("'op'"), std::string::npos);
}

TEST(ClientSession, UnknownOpIsNamed) {
  ClientSession s(1024);
  EXPECT_NE(onlyError(s.onText(R"({"op":"getParameters"})")).find("unknown op 'getParameters'"),
            std::string::npos);
}

TEST(ClientSession, UnknownChannelAndReusedIdsAreRefused) {
  ClientSession s(1024);
  EXPECT_NE(onlyError(s.onText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":999}]})"))
                .find("unknown channel 999"),
            std::string::npos);
  EXPECT_FALSE(s.subscriptionFor(999));
  (void)s.onText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})");
  EXPECT_NE(onlyError(s.onText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3}]})"))
                .find("already in use"),
            std::string::npos);
  EXPECT_NE(
      onlyError(s.onText(R"({"op":"subscribe","subscriptions":[{"id":-4,"channelId":3}]})")).find("'id'"),
      std::string::npos);
  EXPECT_EQ(s.subscriptionFor(2), 1u);  // the good subscription survives the bad ones
}

TEST(ClientSession, OnlyGoalTopicsMayBeAdvertised) {
  ClientSession s(1024);
  EXPECT_NE(
      onlyError(
          s.onText(
              R"({"op":"advertise","channels":[{"id":1,"topic":"/trajectory","encoding":"json","schemaName":"x"}]})"))
          .find("cannot be published to"),
      std::string::npos);
  EXPECT_NE(
      onlyError(
          s.onText(
              R"({"op":"advertise","channels":[{"id":1,"topic":"/goal_pose","encoding":"cdr","schemaName":"x"}]})"))
          .find("encoding 'cdr'"),
      std::string::npos);
}

TEST(ClientSession, BinaryFramesAreCheckedBeforeUse) {
  ClientSession s(64);
  (void)s.onText(
      R"({"op":"advertise","channels":[{"id":5,"topic":"/goal_pose","encoding":"json","schemaName":"foxglove.PoseInFrame"}]})");
  auto ok = s.onBinary(binary(5, "{}"));
  ASSERT_TRUE(ok) << ok.error();
  EXPECT_EQ(ok->channel.topic, "/goal_pose");
  EXPECT_EQ(ok->payload, "{}");
  EXPECT_NE(s.onBinary(std::string("\x01\x05\x00", 3)).error().find("truncated"), std::string::npos);
  EXPECT_NE(s.onBinary("").error().find("empty"), std::string::npos);
  EXPECT_NE(s.onBinary(binary(6, "{}")).error().find("never advertised"), std::string::npos);
  EXPECT_NE(s.onBinary(binary(5, std::string(100, 'x'))).error().find("too big"), std::string::npos);
  EXPECT_NE(s.onBinary(std::string("\x02\x05\x00\x00\x00", 5)).error().find("opcode 2"), std::string::npos);
  (void)s.onText(R"({"op":"unadvertise","channelIds":[5]})");
  EXPECT_FALSE(s.onBinary(binary(5, "{}")));
}

}  // namespace
}  // namespace dtrrt::bridge
