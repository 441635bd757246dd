#include <spdlog/spdlog.h>

#include <chrono>

#include "dtrrt/localization/pose_log.hpp"
#include "dtrrt/localization/replay_schedule.hpp"
#include "dtrrt/runtime/node_runtime.hpp"
#include "live_localization.hpp"
#include "localization_adapter.hpp"

namespace dtrrt::localization {

namespace {

using Clock = std::chrono::steady_clock;

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

// Best-effort samples sent before a reader has matched are lost, so give discovery a chance first.
void waitForSubscribers(const LocalizationParams& params,
                        const transport::Publisher<msgs::geometry_msgs::PoseWithCovarianceStamped>& pub) {
  const auto give_up = Clock::now() + seconds(params.replay_wait_s);
  while (pub.matchedCount() < params.replay_min_subscribers && Clock::now() < give_up) {
    if (!runtime::sleepUntil(Clock::now() + std::chrono::milliseconds(20))) {
      return;
    }
  }
  if (pub.matchedCount() < params.replay_min_subscribers) {
    spdlog::warn("only {} of {} pose subscribers after {} s; replaying anyway", pub.matchedCount(),
                 params.replay_min_subscribers, params.replay_wait_s);
  }
  runtime::sleepUntil(Clock::now() + seconds(params.replay_settle_s));
}

}  // namespace

int runReplay(const LocalizationParams& params, transport::Participant& participant) {
  LogReadResult log = readPoseLog(params.replay_file);
  // A truncated log is what a killed recorder leaves: its complete records are the log, even when there are
  // none. Anything else with nothing readable is not a log to replay.
  if (log.status != LogStatus::kOk && log.status != LogStatus::kTruncated && log.samples.empty()) {
    spdlog::error("cannot replay {}: {}: {}", params.replay_file, toString(log.status), log.error);
    return 2;
  }
  if (log.status != LogStatus::kOk) {
    spdlog::warn("{}: dropped the last {} of {} bytes: {}: {}; replaying the {} complete samples before them",
                 params.replay_file, log.dropped_bytes, log.file_bytes, toString(log.status), log.error,
                 log.samples.size());
  }
  auto pub = participant.createPublisher<msgs::geometry_msgs::PoseWithCovarianceStamped>(
      params.pose_topic, transport::QosProfile::kSensor);
  if (!pub) {
    spdlog::error("cannot create pose publisher: {}", pub.error());
    return 1;
  }
  const std::vector<std::int64_t> offsets = replayOffsets(log.samples, params.replay_rate);
  const double duration_s = offsets.empty() ? 0.0 : static_cast<double>(offsets.back()) * 1e-9;
  spdlog::info(
      "ready: replaying {} samples ({:.2f} s at rate {}) from {} ({}; {} bytes dropped at the end) on {}",
      log.samples.size(), duration_s, params.replay_rate, params.replay_file, log.source, log.dropped_bytes,
      pub.value()->topic());
  waitForSubscribers(params, *pub.value());

  const auto start = Clock::now();
  std::int64_t shift = 0;
  if (params.replay_restamp && !log.samples.empty()) {
    shift = runtime::toNs(runtime::wallNow()) - log.samples[0].stamp_ns;
  }
  std::size_t sent = 0;
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    if (!runtime::sleepUntil(start + std::chrono::nanoseconds(offsets[i]))) {
      break;
    }
    if (const auto status = pub.value()->publish(toPoseMessage(log.samples[i], shift)); !status) {
      spdlog::warn("publishing replayed sample {} failed: {}", i, status.error());
      continue;
    }
    ++sent;
  }
  spdlog::info("replay done: {} of {} samples published, {} bytes dropped at the end of the log", sent,
               log.samples.size(), log.dropped_bytes);
  // Linger before the writer goes: a reader may process the writer's removal (metatraffic) before the last
  // samples (user traffic, another socket) and would then drop them.
  runtime::sleepUntil(Clock::now() + std::chrono::milliseconds(500));
  if (!params.replay_exit_when_done) {
    while (runtime::sleepUntil(Clock::now() + std::chrono::seconds(3600))) {
    }
  }
  return 0;
}

}  // namespace dtrrt::localization
