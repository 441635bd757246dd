"""End-to-end cases: the real node processes on their own DDS domain, judged on what they report.

Run one case: python3 cases.py CASE_NAME. ctest runs each case as its own test (label `integration`).
"""
import json
import os
import re
import signal
import sys
import time

import harness
from harness import NodeSet, last_json_line, read_scenario, write_world

SCENARIOS = os.path.join(harness.SHARED_DIR, "scenarios")
ROBOT = os.path.join(SCENARIOS, "robot.yaml")


def start_robot_side(ns, world, start, dds=None, localization=True, controller_args=(), sim_args=()):
    """The robot: the simulated world and base, its controller (trajectory in, cmd_vel out), mapping and
    localization. Returns the controller, whose log says how the robot drives and why it brakes."""
    sim = ns.start("sim", "sim_node", ["--world", world, "--robot", ROBOT, "--start-x", str(start["x"]),
                                       "--start-y", str(start["y"]), "--start-theta", str(start.get("theta", 0.0)),
                                       "--summary-file", os.path.join(ns.log_dir, "sim.json")] + list(sim_args),
                   dds=dds)
    controller = ns.start("controller", "controller_node",
                          ["--robot", ROBOT, "--summary-file", os.path.join(ns.log_dir, "controller.json")]
                          + list(controller_args), dds=dds)
    mapping_map = open(world).read().split("map:")[1].split()[0]
    mapping = ns.start("mapping", "mapping", ["--map", mapping_map], dds=dds)
    procs = [sim, controller, mapping]
    if localization:
        procs.append(ns.start("localization", "localization",
                              ["--noise-sigma-xy", "0.005", "--noise-sigma-theta", "0.002",
                               "--noise-rate-hz", "20"], dds=dds))
    for p in procs:
        assert p.wait_for("ready", 30), f"{p.name} did not become ready"
    return controller


def start_planner(ns, dds=None, name="planner"):
    planner = ns.start(name, "planner_node", ["--robot", ROBOT], dds=dds)
    assert planner.wait_for("planner ready", 30), "planner did not become ready"
    return planner


def run_mission(ns, goal, timeout_s=120.0, dds=None, extra=(), name="mission"):
    mission = ns.start(name, "mission", ["--goal-x", str(goal["x"]), "--goal-y", str(goal["y"]),
                                              "--goal-radius", str(goal.get("radius", 0.5)), "--robot", ROBOT,
                                              "--timeout-s", str(timeout_s),
                                              "--svg", os.path.join(ns.log_dir, "mission.svg")] + list(extra),
                       dds=dds)
    return mission


def wait_exit(proc, timeout_s):
    try:
        return proc.popen.wait(timeout=timeout_s)
    except Exception:
        raise AssertionError(f"{proc.name} did not finish within {timeout_s} s")


def summary_of(mission):
    summary = last_json_line(mission.output(), "arrived")
    assert summary is not None, "mission printed no summary"
    return summary


def check_arrival(mission, max_ratio=1.5):
    code = wait_exit(mission, 200)
    s = summary_of(mission)
    print("summary:", json.dumps(s))
    assert code == 0, f"mission exit code {code}: {s['outcome']}"
    assert s["arrived"] is True
    assert s["collisions"] == 0, f"{s['collisions']} collisions"
    assert s["lower_bound_s"] > 0, "no lower bound computed"
    assert s["ratio"] <= max_ratio, f"travel {s['travel_time_s']:.2f} s is {s['ratio']:.2f} x the lower bound"
    # The planner's status reports the CPU it used: some while it planned, never more than its one thread.
    assert 0.0 < s["planner_cpu_percent_max"] <= 100.0, f"planner CPU {s['planner_cpu_percent_max']} %"
    assert s["planner_growth_budget_s"] > 0.0, "no growth budget in the planner's status"
    return s


def scenario_case(name, domain, planner_dds="fastdds", robot_dds="fastdds", max_ratio=1.5):
    sc = read_scenario(os.path.join(SCENARIOS, f"{name}.scenario.yaml"))
    with NodeSet(domain, dds=planner_dds) as ns:
        world = write_world(ns.log_dir, sc["map"])
        start_robot_side(ns, world, sc["start"], dds=robot_dds)
        start_planner(ns, dds=planner_dds)
        check_arrival(run_mission(ns, sc["goal"], dds=planner_dds), max_ratio=max_ratio)


def case_open():
    scenario_case("open", 80)


def case_obstacles():
    scenario_case("obstacles", 81)


def case_narrow():
    # The robot sets off on the first trajectory through the doorway, and how good that one is depends on the
    # CPU the planner gets: 1.65 x was seen in CI beside the container tests (first plan 232 ms, typically
    # 1.17 x). The quality is the anytime benchmark's to judge; this case checks that the robot threads the
    # doorway and arrives without contact, with a sanity bound on the travel.
    scenario_case("narrow", 82, max_ratio=2.0)


def case_mixed_fast_planner():
    scenario_case("open", 83, planner_dds="fastdds", robot_dds="cyclonedds")


def case_mixed_cyclone_planner():
    scenario_case("open", 84, planner_dds="cyclonedds", robot_dds="fastdds")


