"""The planner on one computer, the robot on another: two network namespaces joined by a veth pair, and the
link between them failing. Run one case: python3 cases.py CASE. ctest label `deploy`.

Offboard: planner, mapping, mission. Onboard: controller_node (trajectory in, cmd_vel out), sim_node (the world
and the base), localization.
"""
import json
import os
import re
import signal
import sys
import time

from netns import Link, SplitSet, harness, host

SCENARIOS = os.path.join(harness.SHARED_DIR, "scenarios")
ROBOT = os.path.join(SCENARIOS, "robot.yaml")
OPEN = os.path.join(SCENARIOS, "open.scenario.yaml")
DEADLINE_S = 1.0          # the trajectory's DDS deadline and the onboard stale period (controller defaults)
A_MAX = 0.6               # m/s^2, robot.yaml
V_MAX = 1.0
SCHEDULING_SLACK_S = 0.3  # a 100 Hz loop and log stamps to the millisecond on two shared cores


def start_onboard(ns, world, start, extra=(), sim_extra=()):
    """The robot's nodes in its namespace; returns the controller, whose log says how it drives and brakes.
    `extra` goes to the controller, `sim_extra` to the simulated base."""
    sim = ns.start_in("on", "sim", "sim_node",
                      ["--world", world, "--robot", ROBOT, "--start-x", str(start["x"]), "--start-y",
                       str(start["y"]), "--start-theta", str(start.get("theta", 0.0)),
                       "--summary-file", os.path.join(ns.log_dir, "sim.json")] + list(sim_extra))
    controller = ns.start_in("on", "controller", "controller_node",
                             ["--robot", ROBOT, "--summary-file", os.path.join(ns.log_dir, "controller.json")]
                             + list(extra))
    loc = ns.start_in("on", "localization", "localization",
                      ["--noise-sigma-xy", "0.005", "--noise-sigma-theta", "0.002", "--noise-rate-hz", "20"])
    for p in (sim, controller, loc):
        assert p.wait_for("ready", 30), f"{p.name} did not become ready"
    return controller


def start_offboard(ns, map_path, goal, timeout_s=120.0):
    mapping = ns.start_in("off", "mapping", "mapping", ["--map", map_path])
    planner = ns.start_in("off", "planner", "planner_node", ["--robot", ROBOT])
    for p in (mapping, planner):
        assert p.wait_for("ready", 30), f"{p.name} did not become ready"
    mission = ns.start_in("off", "mission", "mission",
                          ["--goal-x", str(goal["x"]), "--goal-y", str(goal["y"]), "--goal-radius",
                           str(goal.get("radius", 0.5)), "--robot", ROBOT, "--timeout-s", str(timeout_s),
                           "--svg", os.path.join(ns.log_dir, "mission.svg")])
    return planner, mission


def arrival(mission, timeout_s=200):
    code = mission.popen.wait(timeout=timeout_s)
    s = harness.last_json_line(mission.output(), "arrived")
    assert s is not None, "mission printed no summary"
    print("summary:", json.dumps(s))
    assert code == 0, f"mission exit code {code}: {s.get('outcome')}"
    assert s["arrived"] is True and s["collisions"] == 0, s
    return s


def sim_summary(ns):
    ns.procs["sim"].stop()
    return json.load(open(os.path.join(ns.log_dir, "sim.json")))


def controller_summary(ns):
    ns.procs["controller"].stop()
    return json.load(open(os.path.join(ns.log_dir, "controller.json")))


def check_external_quiet(link, veth_before, watch):
    moved = link.external_moved()
    veth = {k: v - veth_before[k] for k, v in link.veth_counters().items()}
    watch.stop()
    print(f"packets: veth {veth}, host external interface {link.external} {moved}; {watch.report()}")
    assert veth["tx_packets"] > 300 and veth["rx_packets"] > 300, f"little traffic on the link: {veth}"
    assert watch.ours == 0, f"this stack's packets crossed the host's external interface: {watch.report()}"
    # The host's own unrelated traffic is a handful of packets at most; the run's DDS traffic is thousands
    # (about 1000 to 3500 each way in 15 s). More than that is allowed only when the watch saw every packet
    # sent and none was ours: another program's download (a second suite's npm ci), not a leak.
    if moved["tx_packets"] > 5:
        assert watch.sent >= moved["tx_packets"], (
            f"the host's external interface sent {moved['tx_packets']} packets, and the watch saw only "
            f"{watch.sent} of them")


def wall_time(line):
    """Wall time of a spdlog line '[HH:MM:SS.mmm] ...' (local time, today)."""
    import datetime
    clock = datetime.datetime.strptime(line[1:13], "%H:%M:%S.%f").time()
    return datetime.datetime.combine(datetime.date.today(), clock).timestamp()


def first_line_after(text, pattern, after):
    for line in text.splitlines():
        if re.search(pattern, line) and wall_time(line) >= after:
            return line
    return None


