#include "executive.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dtrrt/core/frames.hpp"

namespace dtrrt::planner {
namespace {

using Code = ExecutiveStatus::Code;

bool atRest(const core::State& s, double eps) {
  return std::abs(s.v) < eps && std::abs(s.omega) < eps;
}

Code codeFor(core::PlanStatus s) {
  switch (s) {
    case core::PlanStatus::StartInCollision:
    case core::PlanStatus::StartOutsideMap:
      return Code::InvalidStart;
    case core::PlanStatus::GoalInCollision:
    case core::PlanStatus::GoalOutsideMap:
    case core::PlanStatus::InvalidInput:
      return Code::InvalidGoal;
    case core::PlanStatus::NoMap:
      return Code::NoMap;
    default:
      return Code::Planning;
  }
}

/// Keeps the points of `plan` up to time `until`, then appends `tail` (whose t = 0 is at `until`).
void splice(core::Trajectory& plan, double until, const core::Trajectory& tail) {
  while (!plan.points.empty() && plan.points.back().t > until + 1e-9) plan.points.pop_back();
  const bool joined = !plan.points.empty();
  for (std::size_t k = joined ? 1 : 0; k < tail.points.size(); ++k) {
    core::TrajectoryPoint p = tail.points[k];
    p.t += until;
    plan.points.push_back(p);
  }
}

/// The state of `traj` whose time is closest to t (the trajectory holds one state per control cycle).
core::State stateNear(const core::Trajectory& traj, double t) {
  const auto it = std::min_element(traj.points.begin(), traj.points.end(), [t](const auto& a, const auto& b) {
    return std::abs(a.t - t) < std::abs(b.t - t);
  });
  return core::toState(*it);
}

}  // namespace

core::RobotLimits planningLimits(const core::RobotLimits& robot, const ExecutiveParams& exec) {
  core::RobotLimits l = robot;
  l.maxOmega *= exec.turn_margin;
  l.maxAlpha *= exec.turn_margin;
  l.maxAccel *= exec.accel_margin;
  return l;
}

const char* toString(Phase phase) {
  switch (phase) {
    case Phase::Idle:
      return "idle";
    case Phase::WaitingForRest:
      return "waiting for the robot to stop";
    case Phase::Planning:
      return "planning";
    case Phase::Executing:
      return "executing";
    case Phase::Arrived:
      return "arrived";
  }
  return "?";
}

Executive::Executive(const core::RobotLimits& limits, const core::PlannerParams& params, ExecutiveParams exec,
                     std::uint64_t seed)
    : limits_(planningLimits(limits, exec)),
      params_(params),
      exec_(exec),
      planner_(std::make_unique<core::DtRrtPlanner>(limits_, params, seed)) {}

Expected<void> Executive::setMap(const core::OccupancyGrid& grid) {
  auto set = planner_->setMap(grid);
  if (set) hasMap_ = true;
  return set;
}

Expected<void> Executive::applyPatch(int x0, int y0, int w, int h, const std::vector<std::int8_t>& data) {
  if (!hasMap_) return Error{"map update before any map"};
  return planner_->applyMapPatch(x0, y0, w, h, data);
}

void Executive::setGoal(const core::Goal& goal, std::uint64_t requestId, double now) {
  pendingGoal_ = goal;
  pendingRequest_ = requestId;
  goalPending_ = true;
  if (!hasGoal_) {
    status_.code = Code::Planning;
    status_.reason = "goal received";
  }
  (void)now;
}

void Executive::refuseGoal(const std::string& reason, std::uint64_t requestId) {
  status_.refusedRequest = requestId;
  status_.refusedReason = reason;
  if (hasGoal_) return;  // the goal in force stays, as Nav2 keeps it
  status_.planId = requestId;
  status_.code = Code::InvalidGoal;
  status_.reason = reason;
}

void Executive::takePendingGoal(double now, const RobotFeedback& robot) {
  goalPending_ = false;
  core::State from = phase_ == Phase::Executing ? rootState_ : robot.state;
  // Only the goal is judged here: a robot turning at its own limits may exceed the planning limits.
  from.v = std::clamp(from.v, 0.0, limits_.maxV);
  from.omega = std::clamp(from.omega, -limits_.maxOmega, limits_.maxOmega);
  std::string message;
  const core::PlanStatus check =
      core::checkRequest({from, pendingGoal_}, planner_->checker()->field(), limits_, message);
  if (check != core::PlanStatus::Accepted && check != core::PlanStatus::StartInCollision) {
    refuseGoal(message.empty() ? core::toString(check) : message, pendingRequest_);
    if (!hasGoal_) status_.code = codeFor(check);
    return;
  }
  const bool executing = phase_ == Phase::Executing;
  goal_ = pendingGoal_;
  hasGoal_ = true;
  const ExecutiveStatus previous = status_;
  status_ = ExecutiveStatus{};
  status_.planId = pendingRequest_;
  status_.code = Code::Planning;
  status_.reason = "goal received";
  status_.refusedRequest = previous.refusedRequest;
  status_.refusedReason = previous.refusedReason;
  goalTime_ = now;
  turnedOnTheSpot_ = false;
  if (executing && planner_->setGoal(goal_) == core::PlanStatus::Accepted) return;
  if (executing) {
    brakeNow(now, "the new goal needs a new plan from rest");
  } else if (phase_ != Phase::WaitingForRest) {
    settle(now, "the new goal needs a new plan from rest");
  }
  phase_ = Phase::WaitingForRest;
}

void Executive::startFromRest(double now, const RobotFeedback& robot) {
  core::State start = robot.state;
  start.v = 0.0;
  start.omega = 0.0;
  escaping_ = false;
  const core::PlanStatus s = planner_->setProblem({start, goal_});
  if (s == core::PlanStatus::StartInCollision && escapeFromObstacle(now, start)) {
    escaping_ = true;
    return;
  }
  if (s != core::PlanStatus::Accepted) {
    status_.code = codeFor(s);
    status_.reason = std::string("cannot plan from the robot's pose: ") + core::toString(s);
    if (s == core::PlanStatus::StartInCollision) status_.reason += " (" + whyNothingLeaves(start) + ")";
    hasGoal_ = false;
    phase_ = Phase::Idle;
    return;
  }
  rootState_ = start;
  plan_.points.clear();
  pendingCorrection_.reset();  // the trees start where the robot is placed now
  phase_ = Phase::Planning;
  planningSince_ = now;
  if (goalTime_ <= 0.0) goalTime_ = now;
}

void Executive::noteResult(const core::PlanResult& r, double now) {
  status_.iterations = r.totalIterations;
  status_.workspaceNodes = r.workspaceNodes;
  status_.stateNodes = r.stateNodes;
  status_.elapsed = now - goalTime_;
  status_.goalReached = r.status == core::PlanStatus::Solved;
  status_.bestCost = r.status == core::PlanStatus::Solved ? r.travelTime : -1.0;
  if (status_.goalReached && status_.planTime < 0.0) status_.planTime = now - goalTime_ + lastSolveS_;
  if (status_.code == Code::GoalReached) return;
  if (r.status == core::PlanStatus::Solved) {
    status_.code = Code::PathFound;
    status_.reason = "a trajectory reaches the goal region";
  } else if (status_.elapsed > exec_.no_path_after_s) {
    status_.code = Code::NoPath;
    status_.reason = "no trajectory to the goal found after " + std::to_string(exec_.no_path_after_s) + " s";
  } else if (r.status == core::PlanStatus::Approximate) {
    status_.code = Code::Partial;
    status_.reason = "best effort toward the goal";
  } else {
    status_.code = Code::Planning;
    status_.reason = "planning";
  }
}

core::PlanResult Executive::timedSolve(const core::StopPredicate& stop) {
  // Only for the reported plan time: the cycle's `now` is taken before planning starts.
  const auto t0 = std::chrono::steady_clock::now();
  core::PlanResult r = planner_->solve(stop);
  lastSolveS_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void Executive::planFromRest(double now, const core::StopPredicate& stop) {
  if (!planner_->checker()->stateFree(rootState_)) {
    // A map update put an obstacle into the robot's disc while it plans: set up again from rest, which
    // moves it clear where it can and says why where it cannot.
    phase_ = Phase::WaitingForRest;
    status_.reason = "an obstacle appeared at the start: " + whyNothingLeaves(rootState_);
    return;
  }
  const core::PlanResult r = timedSolve(stop);
  noteResult(r, now);
  if (r.stateNodes <= 1 && now - planningSince_ >= exec_.stuck_after_s) {
    noteStuck(now);
    return;
  }
  const bool good = r.status == core::PlanStatus::Solved;
  const bool goodEnough =
      r.status == core::PlanStatus::Approximate && status_.elapsed >= exec_.initial_budget_s;
  if (!good && !goodEnough) return;
  const core::TargetUpdate u = planner_->updateTargetTrajectory(rootState_);
  if (u.trajectory.points.size() < 2) return;
  plan_.points.clear();
  const double t0 = now + exec_.start_delay_s;
  splice(plan_, t0, u.trajectory);
  rootState_ = stateNear(u.trajectory, u.committedUntil);
  rootTime_ = t0 + u.committedUntil;
  phase_ = Phase::Executing;
  ++status_.replans;
}

core::State Executive::stateAt(double t) const {
  return stateNear(plan_, t);
}

bool Executive::offPlan(const core::State& robot, double now) const {
  // At rest this far from where the plan has it, the robot does not track the plan's braking tail (it
  // refuses or has stopped on its own, after a link cut): waiting for the tail to end only loses time.
  if (plan_.empty() || now < plan_.points.front().t) return false;
  const core::State planned = stateAt(std::min(now, plan_.points.back().t));
  return std::hypot(robot.x - planned.x, robot.y - planned.y) > exec_.max_correction_m;
}

bool Executive::committedPartIsFree(double now) const {
  std::vector<core::State> states;
  for (const auto& p : plan_.points) {
    if (p.t >= now - 0.1 && p.t <= rootTime_ + 1e-9) states.push_back(core::toState(p));
  }
  if (states.empty()) return true;
  const core::CollisionChecker* checker = planner_->checker();
  return checker->stateFree(states.front()) &&
         checker->sweptFree(states.front(), states.data() + 1, states.size() - 1) &&
         checker->canStopSafely(states.back());
}

void Executive::brakeNow(double now, const std::string& reason) {
  const double from = now + exec_.start_delay_s;
  while (plan_.points.size() > 1 && plan_.points.back().t > from) plan_.points.pop_back();
  if (plan_.points.empty()) return;
  const core::Trajectory tail = brakingTail(plan_.points.back());
  plan_.points.insert(plan_.points.end(), tail.points.begin(), tail.points.end());
  rootTime_ = plan_.points.back().t;
  rootState_ = core::toState(plan_.points.back());
  phase_ = Phase::WaitingForRest;
  status_.reason = reason;
}

void Executive::adoptBest() {
  const core::PlanResult best = planner_->bestSolution();
  if (best.trajectory.points.size() >= 2) splice(plan_, rootTime_, best.trajectory);
}

void Executive::branch(double now) {
  core::State current = rootState_;
  if (pendingCorrection_) {
    // TranslateTree: the localization moved the robot, so the trees planned around the old placement move
    // with it.
    const core::Pose2 moved = core::compose(*pendingCorrection_, core::poseOf(rootState_));
    const double shift = std::hypot(moved.x - rootState_.x, moved.y - rootState_.y);
    const double turn = std::abs(core::wrapAngle(moved.theta - rootState_.theta));
    if (shift > exec_.max_correction_m || turn > exec_.max_correction_rad) {
      // Not a correction but a relocalisation: the trees are not moved that far; plan again from rest.
      pendingCorrection_.reset();
      brakeNow(now, "the localization moved the robot by " + std::to_string(shift) +
                        " m (a relocalisation): braking, to plan again from rest");
      return;
    }
    current.x = moved.x;
    current.y = moved.y;
    current.theta = moved.theta;
    pendingCorrection_.reset();
  }
  const core::TargetUpdate u = planner_->updateTargetTrajectory(current);
  if (u.status == core::PlanStatus::NoSolution || u.trajectory.points.size() < 2 || u.committedUntil <= 0.0) {
    // Nothing grows beyond the root: the robot stops there (every node can), then plans again from rest.
    while (plan_.points.size() > 1 && plan_.points.back().t > rootTime_ + 1e-9) plan_.points.pop_back();
    settle(now, "no trajectory beyond the root: braking to plan again from rest");
    // From where the robot comes to rest, not from the old root: the trees grew from a moving state, and
    // moved onto the robot at rest they would hold a velocity it does not have.
    phase_ = Phase::WaitingForRest;
    return;
  }
  splice(plan_, rootTime_, u.trajectory);
  rootState_ = stateNear(u.trajectory, u.committedUntil);
  rootTime_ += u.committedUntil;
  ++status_.replans;
  // Keep only the recent past, so that the published trajectory stays short.
  const auto firstKept = std::find_if(plan_.points.begin(), plan_.points.end(),
                                      [now](const auto& p) { return p.t >= now - 1.0; });
  if (firstKept != plan_.points.begin() && firstKept != plan_.points.end()) {
    plan_.points.erase(plan_.points.begin(), firstKept);
  }
}

void Executive::improve(double now, const core::StopPredicate& stop) {
  if (phase_ == Phase::Executing) noteResult(timedSolve(stop), now);
}

void Executive::noteStuck(double now) {
  const std::string why = whyNothingLeaves(rootState_);
  if (!turnedOnTheSpot_) {
    turnedOnTheSpot_ = true;
    turnOnTheSpot(now, rootState_);
    status_.reason = "no edge leaves the start (" + why + "): turning on the spot to look around";
    return;
  }
  // Still trying: the map may change (an obstacle that moves away, a door that opens).
  status_.code = Code::NoPath;
  status_.reason = "boxed in: no edge leaves the start (" + why + ")";
}

void Executive::execute(double now, const std::optional<RobotFeedback>& robot) {
  if (!committedPartIsFree(now)) {
    brakeNow(now, "an obstacle appeared on the committed trajectory: braking");
    return;
  }
  if (finishInGoal(now)) return;
  if (robot && goal_.contains(robot->state.x, robot->state.y)) {
    // In the goal region, but no braking from here ends in it: stop as soon as it is safe, then come back.
    settle(now, "in the goal region too fast to stop in it: braking, then back from rest");
    return;
  }
  if (now < rootTime_ - exec_.lookahead_s) {
    adoptBest();
    return;
  }
  // Root segments can be shorter than a cycle: branch until the commitment is ahead of the robot again, so
  // that the robot never tracks the part of the plan that may still change.
  branch(now);
  for (int k = 0; k < 50 && phase_ == Phase::Executing && now >= rootTime_ - exec_.lookahead_s; ++k) {
    branch(now);
  }
}

std::optional<core::Trajectory> Executive::cycle(double now, const std::optional<RobotFeedback>& robot,
                                                 const std::optional<Correction>& correction,
                                                 const core::StopPredicate& stop) {
  if (correction && phase_ == Phase::Executing && robot) {
    const core::Pose2 here = core::poseOf(robot->state);
    const core::Pose2 moved = core::compose(correction->transform, here);
    const bool jump = std::hypot(moved.x - here.x, moved.y - here.y) > exec_.translate_threshold_m ||
                      std::abs(core::wrapAngle(moved.theta - here.theta)) > exec_.translate_threshold_rad;
    if (jump) {
      pendingCorrection_ = pendingCorrection_ ? core::compose(correction->transform, *pendingCorrection_)
                                              : correction->transform;
    }
  }
  if (!hasMap_) {
    status_.code = Code::NoMap;
    status_.reason = "waiting for the map";
    return std::nullopt;
  }
  if (goalPending_) {
    if (robot) {
      takePendingGoal(now, *robot);
    } else {
      // A goal that no start could make good is refused at once, placed robot or not.
      std::string message;
      const core::PlanStatus check =
          core::checkGoal(pendingGoal_, planner_->checker()->field(), limits_, message);
      if (check != core::PlanStatus::Accepted) {
        goalPending_ = false;
        refuseGoal(message, pendingRequest_);
        if (!hasGoal_) status_.code = codeFor(check);
      } else {
        status_.reason = noRobotReason_;
      }
    }
  }
  if (phase_ == Phase::WaitingForRest && hasGoal_ && robot && atRest(robot->state, exec_.at_rest_v) &&
      (plan_.empty() || now > plan_.points.back().t || offPlan(robot->state, now))) {
    startFromRest(now, *robot);
  }
  if (phase_ == Phase::Planning) {
    planFromRest(now, stop);
  } else if (phase_ == Phase::Executing) {
    execute(now, robot);
  } else if (phase_ == Phase::Arrived || phase_ == Phase::WaitingForRest) {
    if (!escaping_ && !restOfPlanIsFree(now)) {
      brakeNow(now, "an obstacle appeared on the braking trajectory: braking now");
    }
    if (phase_ == Phase::Arrived && robot && atRest(robot->state, exec_.at_rest_v) &&
        (plan_.empty() || now > plan_.points.back().t)) {
      const bool inGoal = goal_.contains(robot->state.x, robot->state.y);
      phase_ = inGoal ? Phase::Idle : Phase::WaitingForRest;
      hasGoal_ = !inGoal;
      if (inGoal) {
        status_.code = Code::GoalReached;
        status_.reason = "the robot is at rest in the goal region";
      }
    }
  }
  // The invariant: a plan that nobody extends ends at rest.
  if (phase_ != Phase::Executing && !plan_.empty() && !atRest(core::toState(plan_.points.back()), 1e-9)) {
    settle(now, status_.reason);
  }
  // A plan whose end is due before it could arrive (start_delay_s of transport) has nothing left to say.
  if (!plan_.empty() && now + exec_.start_delay_s <= plan_.points.back().t) return plan_;
  return std::nullopt;
}

}  // namespace dtrrt::planner