def case_unknown_obstacle():
    """A box the planner's map lacks stands on the straight line from start to goal."""
    sc = read_scenario(os.path.join(SCENARIOS, "open.scenario.yaml"))
    box = "  - name: unknown box\n    box: [1.0, 2.0]\n    at: [8.0, 5.0]\n"
    with NodeSet(85) as ns:
        world = write_world(ns.log_dir, sc["map"], box)
        start_robot_side(ns, world, sc["start"])
        planner = start_planner(ns)
        check_arrival(run_mission(ns, sc["goal"]), max_ratio=2.0)
        planner.stop()
        summary = last_json_line(planner.output(), "map_updates")
        assert summary and summary["map_updates"] > 0, "the planner never heard of the obstacle"


def log_wall_time(line):
    """Wall time of a [HH:MM:SS.mmm] log line (local time, today), or None."""
    import datetime
    if not line.startswith("[") or len(line) < 13:
        return None
    clock = datetime.datetime.strptime(line[1:13], "%H:%M:%S.%f").time()
    return datetime.datetime.combine(datetime.date.today(), clock).timestamp()


# At rest: stopped, or a new trajectory taken up from (nearly) rest before the stop was logged: a planner
# plans from rest below 0.02 m/s, and the robot then tracks again without passing v = 0 exactly.
AT_REST = r"stopped \(([^)]*)\)|tracking \(([^)]*)\) at \([^)]*\), v 0\.0[0-4]"


def sim_mode_after(sim_log, mode, after_wall):
    """(wall time, reason) of the first `mode: <mode> (reason)` line logged after `after_wall`, or None.
    mode "rest" is AT_REST."""
    import re
    pattern = AT_REST if mode == "rest" else rf"{mode} \(([^)]*)\)"
    for line in sim_log.splitlines():
        m = re.search(rf"mode: (?:{pattern})", line)
        t = log_wall_time(line) if m else None
        if t is not None and t >= after_wall:
            return t, next(g for g in m.groups() if g is not None)
    return None


def braking_to_rest(controller, after_wall, timeout_s):
    """((time, reason) of the first braking, (time, reason) of rest) the controller logged after `after_wall`;
    either is None when it did not come within `timeout_s`."""
    give_up = time.monotonic() + timeout_s
    while time.monotonic() < give_up and not sim_mode_after(controller.output(), "rest", after_wall):
        time.sleep(0.05)
    out = controller.output()
    return sim_mode_after(out, "braking", after_wall), sim_mode_after(out, "rest", after_wall)


# The onboard brakes for a lost planner (bench/faults/kill_brake_bench.py measures which fires first).
PLANNER_LOST = ("planner liveliness lost", "trajectory deadline missed", "trajectory is stale")


def case_kill_planner():
    """kill -9 of the planner mid-run: the robot stops within a deadline plus braking, then resumes."""
    sc = read_scenario(os.path.join(SCENARIOS, "open.scenario.yaml"))
    with NodeSet(86) as ns:
        world = write_world(ns.log_dir, sc["map"])
        sim = start_robot_side(ns, world, sc["start"])
        planner = start_planner(ns)
        mission = run_mission(ns, sc["goal"])
        assert mission.wait_for(r"speed 0\.[5-9]|speed 1\.0", 60), "the robot never got up to speed"
        killed_at = time.time()
        os.kill(planner.popen.pid, signal.SIGKILL)
        planner.popen.wait(timeout=5)
        deadline_s, braking_s = 1.0, 1.0 / 0.6
        braking, rest = braking_to_rest(sim, killed_at, deadline_s + braking_s + 10)
        assert braking and rest, "the robot did not brake to rest after the planner died"
        print(f"braking {braking[0] - killed_at:.2f} s after the kill ({braking[1]}), at rest "
              f"{rest[0] - killed_at:.2f} s after it")
        assert braking[1] in PLANNER_LOST, f"the robot braked for '{braking[1]}', not for the lost planner"
        assert rest[0] - killed_at <= deadline_s + braking_s + 0.5, f"at rest only {rest[0] - killed_at:.2f} s after the kill"
        assert "COLLISION" not in ns.procs["sim"].output()
        start_planner(ns, name="planner-restarted")
        check_arrival(mission, max_ratio=10.0)


def case_bad_goals():
    """NaN, outside the map, inside an obstacle: each refused with its reason; the robot never moves."""
    sc = read_scenario(os.path.join(SCENARIOS, "obstacles.scenario.yaml"))
    with NodeSet(87) as ns:
        world = write_world(ns.log_dir, sc["map"])
        start_robot_side(ns, world, sc["start"], localization=False)
        start_planner(ns)
        wall = find_occupied_point(sc["map"])
        for label, goal, reason in [("nan", {"x": "nan", "y": 3.0}, "NaN"),
                                    ("outside", {"x": 500.0, "y": -40.0}, "outside"),
                                    ("occupied", {"x": wall[0], "y": wall[1], "radius": 0.2}, "free")]:
            mission = run_mission(ns, goal, timeout_s=20.0, name=f"mission-{label}")
            code = wait_exit(mission, 40)
            out = mission.output()
            assert code == 3, f"{label} goal: mission exit code {code}, expected a refusal (3)"
            assert reason.lower() in out.lower(), f"{label} goal: the reason does not mention '{reason}'"
        sim = ns.procs["sim"]
        sim.stop()
        s = json.load(open(os.path.join(ns.log_dir, "sim.json")))
        assert s["collisions"] == 0
        assert s["distance_m"] < 0.05, f"the robot moved {s['distance_m']:.2f} m on refused goals"


