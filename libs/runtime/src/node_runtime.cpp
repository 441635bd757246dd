#include "dtrrt/runtime/node_runtime.hpp"

#include <pthread.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <limits>
#include <mutex>
#include <thread>

namespace dtrrt::runtime {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<std::uint64_t> g_user_signals{0};
struct Wake {
  std::mutex mutex;
  std::uint64_t generation = 0;  // guarded by mutex; bumped by wakeSleepers()
  std::condition_variable cv;
};

// Never destroyed: the signal thread may still be notifying while main returns and the statics go (TSan
// saw the condition variable destroyed under its notify_all).
Wake& wake() {
  static Wake* const w = new Wake;
  return *w;
}

sigset_t stopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR1);
  return set;
}

}  // namespace

void installStopSignals() {
  // sigwait in a thread of our own instead of a handler: a handler may not lock or notify, a thread may.
  const sigset_t set = stopSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    for (;;) {
      int signal = 0;
      sigwait(&set, &signal);
      if (signal == SIGUSR1) {
        ++g_user_signals;
        continue;
      }
      spdlog::info("signal {} received, stopping", signal);
      requestStop();
      return;
    }
  }).detach();
}

std::uint64_t userSignalCount() {
  return g_user_signals.load();
}

bool stopRequested() {
  return g_stop.load();
}

void requestStop() {
  Wake& w = wake();
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    g_stop = true;
  }
  w.cv.notify_all();
}

bool sleepUntil(std::chrono::steady_clock::time_point deadline) {
  Wake& w = wake();
  std::unique_lock<std::mutex> lock(w.mutex);
  const std::uint64_t generation = w.generation;
  w.cv.wait_until(lock, deadline, [&w, generation] { return g_stop.load() || w.generation != generation; });
  return !g_stop.load();
}

bool sleepUntil(std::chrono::steady_clock::time_point deadline, const std::atomic<bool>& ready) {
  Wake& w = wake();
  std::unique_lock<std::mutex> lock(w.mutex);
  const std::uint64_t generation = w.generation;
  w.cv.wait_until(lock, deadline, [&w, &ready, generation] {
    return g_stop.load() || ready.load() || w.generation != generation;
  });
  return !g_stop.load();
}

void wakeSleepers() {
  Wake& w = wake();
  {
    std::lock_guard<std::mutex> lock(w.mutex);
    ++w.generation;
  }
  w.cv.notify_all();
}

bool setupLogging(const std::string& node_name, const std::string& level) {
  // Called again once the configured level is known; the logger is made only once.
  if (!spdlog::get(node_name)) {
    spdlog::set_default_logger(spdlog::stdout_logger_mt(node_name));
  }
  spdlog::set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  spdlog::flush_on(spdlog::level::trace);
  const auto parsed = spdlog::level::from_str(level);
  // from_str answers "off" for anything it does not know; only accept "off" when it was asked for.
  if (parsed == spdlog::level::off && level != "off") {
    spdlog::set_level(spdlog::level::info);
    return false;
  }
  spdlog::set_level(parsed);
  return true;
}

std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t toNs(const msgs::builtin_interfaces::Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000LL + t.nanosec;
}

msgs::builtin_interfaces::Time fromNs(std::int64_t ns) {
  if (ns < 0) {
    return {};
  }
  msgs::builtin_interfaces::Time t;
  t.sec = static_cast<std::int32_t>(ns / 1'000'000'000LL);
  t.nanosec = static_cast<std::uint32_t>(ns % 1'000'000'000LL);
  return t;
}

msgs::builtin_interfaces::Time wallNow() {
  return fromNs(std::chrono::duration_cast<std::chrono::nanoseconds>(
                    std::chrono::system_clock::now().time_since_epoch())
                    .count());
}

bool isFinite(const msgs::geometry_msgs::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
         std::isfinite(p.orientation.x) && std::isfinite(p.orientation.y) && std::isfinite(p.orientation.z) &&
         std::isfinite(p.orientation.w);
}

double yawOf(const msgs::geometry_msgs::Quaternion& q) {
  const double norm2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!std::isfinite(norm2) || norm2 < 1e-12) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  // This form needs no normalisation: both arguments scale with the squared norm.
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
}

Expected<double> unitYaw(const msgs::geometry_msgs::Quaternion& q) {
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(norm)) return Error{"orientation quaternion holds a NaN or infinite value"};
  if (std::abs(norm - 1.0) > 0.1) {
    return Error{fmt::format("orientation quaternion has norm {:.3f}, not 1 (x={}, y={}, z={}, w={})", norm,
                             q.x, q.y, q.z, q.w)};
  }
  return yawOf(q);
}

msgs::geometry_msgs::Quaternion quaternionFromYaw(double yaw) {
  msgs::geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2.0);
  q.w = std::cos(yaw / 2.0);
  return q;
}

double wallSeconds() {
  return 1e-9 * static_cast<double>(toNs(wallNow()));
}

double toSeconds(const msgs::builtin_interfaces::Time& t) {
  return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec);
}

msgs::builtin_interfaces::Time toStamp(double seconds) {
  return fromNs(static_cast<std::int64_t>(std::llround(seconds * 1e9)));
}

}  // namespace dtrrt::runtime
