#pragma once

#include "dtrrt/expected.hpp"
// Every parameter of the planner node, with its default, in one struct.
#include <cstdint>
#include <string>

#include "dtrrt/core/params.hpp"
#include "dtrrt/runtime/param_binder.hpp"
#include "executive.hpp"

namespace dtrrt::planner {

struct PlannerNodeParams {
  std::string robot_file;       // robot limits (robot.yaml format), required
  std::string planner_file;     // --planner-params: a YAML file of planner.* keys (optional)
  core::PlannerParams planner;  // DT-RRT's parameters (planner.* keys); in-class defaults are the core's
  std::string aicardi_factor = "sin_cos_over_gamma";
  double cycle_hz = 10.0;  // control-cycle cadence of Algorithm II
  // Share of each cycle spent growing the trees (the growth budget, 30 ms at 10 Hz). bench/budget: travel
  // times at 10, 30 and 100 % of the cycle differ by less than their seed-to-seed spread once the robot moves
  // (it commits early), while the first solution from rest and long routes need a few cycles at 10 %; 30 %
  // keeps that to one or two and leaves most of a core to the rest of the machine.
  double plan_fraction = 0.3;
  double trees_rate_hz = 2.0;
  int trees_max_edge_points = 20000;
  double deadline_s = 1.0;          // offered deadline of the trajectory topic
  double liveliness_lease_s = 0.5;  // offered liveliness lease of the trajectory topic
  double max_feedback_age_s = 0.5;  // odometry older than this is not used
  std::string pose_topic = "pose";  // localization estimate (PoseWithCovarianceStamped); "" = odometry only
  // Also read, when pose_topic is silent: Nav2 AMCL's topic, so that AMCL can stand in for localization.
  std::string pose_alias_topic = "amcl_pose";
  std::string frame_id = "map";
  // Odometry's frame: the robot is placed in frame_id by tf frame_id -> odom_frame (a localization, AMCL's
  // included) composed with odometry. When frame_id is odom_frame, odometry alone places it.
  std::string odom_frame = "odom";
  std::uint64_t seed = 1;
  ExecutiveParams exec;
  std::string log_level = "info";
};

void bindParams(runtime::ParamBinder& binder, PlannerNodeParams& p);
/// The planner parameters in force, with the Aicardi factor named by its key.
core::PlannerParams withAicardiFactor(const PlannerNodeParams& p);
Expected<void> validate(const PlannerNodeParams& p);

}  // namespace dtrrt::planner