def find_occupied_point(map_yaml):
    """The centre of an occupied cell well inside an obstacle of a map_server PGM map."""
    meta = open(map_yaml).read()
    import re
    image = re.search(r"image:\s*(\S+)", meta).group(1)
    res = float(re.search(r"resolution:\s*([0-9.]+)", meta).group(1))
    origin = [float(v) for v in re.search(r"origin:\s*\[([^\]]*)\]", meta).group(1).split(",")[:2]]
    data = open(os.path.join(os.path.dirname(map_yaml), image), "rb").read()
    parts = data.split(maxsplit=4)
    w, h = int(parts[1]), int(parts[2])
    pixels = parts[4][-w * h:]
    r = int(0.6 / res) + 1  # margin: no point of a 0.2 m goal disc is free for a 0.25 m robot
    for j in range(r, h - r):
        for i in range(w // 4, w - r):
            if all(pixels[(j + dj) * w + i + di] < 50 for dj in range(-r, r + 1, 2) for di in range(-r, r + 1, 2)):
                return origin[0] + (i + 0.5) * res, origin[1] + (h - 1 - j + 0.5) * res
    raise AssertionError("no obstacle in the map")


# ---- Defects seen from outside (issue 7): each case on both vendors, robot and planner on one vendor.

OPEN = os.path.join(SCENARIOS, "open.scenario.yaml")
VENDOR_DOMAIN = {"fastdds": 0, "cyclonedds": 1}


def probe(ns, name, args, dds):
    """ros2_probe: publishes as a ROS 2 program would (rviz2's goal tool, a driver)."""
    p = ns.start(name, "ros2_probe", list(args), dds=dds)
    code = wait_exit(p, 40)
    assert code == 0, f"{name} failed: {p.output()}"
    return p


def case_tf(dds):
    """rviz2 places the robot and its scan: tf has map -> odom (localization) and odom -> base_link (the
    base), tf_static has base_link -> laser, heard with tf2's listener QoS by a late joiner."""
    sc = read_scenario(OPEN)
    with NodeSet(98 if dds == "fastdds" else 99, dds=dds) as ns:
        world = write_world(ns.log_dir, sc["map"])
        start_robot_side(ns, world, sc["start"], dds=dds)
        time.sleep(1.0)  # tf_static was sent before the listener existed: transient-local must deliver it
        out = probe(ns, "tf-listener", ["tf", "--timeout", "4"], dds).output()
        edges = {}
        for line in out.splitlines():
            if line.startswith("TF "):
                _, topic, parent, _, child, *values = line.split()
                edges[(topic, parent, child)] = [float(v) for v in values]
        print("heard:", sorted(edges))
        for edge in [("tf", "map", "odom"), ("tf", "odom", "base_link"), ("tf_static", "base_link", "laser")]:
            assert edge in edges, f"{edge[1]} -> {edge[2]} not heard on {edge[0]}: {out}"
        # A base's odometry starts at its own origin (0, 0); map -> odom places that origin where it started.
        x, y = edges[("tf", "odom", "base_link")][:2]
        assert abs(x) < 0.05 and abs(y) < 0.05, f"odom -> base_link ({x}, {y}) does not start at odom's origin"
        mx, my = edges[("tf", "map", "odom")][:2]
        assert abs(mx - sc["start"]["x"]) < 0.1 and abs(my - sc["start"]["y"]) < 0.1, \
            f"map -> odom ({mx}, {my}) is not the start ({sc['start']['x']}, {sc['start']['y']})"


def open_node_set(ns, dds, planners=1):
    sc = read_scenario(OPEN)
    world = write_world(ns.log_dir, sc["map"])
    sim = start_robot_side(ns, world, sc["start"], dds=dds)
    for k in range(planners):
        name = "planner" if k == 0 else f"planner{k + 1}"
        p = ns.start(name, "planner_node", ["--robot", ROBOT, "--seed", str(k + 1)], dds=dds)
        assert p.wait_for("planner ready", 30), f"{name} did not become ready"
    return sc, sim


def wait_for_speed(mission):
    assert mission.wait_for(r"speed 0\.[5-9]|speed 1\.0", 60), "the robot never got up to speed"


def sim_summary(ns):
    ns.procs["sim"].stop()
    return json.load(open(os.path.join(ns.log_dir, "sim.json")))


def controller_summary(ns):
    ns.procs["controller"].stop()
    return json.load(open(os.path.join(ns.log_dir, "controller.json")))


def rviz_goal(dds):
    """A goal_pose with rclcpp's default QoS (volatile, infinite lease), as rviz2's goal tool sends it."""
    with NodeSet(88 + VENDOR_DOMAIN[dds], dds=dds) as ns:
        sc, _ = open_node_set(ns, dds)
        mission = run_mission(ns, sc["goal"], dds=dds, extra=["--send-goal", "false"])
        assert mission.wait_for("watching for arrival", 20)
        g = sc["goal"]
        probe(ns, "rviz2", ["goal", "--x", str(g["x"]), "--y", str(g["y"])], dds)
        check_arrival(mission)


def zero_quaternion(dds):
    """A goal with x = y = z = w = 0 while the robot drives: refused with its reason; the goal in force stays."""
    with NodeSet(90 + VENDOR_DOMAIN[dds], dds=dds) as ns:
        sc, _ = open_node_set(ns, dds)
        mission = run_mission(ns, sc["goal"], dds=dds)
        wait_for_speed(mission)
        probe(ns, "rviz2", ["goal", "--x", "8.0", "--y", "5.0", "--qw", "0"], dds)
        check_arrival(mission)
        out = ns.procs["planner"].output()
        assert "norm 0.000" in out, "the planner did not say why it refused the zero quaternion"
        assert sim_summary(ns)["collisions"] == 0


def refused_goal_keeps(dds):
    """NaN, infinite and out-of-map goals mid-run: each refused once per reason; the robot keeps going."""
    with NodeSet(92 + VENDOR_DOMAIN[dds], dds=dds) as ns:
        sc, _ = open_node_set(ns, dds)
        mission = run_mission(ns, sc["goal"], dds=dds)
        wait_for_speed(mission)
        for x, y in (("nan", "3.0"), ("inf", "3.0"), ("500.0", "-40.0")):
            probe(ns, f"bad-goal-{x}", ["goal", "--x", x, "--y", y, "--repeat", "20"], dds)
        s = check_arrival(mission)
        out = ns.procs["planner"].output()
        lines = [l for l in out.splitlines() if "goal_pose refused" in l]
        print("\n".join(lines))
        assert any("NaN or infinite" in l for l in lines), "no line for the NaN goal"
        assert any("outside the map" in l for l in lines), "no line for the goal outside the map"
        # 60 bad samples, 3 kinds of reason, at most one line per kind every 2 s (the probes take ~3 s each).
        assert len(lines) <= 9, f"{len(lines)} lines for 60 refused samples: not rate-limited"
        assert s["collisions"] == 0


def two_planners(dds):
    """Two planners in one namespace, started by mistake: the robot follows one, says so, and arrives."""
    with NodeSet(94 + VENDOR_DOMAIN[dds], dds=dds) as ns:
        sc, sim = open_node_set(ns, dds, planners=2)
        check_arrival(run_mission(ns, sc["goal"], dds=dds, extra=["--goal-subscribers", "2"]))
        assert "goal request 1" in ns.procs["planner2"].output(), "the second planner never heard the goal"

        assert "the robot follows another planner" in sim.output(), "the controller did not report the second writer"
        s = controller_summary(ns)
        print("controller summary:", json.dumps(s))
        assert s["ignored_trajectories"] > 0
        assert sim_summary(ns)["collisions"] == 0


def planner_failover(robot_dds):
    """The followed planner is killed while a second one is alive and matched (a restarted planner can be
    matched before the dead one's lease runs out): the robot brakes for the lost planner and is at rest within
    the deadline plus its braking time, then follows the other planner, which plans from rest, and arrives.
    The planners run on Fast DDS, the split set's offboard vendor. A Cyclone robot brakes on the followed
    planner's lease (0.5 s). A Fast DDS robot cannot: Fast DDS 2.9.1 renews every automatic writer's lease
    when any one of them asserts (Fast-DDS #4373), so there the deadline, 1 s, brakes (README "Safety";
    bench/faults/kill_brake_bench.py measures both)."""
    with NodeSet(170 + VENDOR_DOMAIN[robot_dds], dds="fastdds") as ns:
        sc = read_scenario(OPEN)
        sim = start_robot_side(ns, write_world(ns.log_dir, sc["map"]), sc["start"], dds=robot_dds)
        first = start_planner(ns)
        mission = run_mission(ns, sc["goal"])
        wait_for_speed(mission)  # the robot follows the first planner
        second = ns.start("planner2", "planner_node", ["--robot", ROBOT, "--seed", "2"])
        # It waits for the robot to stop before it plans, but its trajectory writer is matched and alive.
        assert second.wait_for("goal request 1", 30), "the second planner never heard the goal"
        time.sleep(1.0)
        killed_at = time.time()
        os.kill(first.popen.pid, signal.SIGKILL)
        first.popen.wait(timeout=5)
        deadline_s, braking_s = 1.0, 1.0 / 0.6
        braking, rest = braking_to_rest(sim, killed_at, deadline_s + braking_s + 10)
        assert braking and rest, "the robot did not brake to rest when the followed planner died"
        print(f"braking {braking[0] - killed_at:.2f} s after the kill ({braking[1]}), at rest "
              f"{rest[0] - killed_at:.2f} s after it")
        expected = ("planner liveliness lost",) if robot_dds == "cyclonedds" else PLANNER_LOST
        assert braking[1] in expected, f"braked for '{braking[1]}', expected one of {expected}"
        assert rest[0] - killed_at <= deadline_s + braking_s + 0.5, f"at rest only {rest[0] - killed_at:.2f} s after the kill"
        if robot_dds == "cyclonedds":
            assert "1 alive, the followed planner" in sim.output(), "the other planner was not alive at the loss"
        check_arrival(mission, max_ratio=10.0)
        assert "COLLISION" not in ns.procs["sim"].output()


def odom_jump(dds):
    """An odometry sample 100 m away mid-run: planner, mapping and mission each refuse it and say why."""
    with NodeSet(96 + VENDOR_DOMAIN[dds], dds=dds) as ns:
        sc, _ = open_node_set(ns, dds)
        mission = run_mission(ns, sc["goal"], dds=dds)
        wait_for_speed(mission)
        # Four nodes read odom here: planner, controller, mapping and localization.
        probe(ns, "jumper", ["odom-jump", "--dx", "100", "--readers", "4"], dds)
        check_arrival(mission)
        for name in ("planner", "controller", "mapping"):
            assert "jump of 100" in ns.procs[name].output(), f"{name} took the 100 m jump silently"
        assert sim_summary(ns)["collisions"] == 0


def case_kill_controller():
    """kill -9 of the onboard controller mid-run: the base's own watchdog (cmd_vel_timeout 0.5 s) brakes the
    robot to rest within the timeout plus its braking time; a restarted controller drives it on to the goal."""
    sc = read_scenario(OPEN)
    with NodeSet(172) as ns:
        controller = start_robot_side(ns, write_world(ns.log_dir, sc["map"]), sc["start"])
        sim = ns.procs["sim"]
        start_planner(ns)
        mission = run_mission(ns, sc["goal"])
        wait_for_speed(mission)
        killed_at = time.time()
        os.kill(controller.popen.pid, signal.SIGKILL)
        controller.popen.wait(timeout=5)
        timeout_s, braking_s, settle_s = 0.5, 1.0 / 0.6, 6 * 0.05  # watchdog, v_max / a_max, the motor lag
        assert sim.wait_for(r"base: at rest", timeout_s + braking_s + 10), "the base did not come to rest"
        timed_out = [l for l in sim.output().splitlines() if "base: cmd_vel timed out" in l]
        rest = [l for l in sim.output().splitlines() if "base: at rest" in l]
        t_out, t_rest = log_wall_time(timed_out[-1]) - killed_at, log_wall_time(rest[-1]) - killed_at
        print(f"the base timed out {t_out:.2f} s after the kill and was at rest {t_rest:.2f} s after it")
        assert t_out <= timeout_s + 0.3, f"the watchdog fired {t_out:.2f} s after the last command"
        assert t_rest <= timeout_s + braking_s + settle_s + 0.3, f"at rest only {t_rest:.2f} s after the kill"
        restarted = ns.start("controller-restarted", "controller_node", ["--robot", ROBOT])
        assert restarted.wait_for("controller ready", 30)
        check_arrival(mission, max_ratio=10.0)
        assert "COLLISION" not in sim.output()


def cmd_vel_outsider(dds, stamped):
    """A ROS 2 base's reader of cmd_vel (default QoS) hears the controller: Twist or TwistStamped by a
    setting, at the control rate, within the limits, TwistStamped stamped with the send time in base_link.
    The simulated base reads the same type, with its imperfections on, and the robot arrives."""
    sc = read_scenario(OPEN)
    flag = ["--cmd-vel-stamped", "true" if stamped else "false"]
    with NodeSet(174 + VENDOR_DOMAIN[dds], dds=dds) as ns:
        start_robot_side(ns, write_world(ns.log_dir, sc["map"]), sc["start"], dds=dds, controller_args=flag,
                         sim_args=flag)
        start_planner(ns, dds=dds)
        mission = run_mission(ns, sc["goal"], dds=dds)
        wait_for_speed(mission)
        probe_args = ["cmd-vel", "--timeout", "3"] + (["--stamped"] if stamped else [])
        out = probe(ns, "ros2-base", probe_args, dds).output()
        m = re.search(r"CMD_VEL (\d+) commands in ([0-9.]+) s \(([0-9.]+) Hz\), max \|v\| ([0-9.]+) m/s, "
                      r"max age ([0-9.]+) s, frame '([^']*)'", out)
        assert m, f"the probe heard no cmd_vel: {out}"
        print(m.group(0))
        n, hz, vmax, age, frame = int(m.group(1)), float(m.group(3)), float(m.group(4)), float(m.group(5)), m.group(6)
        assert hz >= 40.0, f"cmd_vel at {hz} Hz, the controller runs at 50"
        assert 0.2 < vmax <= 1.0 + 1e-6, f"max |v| {vmax} m/s"
        if stamped:
            assert frame == "base_link", f"TwistStamped in frame '{frame}'"
            assert age < 0.1, f"a TwistStamped {age:.3f} s old on arrival: not stamped with the send time"
        check_arrival(mission)
        assert sim_summary(ns)["collisions"] == 0


def case_planner_says_why():
    """A goal that does not plan says why, in the planner's status and once in its log: no odometry yet, no
    map -> odom yet, odometry in a frame the planner cannot place, odometry gone stale."""
    sc = read_scenario(OPEN)
    with NodeSet(176) as ns:
        ns.start("mapping", "mapping", ["--map", sc["map"]])
        planner = start_planner(ns)
        other = ns.start("planner-wheels", "planner_node", ["--robot", ROBOT, "--odom-frame", "wheels"])
        assert other.wait_for("planner ready", 30)
        mission = run_mission(ns, sc["goal"], timeout_s=60.0, extra=["--goal-subscribers", "2"])

        def said(proc, words, timeout_s=10):
            assert proc.wait_for(rf"goal \d+: [^\n]*{words}", timeout_s), f"{proc.name} never said '{words}'"
            return len(re.findall(rf"goal \d+: [^\n]*{words}", proc.output()))

        assert said(planner, "no odometry yet", timeout_s=30) == 1  # the mission waits 15 s for the robot first
        world = write_world(ns.log_dir, sc["map"])
        sim = ns.start("sim", "sim_node", ["--world", world, "--robot", ROBOT, "--start-x", str(sc["start"]["x"]),
                                           "--start-y", str(sc["start"]["y"])])
        assert sim.wait_for("sim ready", 30)
        assert said(planner, "no map -> odom transform yet") == 1
        assert said(other, "odometry is in frame 'odom', which the planner cannot place") == 1
        time.sleep(2.0)  # said once, not at every cycle
        assert said(planner, "no map -> odom transform yet") == 1, "said more than once"
        sim.signal(signal.SIGSTOP)  # the base goes silent
        try:
            assert said(planner, "odometry is stale") == 1
        finally:
            sim.signal(signal.SIGCONT)
        mission.stop()


def case_ros2_robot_node_set():
    """deploy/ros2-robot.yaml drives a ROS 2 robot it did not start, with no glue: a base that takes
    TwistStamped on /diff_drive_controller/cmd_vel and publishes odometry there (ros2_control on Jazzy), an
    AMCL stand-in publishing amcl_pose and tf map -> odom, no namespace; the goal comes as rviz2 sends it."""
    sc = read_scenario(OPEN)
    launcher = os.path.join(harness.BIN_DIR, "dtrrt_launch")
    node_set = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "deploy", "ros2-robot.yaml")
    with NodeSet(178, namespace="") as ns:
        world = write_world(ns.log_dir, sc["map"])
        sim = ns.start("sim", "sim_node", ["--world", world, "--robot", ROBOT, "--start-x", str(sc["start"]["x"]),
                                            "--start-y", str(sc["start"]["y"]), "--cmd-vel-topic",
                                            "diff_drive_controller/cmd_vel", "--cmd-vel-stamped", "true",
                                            "--summary-file", os.path.join(ns.log_dir, "sim.json")])
        amcl = ns.start("amcl", "localization", ["--topics-pose", "amcl_pose", "--noise-rate-hz", "20"])
        for p in (sim, amcl):
            assert p.wait_for("ready", 30), f"{p.name} did not become ready"
        stack = ns.start("stack", launcher, [node_set, "--domain", "178", "--set", f"map={sc['map']}", "--set",
                                             f"robot_file={ROBOT}", "--set", "cmd_vel_topic=diff_drive_controller/cmd_vel",
                                             "--set", "cmd_vel_stamped=true", "--set", "bridge_port=0"],
                         transport=False)
        assert stack.wait_for(r"\[planner[^\]]*\].*planner ready", 60), "the node set did not start"
        assert stack.wait_for(r"\[controller[^\]]*\].*controller ready", 60), "the controller did not start"
        g = sc["goal"]
        mission = run_mission(ns, g, extra=["--send-goal", "false"])
        assert mission.wait_for("watching for arrival", 20)
        probe(ns, "rviz2", ["goal", "--x", str(g["x"]), "--y", str(g["y"])], "fastdds")
        check_arrival(mission, max_ratio=2.0)
        assert sim_summary(ns)["collisions"] == 0


