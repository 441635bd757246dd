// What every service process needs around its logic: stop on SIGINT/SIGTERM, logging, time and angle
// conversions between the wire types and plain numbers.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "dtrrt/expected.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::runtime {

// Blocks SIGINT, SIGTERM and SIGUSR1 in the calling thread (and so in every thread created after it, DDS's
// included) and starts a thread that waits for them. Call first thing in main(). SIGINT and SIGTERM request a
// stop; SIGUSR1 is only counted (a node may give it a meaning: the simulator drops an obstacle), never fatal.
void installStopSignals();
bool stopRequested();
std::uint64_t userSignalCount();
void requestStop();
// Sleeps until `deadline`, a stop request or a wakeSleepers() call, whichever comes first; returns false when
// stopping.
bool sleepUntil(std::chrono::steady_clock::time_point deadline);
// The same, and returns at once when `ready` is (or becomes) true. Set `ready` before wakeSleepers(): the
// flag is checked under the wake lock, so a wake between the caller's own check and the sleep is not lost.
bool sleepUntil(std::chrono::steady_clock::time_point deadline, const std::atomic<bool>& ready);
// Wakes sleepUntil() early, e.g. when new data arrived (the caller re-computes its deadline).
void wakeSleepers();

// spdlog to stdout, flushed on every line so that a launcher reading the pipe sees "ready" at once.
// level: trace, debug, info, warn, error; returns false (and keeps info) when the level is unknown.
bool setupLogging(const std::string& node_name, const std::string& level);

std::int64_t steadyNowNs();
std::int64_t toNs(const msgs::builtin_interfaces::Time& t);
msgs::builtin_interfaces::Time fromNs(std::int64_t ns);  // negative times clamp to 0
msgs::builtin_interfaces::Time wallNow();
double wallSeconds();
double toSeconds(const msgs::builtin_interfaces::Time& t);
msgs::builtin_interfaces::Time toStamp(double seconds);  // rounded to the nanosecond

bool isFinite(const msgs::geometry_msgs::Pose& p);       // every coordinate of position and orientation
double yawOf(const msgs::geometry_msgs::Quaternion& q);  // NaN when q is not finite or has zero norm
// The yaw of an orientation that must be a unit quaternion. A norm within 10 % of 1 is taken (as normalised);
// anything else (a zero quaternion, NaN) is an error that names the norm. Returns "" when fine.
Expected<double> unitYaw(const msgs::geometry_msgs::Quaternion& q);
msgs::geometry_msgs::Quaternion quaternionFromYaw(double yaw);

}  // namespace dtrrt::runtime
