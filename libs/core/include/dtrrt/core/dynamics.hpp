#pragma once
// The unicycle of eq. 1 with its limits, and the two controllers of the paper's appendix.
#include <optional>

#include "dtrrt/core/params.hpp"
#include "dtrrt/core/types.hpp"

namespace dtrrt::core {

struct Velocity {
  double v = 0.0;
  double omega = 0.0;
};

/// Eq. 6 then the velocity bounds: moves the current velocities toward the desired ones by at most
/// a_max*dt and alpha_max*dt, then clamps v to [0, v_max] and omega to [-w_max, w_max].
Velocity limitVelocity(const State& current, Velocity desired, const RobotLimits& limits, double dt);

/// One control cycle: the velocities go linearly from (s.v, s.omega) to `next` (constant accelerations,
/// which the caller keeps within limits), and the pose follows the arc of the mean velocities, integrated
/// exactly.
State integrate(const State& s, Velocity next, double dt);

/// Limited step: limitVelocity + integrate. What the simulator runs each cycle.
State stepDynamics(const State& s, Velocity desired, const RobotLimits& limits, double dt);

/// Aicardi et al.'s controller in De Luca's notation, toward a stop at `target` approached along
/// `approachHeading` (the target frame's x axis). omega is set to 0 where gamma ~ 0 (the rho = 0
/// singularity).
Velocity aicardi(const State& s, Point2 target, double approachHeading, const ControllerGains& gains);

/// The reference of Kanayama et al.'s tracking law: a posture, its heading's cosine and sine (precomputed by
/// callers that track one heading for many cycles), its speed v_r and, optionally, its turn rate omega_r.
struct KanayamaReference {
  Pose2 pose;
  double cosTheta = 1.0;
  double sinTheta = 0.0;
  double v = 0.0;
  std::optional<double> omega;  ///< none: omega_r = th_e, as the paper has it for its edges
  static KanayamaReference at(const Pose2& p, double v, std::optional<double> omega = std::nullopt);
};

/// Kanayama et al.'s law on the error posture (x_e, y_e, th_e) of the reference in the robot frame:
/// v = v_r cos(th_e) + kx x_e, omega = omega_r + v_r (ky y_e + kth sin(th_e)). The one copy of it: edges and
/// the robot's tracker both use it.
Velocity kanayamaLaw(const State& s, const KanayamaReference& ref, const ControllerGains& gains);

/// Kanayama et al.'s controller toward the reference posture `ref`, with v_r = v_max and omega_r = theta_e
/// as in the paper: v = v_max cos(th_e) + kx x_e, omega = th_e + v_max (ky y_e + kth sin(th_e)).
Velocity kanayama(const State& s, const Pose2& ref, double vMax, const ControllerGains& gains);

/// Trajectory tracking for the robot: Kanayama toward the reference point with feed-forward of the
/// reference velocities (the textbook form): v = v_r cos(th_e) + kx x_e, omega = omega_r + v_r (ky y_e + kth
/// sin).
Velocity trackReference(const State& s, const TrajectoryPoint& ref, const ControllerGains& gains);

/// Braking at the limits until v = omega = 0. Returns the number of cycles.
int brakingCycles(const State& s, const RobotLimits& limits, double dt);

}  // namespace dtrrt::core