for _vendor in VENDOR_DOMAIN:
    for _case in (rviz_goal, zero_quaternion, refused_goal_keeps, two_planners, odom_jump, planner_failover):
        globals()[f"case_{_case.__name__}_{_vendor}"] = (lambda c, v: (lambda: c(v)))(_case, _vendor)

case_tf_fastdds = lambda: case_tf("fastdds")  # noqa: E731
case_cmd_vel_twist_fastdds = lambda: cmd_vel_outsider("fastdds", stamped=False)  # noqa: E731
case_cmd_vel_stamped_cyclonedds = lambda: cmd_vel_outsider("cyclonedds", stamped=True)  # noqa: E731
case_tf_cyclonedds = lambda: case_tf("cyclonedds")  # noqa: E731


BIG_SITE = os.path.join(os.environ.get("DTRRT_BENCH_SCENARIO_DIR", ""), "large", "site_100m.scenario.yaml")
BIG_GOAL = {"x": 93.0, "y": 24.5, "radius": 0.5}  # 95 m from the start, across three blocks of shelves


def big_map(dds, domain, drive):
    """The 100 m x 100 m, 2.5 cm site (16 M cells): mapping loads and publishes it, a planner that starts
    late gets it (transient-local), and the robot drives to a goal 95 m away (drive) or sets off (not)."""
    assert os.path.exists(BIG_SITE), f"{BIG_SITE} missing: build the target dtrrt_bench_scenarios"
    sc = read_scenario(BIG_SITE)
    with NodeSet(domain, dds=dds) as ns:
        world = write_world(ns.log_dir, sc["map"])
        start_robot_side(ns, world, sc["start"], dds=dds)
        # mapping said "ready: map ... published" (start_robot_side waits for it): the planner joins late.
        time.sleep(2.0)
        started = time.monotonic()
        planner = ns.start("planner", "planner_node", ["--robot", ROBOT], dds=dds)
        got = planner.wait_for(r"map: 4000x4000 cells", 30)
        assert got, f"the late planner never got the 16 M-cell map: {planner.output()[-2000:]}"
        print(f"late planner had the map {time.monotonic() - started:.2f} s after it started")
        assert planner.wait_for("planner ready", 30), "planner did not become ready"
        mission = run_mission(ns, BIG_GOAL, dds=dds, timeout_s=240.0)
        if drive:
            s = check_arrival(mission, max_ratio=1.6)
            assert s["lower_bound_s"] > 90.0, f"the route is only {s['lower_bound_s']:.1f} s"
        else:
            wait_for_speed(mission)
            assert "COLLISION" not in ns.procs["sim"].output()
        peak_kib = int([l for l in open(f"/proc/{planner.popen.pid}/status") if l.startswith("VmHWM")][0].split()[1])
        print(f"planner peak RSS: {peak_kib / 1024:.0f} MiB")
        assert peak_kib <= 1024 * 1024, f"the planner's peak RSS is {peak_kib / 1024:.0f} MiB, over 1 GiB"


