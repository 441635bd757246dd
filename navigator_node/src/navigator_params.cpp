#include "navigator_params.hpp"

namespace dtrrt::navigator {

void bindParams(runtime::ParamBinder& b, NavigatorParams& p) {
  b.add("goal_radius", p.navigation.goal_radius,
        "A pose is reached within this (m): the planner's goal radius");
  b.add("rest_speed", p.navigation.rest_speed, "The robot is at rest below this (m/s) ...");
  b.add("rest_turn_rate", p.navigation.rest_turn_rate, "... and this (rad/s) ...");
  b.add("rest_hold_s", p.navigation.rest_hold_s, "... for this long (s)");
  b.add("no_path_timeout_s", p.navigation.no_path_timeout_s,
        "Abort a goal the planner finds no path to this long (s)");
  b.add("timeout_s", p.navigation.timeout_s, "Abort a goal still running after this long (s)");
  b.add("max_speed", p.navigation.max_speed,
        "For the time remaining until the planner has an estimate (m/s)");
  b.add("brake_decel", p.navigation.brake_decel,
        "A cancelled goal's robot comes to rest where braking at this brings it (m/s^2)");
  b.add("rate_hz", p.rate_hz, "Loop rate (Hz)");
  b.add("feedback_hz", p.feedback_hz, "Feedback rate while a goal runs (Hz)");
  b.add("result_timeout_s", p.result_timeout_s, "Keep a result this long after its goal ends (s)");
  b.add("frame_id", p.frame_id, "The map frame: goals in another frame are aborted");
  b.add("log_level", p.log_level, "trace, debug, info, warn or error");
}

Expected<void> validate(const NavigatorParams& p) {
  std::string out;
  auto need = [&out](bool ok, const char* what) {
    if (!ok) out += std::string(out.empty() ? "" : "; ") + what;
  };
  need(p.navigation.goal_radius > 0.0, "goal_radius must be > 0");
  need(p.navigation.rest_speed > 0.0 && p.navigation.rest_turn_rate > 0.0,
       "rest_speed and rest_turn_rate must be > 0");
  need(p.navigation.rest_hold_s >= 0.0, "rest_hold_s must be >= 0");
  need(p.navigation.no_path_timeout_s > 0.0, "no_path_timeout_s must be > 0");
  need(p.navigation.timeout_s > 0.0, "timeout_s must be > 0");
  need(p.navigation.max_speed > 0.0, "max_speed must be > 0");
  need(p.navigation.brake_decel > 0.0, "brake_decel must be > 0");
  need(p.rate_hz >= 1.0 && p.rate_hz <= 1000.0, "rate_hz must be in [1, 1000]");
  need(p.feedback_hz > 0.0 && p.feedback_hz <= p.rate_hz, "feedback_hz must be in (0, rate_hz]");
  need(p.result_timeout_s > 0.0, "result_timeout_s must be > 0");
  need(!p.frame_id.empty(), "frame_id must not be empty");
  return failIfAny(out);
}

}  // namespace dtrrt::navigator