def rest_after_cut(sim_text, cut_at):
    """(seconds from the cut to rest, speed when braking began, the braking line) from the controller's log,
    or None when it did not brake to rest after `cut_at`."""
    braking = first_line_after(sim_text, r"mode: braking", cut_at)
    stopped = first_line_after(sim_text, r"mode: stopped", cut_at)
    if not (braking and stopped):
        return None
    v = float(re.search(r"v (-?[0-9.]+)", braking).group(1))
    return wall_time(stopped) - cut_at, v, braking


def wait_at_speed(mission, timeout_s=60):
    assert mission.wait_for(r"speed 0\.[7-9]|speed 1\.0", timeout_s), "the robot never got up to speed"


def scenario():
    return harness.read_scenario(OPEN)


def case_split(dds, multicast, late_link=False):
    """The whole mission across the link; the host's external interface carries none of it. With
    `late_link`, the robot's network comes up 2 s after its nodes started: they wait for it."""
    sc = scenario()
    with Link(f"split{dds[0]}", 1 if dds == "fastdds" else 2) as link:
        link.multicast(multicast)
        veth_before = link.veth_counters()
        watch = host.ExternalWatch(link.external)
        with watch, SplitSet(link, 100 if dds == "fastdds" else 101, dds=dds) as ns:
            world = harness.write_world(ns.log_dir, sc["map"])
            if late_link:
                link.robot_link(False)
                sim = ns.start_in("on", "sim", "sim_node", ["--world", world, "--robot", ROBOT, "--start-x",
                                                           str(sc["start"]["x"]), "--start-y", str(sc["start"]["y"])])
                controller = ns.start_in("on", "controller", "controller_node", ["--robot", ROBOT])
                for p in (sim, controller):
                    assert p.wait_for("waiting for network interface", 10), f"{p.name} did not wait for its network"
                time.sleep(2.0)
                link.robot_link(True)
                for p in (sim, controller):
                    assert p.wait_for("ready", 30), f"{p.name} did not become ready once its network was up"
                ns.start_in("on", "localization", "localization", ["--noise-rate-hz", "20"])
            else:
                start_onboard(ns, world, sc["start"])
            _, mission = start_offboard(ns, sc["map"], sc["goal"])
            s = arrival(mission)
            print(f"travel time {s['travel_time_s']:.2f} s, {s['ratio']:.2f} x the lower bound")
            check_external_quiet(link, veth_before, watch)


def case_link_cut():
    """The link is cut for 3 s mid-trajectory: the robot is at rest within the deadline plus its braking
    time, then the planner resumes from where it stopped, and the goal is reached."""
    sc = scenario()
    with Link("cut", 3) as link, SplitSet(link, 103) as ns:
        world = harness.write_world(ns.log_dir, sc["map"])
        controller = start_onboard(ns, world, sc["start"])
        planner, mission = start_offboard(ns, sc["map"], sc["goal"])
        wait_at_speed(mission)
        cut_at = time.time()
        link.cut()
        time.sleep(3.0)
        link.restore()
        restored_at = time.time()
        rest = rest_after_cut(controller.output(), cut_at)
        assert rest, "the robot did not brake to rest while the link was cut"
        rest_s, v, braking = rest
        bound = DEADLINE_S + v / A_MAX + SCHEDULING_SLACK_S
        print(f"link cut: braking after {wall_time(braking) - cut_at:.2f} s ({braking.split('mode: ')[1]}), "
              f"at rest after {rest_s:.2f} s; bound {bound:.2f} s = deadline {DEADLINE_S} + {v:.2f}/{A_MAX} "
              f"+ {SCHEDULING_SLACK_S}")
        assert rest_s <= bound, f"at rest {rest_s:.2f} s after the cut, bound {bound:.2f} s"
        assert cut_at + rest_s <= restored_at, "the robot was still moving when the link came back"
        s = arrival(mission)
        resumed = first_line_after(controller.output(), r"mode: tracking", restored_at)
        assert resumed, "the robot never tracked a trajectory again"
        print(f"first trajectory tracked {wall_time(resumed) - restored_at:.2f} s after the link came back")
        assert sim_summary(ns)["collisions"] == 0


def case_loss():
    """20 % of the packets lost each way on the link: the goal is still reached, with no collision."""
    sc = scenario()
    with Link("loss", 4) as link, SplitSet(link, 104) as ns:
        link.lose(20)
        world = harness.write_world(ns.log_dir, sc["map"])
        start_onboard(ns, world, sc["start"])
        _, mission = start_offboard(ns, sc["map"], sc["goal"])
        s = arrival(mission)
        print(f"with 20 % loss: travel time {s['travel_time_s']:.2f} s, {s['ratio']:.2f} x the lower bound")
        assert sim_summary(ns)["collisions"] == 0