case_big_map_fastdds = lambda: big_map("fastdds", 152, drive=True)  # noqa: E731
# On Cyclone the robot only sets off: the 95 m drive takes two minutes, and the vendor is not what it tests.
case_big_map_cyclonedds = lambda: big_map("cyclonedds", 153, drive=False)  # noqa: E731


# ---- Nav2's actions (issue 21): a ROS 2-style action client (tests/tools/action_client.cpp) drives the
# navigator, which gives the planner its targets. Domains 200-201.

RESULT = re.compile(r"^RESULT (-?\d+) (\d+) ?(.*)$", re.M)


def action_client(ns, name, args, timeout_s):
    client = ns.start(name, "action_client", list(args) + ["--timeout-s", str(timeout_s)])
    code = wait_exit(client, timeout_s + 30)
    out = client.output()
    m = RESULT.search(out)
    assert code == 0 and m, f"{name}: no result (exit {code}):\n{out[-3000:]}"
    return int(m.group(1)), int(m.group(2)), m.group(3), out


def navigator_set(ns):
    sc = read_scenario(OPEN)
    world = write_world(ns.log_dir, sc["map"])
    start_robot_side(ns, world, sc["start"])
    start_planner(ns)
    navigator = ns.start("navigator", "navigator", [])
    assert navigator.wait_for("navigator ready", 30), "the navigator did not become ready"
    return sc, navigator


def sim_at_rest(ns):
    ns.procs["sim"].stop()
    return json.load(open(os.path.join(ns.log_dir, "sim.json")))


SUCCEEDED, CANCELED, ABORTED = 4, 5, 6


def case_navigate_to_pose():
    """Unusable goals end ABORTED with a message naming the problem; a goal is reached (SUCCEEDED) with
    feedback whose distance_remaining falls; a second goal preempts the first (ABORTED, "preempted")."""
    with NodeSet(200) as ns:
        sc, navigator = navigator_set(ns)
        goal = sc["goal"]
        for label, args, words in [
                ("nan", ["to", "1", "5", "--nan"], "NaN"),
                ("zero_quaternion", ["to", "6", "5", "--orientation-zero"], "zero quaternion"),
                ("other_frame", ["to", "6", "5", "--frame", "odom"], "frame 'odom'"),
                ("outside", ["to", "500", "-40"], "outside"),
                ("through_nan", ["through", "3,5", "nan,5"], "pose 1")]:
            status, code, msg, _ = action_client(ns, f"client-{label}", args, 40)
            assert status == ABORTED and code != 0, f"{label}: status {status}, code {code}: {msg}"
            assert words.lower() in msg.lower(), f"{label}: the error message does not say '{words}': {msg}"
        status, code, msg, out = action_client(ns, "client-reach", ["to", str(goal["x"]), str(goal["y"])], 120)
        assert status == SUCCEEDED and code == 0, f"the goal was not reached: status {status}: {msg}"
        distances = [float(d) for d in re.findall(r"^FEEDBACK ([0-9.]+)", out, re.M)]
        assert len(distances) >= 20, f"only {len(distances)} feedback messages"
        assert distances[0] > 8.0 and distances[-1] < 1.0, f"distance_remaining did not fall: {distances[:3]} ... {distances[-3:]}"
        accepted = re.search(r"^ACCEPTED (\d+)", out, re.M)
        print(f"goal to acceptance {accepted.group(1)} ms, {len(distances)} feedback messages")
        # Preemption: a goal back west, then another before it is reached.
        first = ns.start("client-first", "action_client", ["to", "3", "5", "--timeout-s", "60"])
        assert first.wait_for("ACCEPTED", 30), f"the first goal was not accepted:\n{first.output()}"
        time.sleep(2.0)
        status, code, msg, _ = action_client(ns, "client-second", ["to", "9", "5"], 120)
        assert status == SUCCEEDED, f"the preempting goal: status {status}: {msg}"
        wait_exit(first, 30)
        m = RESULT.search(first.output())
        assert m and int(m.group(1)) == ABORTED and "preempted" in m.group(3), f"first goal: {first.output()[-500:]}"
        s = sim_at_rest(ns)
        assert s["collisions"] == 0, f"collisions: {s}"