def case_clock_skew(offset):
    """The robot's clock is `offset` s off the planner's: the robot never follows a trajectory, and the side
    that can tell says why. Within the planner's odometry age limit (0.5 s) the robot sees the trajectories
    mistimed; further behind, the planner sees the odometry stale on arrival and sends nothing."""
    sc = scenario()
    net = {2.0: 5, -0.3: 6, -2.0: 12}[offset]
    with Link(f"skew{net}", net) as link, SplitSet(link, 100 + net) as ns:
        world = harness.write_world(ns.log_dir, sc["map"])
        skew = ["--clock-offset-s", str(offset)]  # every onboard process keeps the robot's clock
        controller = start_onboard(ns, world, sc["start"], extra=skew, sim_extra=skew)
        planner, mission = start_offboard(ns, sc["map"], sc["goal"], timeout_s=12.0)
        assert mission.popen.wait(timeout=40) != 0, "the mission succeeded with mistimed trajectories"
        c = controller_summary(ns)
        s = sim_summary(ns)
        print("sim summary:", json.dumps(s), "controller summary:", json.dumps(c))
        assert s["distance_m"] < 0.05, f"the robot moved {s['distance_m']:.2f} m on mistimed trajectories"
        assert s["collisions"] == 0
        if offset < -0.5:
            said = re.search(r"odom refused: (stamped [^\n]*synchronised\?)", planner.output())
            assert said, "the planner did not say why it ignores the odometry"
            print("planner:", said.group(1))
            return
        refusal = re.search(r"trajectory refused: trajectory \d+: (clock skew[^\n]*)", controller.output())
        assert refusal, "the robot did not say why it refused the trajectories"
        print("robot:", refusal.group(1))
        assert c["clock_skewed"] is True
        assert abs(c["clock_offset_s"] - offset) < 0.05, f"estimated offset {c['clock_offset_s']}"


def case_monitor_while_cut(distance, monitor=True):
    """While the link is cut, a world obstacle appears `distance` m ahead of the moving robot (centre to its
    edge): the onboard collision monitor brakes it, and it does not touch the obstacle. With the monitor off
    (the control), at 1.3 m the braking for the lost link alone comes too late: the planner's liveliness is
    lost up to 0.5 s after the cut, 0.5 m at 1 m/s, and braking takes 0.83 m more."""
    sc = scenario()
    net = {1.5: 7, 1.3: 10}[distance] + (0 if monitor else 1)
    with Link(f"mon{net}", net) as link, SplitSet(link, 100 + net) as ns:
        world = harness.write_world(ns.log_dir, sc["map"])
        controller = start_onboard(ns, world, sc["start"],
                                   extra=["--collision-monitor", "true" if monitor else "false"],
                                   sim_extra=["--drop-obstacle-distance", str(distance)])
        sim = ns.procs["sim"]
        _, mission = start_offboard(ns, sc["map"], sc["goal"])
        wait_at_speed(mission)
        link.cut()
        sim.signal(signal.SIGUSR1)  # sim_node drops a circle --drop-obstacle-distance ahead
        assert sim.wait_for(r"dropped a circle", 5), "no obstacle was dropped"
        if not monitor:
            time.sleep(4.0)
            summary = sim_summary(ns)
            print("sim summary:", json.dumps(summary))
            assert summary["collisions"] >= 1, "no collision without the monitor: the monitor cases prove nothing"
            return
        assert controller.wait_for(r"collision monitor: obstacle", 5), "the collision monitor did not brake"
        time.sleep(3.0)
        link.restore()
        arrival(mission)
        c = controller_summary(ns)
        summary = sim_summary(ns)
        print("sim summary:", json.dumps(summary), "controller summary:", json.dumps(c))
        assert summary["collisions"] == 0
        assert c["protective_stops"] >= 1


CASES = {
    "split_fastdds_late_link": lambda: case_split("fastdds", multicast=True, late_link=True),
    "split_cyclonedds_unicast": lambda: case_split("cyclonedds", multicast=False),
    "link_cut": case_link_cut,
    "loss_20": case_loss,
    "clock_ahead": lambda: case_clock_skew(2.0),
    "clock_behind": lambda: case_clock_skew(-0.3),
    "clock_far_behind": lambda: case_clock_skew(-2.0),
    "monitor_while_cut": lambda: case_monitor_while_cut(1.5),
    "monitor_closer_while_cut": lambda: case_monitor_while_cut(1.3),
    "monitor_off_collides": lambda: case_monitor_while_cut(1.3, monitor=False),
}

if __name__ == "__main__":
    if os.geteuid() != 0:
        print("these tests make network namespaces: they need root (or CAP_NET_ADMIN)")
        sys.exit(77 if os.environ.get("DTRRT_REQUIRE_NETNS") != "1" else 1)
    CASES[sys.argv[1]]()