def case_navigate_cancel_and_waypoints():
    """A cancel mid-run ends CANCELED with the robot at rest; three poses are driven through in order,
    stopping only at the last (SUCCEEDED, poses remaining falling 2, 1, 0)."""
    with NodeSet(201) as ns:
        sc, navigator = navigator_set(ns)
        goal = sc["goal"]
        status, code, msg, out = action_client(ns, "client-cancel", ["to", str(goal["x"]), str(goal["y"]),
                                                                    "--cancel-after", "4"], 60)
        assert status == CANCELED, f"after a cancel: status {status}: {msg}\n{out[-1500:]}"
        assert re.search(r"^CANCEL 0 1$", out, re.M), f"the cancel reply: {out[-1500:]}"
        cancel_ms = int(re.search(r"^CANCELING (\d+)", out, re.M).group(1))
        time.sleep(1.0)
        # At rest: the controller's status says so (the robot stays where the cancel left it).
        statuses = ns.start("statuses", "rogue_publisher", ["status", "--seconds", "3"])
        wait_exit(statuses, 20)
        mid = [json.loads(l[7:]) for l in statuses.output().splitlines() if l.startswith("STATUS ")]
        sims = [s for s in mid if s.get("node") == "sim"]
        assert sims and all(abs(s.get("v", 0.0)) < 0.05 for s in sims[-3:]), f"not at rest after the cancel: {sims[-3:]}"
        print(f"cancel sent {cancel_ms} ms after the goal")
        status, code, msg, out = action_client(ns, "client-through",
                                               ["through", "7,3", "11,6", f"{goal['x']},{goal['y']}"], 150)
        assert status == SUCCEEDED, f"waypoints: status {status}: {msg}\n{out[-1500:]}"
        remaining = [int(r) for r in re.findall(r"^FEEDBACK [0-9.]+ (\d+)", out, re.M)]
        order = [r for k, r in enumerate(remaining) if k == 0 or r != remaining[k - 1]]
        assert order == [2, 1, 0], f"poses remaining went {order}, not 2, 1, 0"
        s = sim_at_rest(ns)
        assert s["collisions"] == 0, f"collisions: {s}"


def walled_off_map(directory):
    """A 20 m x 10 m room (5 cm cells) with a closed 2 m box of 0.2 m walls around (14, 5)."""
    res, w, h = 0.05, 400, 200
    pixels = bytearray([254]) * (w * h)
    for j in range(h):
        for i in range(w):
            x, y = (i + 0.5) * res, (h - 1 - j + 0.5) * res
            in_outer = abs(x - 14.0) <= 1.2 and abs(y - 5.0) <= 1.2
            in_inner = abs(x - 14.0) < 1.0 and abs(y - 5.0) < 1.0
            if in_outer and not in_inner:
                pixels[j * w + i] = 0
    with open(os.path.join(directory, "walled.pgm"), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (w, h) + bytes(pixels))
    path = os.path.join(directory, "walled.map.yaml")
    with open(path, "w") as f:
        f.write("image: walled.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return path


def case_navigate_unreachable():
    """A free goal walled off from the robot: the planner finds no path, and the goal ends ABORTED with the
    reason within the navigator's no-path timeout (5 s here) after the planner says so."""
    with NodeSet(202) as ns:
        world = write_world(ns.log_dir, walled_off_map(ns.log_dir))
        start_robot_side(ns, world, {"x": 2.0, "y": 5.0, "theta": 0.0})
        start_planner(ns)
        navigator = ns.start("navigator", "navigator", ["--no-path-timeout-s", "5"])
        assert navigator.wait_for("navigator ready", 30), "the navigator did not become ready"
        started = time.monotonic()
        status, code, msg, _ = action_client(ns, "client-walled", ["to", "14", "5"], 90)
        took = time.monotonic() - started
        print(f"walled-off goal ended after {took:.1f} s: {msg}")
        assert status == ABORTED and code != 0, f"a walled-off goal: status {status}: {msg}"
        assert "no path" in msg, f"the error message does not say why: {msg}"
        # The planner reports no path after exec.no_path_after_s (10 s); then 5 s; plus start-up and slack.
        assert took < 40.0, f"ABORTED only after {took:.1f} s"
        s = sim_at_rest(ns)
        assert s["collisions"] == 0, f"collisions: {s}"


if __name__ == "__main__":
    name = sys.argv[1]
    globals()["case_" + name]()
    print(f"case {name}: passed")

