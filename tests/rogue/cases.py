"""A rogue publisher against a live node set, for one vendor: python3 cases.py fastdds|cyclonedds.

Every malformed sample of issue 11's list goes to the node that reads it. Each such node must name what was
wrong (a log line), count it in its status message (a counter per input and reason) and carry on; the robot
must stay within its limits and never collide, and in the end still reach a goal sent the ordinary way.
"""
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
INTEGRATION = os.path.join(HERE, "..", "integration")
sys.path.insert(0, INTEGRATION)

import harness  # noqa: E402
from harness import NodeSet, read_scenario, write_world  # noqa: E402

SCENARIOS = os.path.join(harness.SHARED_DIR, "scenarios")
ROBOT = os.path.join(SCENARIOS, "robot.yaml")
DOMAINS = {"fastdds": 150, "cyclonedds": 151}

# (case, node whose status must count it, input that node names). Trajectory cases run before any planner
# is up, so that the robot is bound to no planner and checks the sample itself.
BEFORE_PLANNER = [
    ("trajectory_non_increasing", "controller", "trajectory"),
    ("trajectory_nan", "controller", "trajectory"),
    ("trajectory_overspeed", "controller", "trajectory"),
    ("trajectory_far", "controller", "trajectory"),
    ("trajectory_other_frame", "controller", "trajectory"),
    ("cmd_vel_nan", "sim", "cmd_vel"),
    ("odom_nan", "controller", "odom"),
    ("odom_jump", "controller", "odom"),
    ("scan_nan", "mapping", "scan"),
    ("scan_huge", "mapping", "scan"),
    ("odom_nan", "localization", "odom"),
    ("odom_jump", "mapping", "odom"),
]
WITH_PLANNER = [
    ("map_nan_resolution", "planner", "map"),
    ("map_zero_resolution", "planner", "map"),
    ("map_size_mismatch", "planner", "map"),
    ("map_huge_size", "planner", "map"),
    ("update_out_of_bounds", "planner", "map_updates"),
    ("update_negative", "planner", "map_updates"),
    ("goal_nan", "planner", "goal_pose"),
    ("goal_inf", "planner", "goal_pose"),
    ("goal_outside", "planner", "goal_pose"),
    ("odom_nan", "planner", "odom"),
    ("odom_jump", "planner", "odom"),
    ("pose_nan", "planner", "pose"),
    ("pose_jump", "planner", "pose"),
]
# How many nodes read each topic, before the planner is up and after: the rogue sends only once all of them are
# matched, so that a node discovered late (a loaded machine) still gets every sample.
READERS_BEFORE_PLANNER = {"trajectory": 1, "cmd_vel": 1, "odom": 3, "scan": 2}
READERS_WITH_PLANNER = {"trajectory": 2, "cmd_vel": 1, "odom": 4, "scan": 2, "map": 2, "map_updates": 2,
                        "goal_pose": 2, "pose": 1}
# Sent while the robot follows the real planner to a goal.
WHILE_MOVING = [("trajectory_second_planner", "controller", "trajectory")]


class Statuses:
    """One listener for the whole test: the latest status line of each node, twice a second."""

    def __init__(self, ns):
        self.proc = ns.start("statuses", "rogue_publisher", ["status", "--seconds", "3600"])

    def latest(self):
        out = {}
        for line in self.proc.output().splitlines():
            if line.startswith("STATUS "):
                try:
                    s = json.loads(line[len("STATUS "):])
                except json.JSONDecodeError:  # a line being written
                    continue
                out[s["node"]] = s
        return out

    def wait(self, ok, what, timeout_s=15.0):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            status = self.latest()
            if ok(status):
                return status
            time.sleep(0.25)
        raise AssertionError(f"{what} within {timeout_s} s; latest statuses: {self.latest()}")


def count(status, node, topic):
    """(total refusals of topic by node, {reason: count}, the node's status)."""
    s = status.get(node)
    if s is None:
        return 0, {}, None
    by_reason = {r["reason"]: r["count"] for r in s["refusals"] if r["input"] == topic}
    return sum(by_reason.values()), by_reason, s


def send(ns, case, at, tag, readers):
    rogue = ns.start(f"rogue-{case}-{tag}", "rogue_publisher",
                     [case, "--seconds", "1", "--readers", str(readers), "--x", str(at["x"]), "--y", str(at["y"])])
    code = rogue.popen.wait(timeout=60)
    assert code == 0 and "SENT" in rogue.output(), f"{case}: the rogue could not send: {rogue.output()[-500:]}"


def run_cases(ns, st, cases, at, tag, table, readers):
    for case, node, topic in cases:
        status = st.wait(lambda s: node in s and "sim" in s, f"statuses of {node} and sim")
        before, reasons_before, _ = count(status, node, topic)
        send(ns, case, at, tag, readers[topic])
        status = st.wait(lambda s: count(s, node, topic)[0] > before, f"{case}: {node} counting a refusal of {topic}")
        after, reasons_after, s = count(status, node, topic)
        grown = [r for r, n in reasons_after.items() if n > reasons_before.get(r, 0)]
        table.append((case, node, topic, after - before, "; ".join(grown)))
        print(f"{case:28s} {node:12s} +{after - before:3d}  {grown}", flush=True)
        for name, proc in ns.procs.items():
            if name in ("sim", "controller", "mapping", "localization", "planner"):
                assert proc.alive(), f"{case}: {name} died:\n{proc.output()[-3000:]}"
        sim = status.get("sim")
        assert sim and sim["collisions"] == 0, f"{case}: the robot collided: {sim}"


def check_named(proc, words):
    """The node's log names what was wrong."""
    text = proc.output()
    for w in words:
        assert w in text, f"{proc.name}'s log never names '{w}'"


def main(vendor):
    sc = read_scenario(os.path.join(SCENARIOS, "open.scenario.yaml"))
    start = sc["start"]
    table = []
    with NodeSet(DOMAINS[vendor], dds=vendor, namespace="rg") as ns:
        world = write_world(ns.log_dir, sc["map"])
        sim = ns.start("sim", "sim_node", ["--world", world, "--robot", ROBOT, "--start-x", str(start["x"]),
                                           "--start-y", str(start["y"]), "--start-theta",
                                           str(start.get("theta", 0.0)), "--summary-file",
                                           os.path.join(ns.log_dir, "sim.json")])
        controller = ns.start("controller", "controller_node", ["--robot", ROBOT])
        mapping = ns.start("mapping", "mapping", ["--map", sc["map"]])
        localization = ns.start("localization", "localization", ["--noise-rate-hz", "20"])
        for p in (sim, controller, mapping, localization):
            assert p.wait_for("ready", 30), f"{p.name} did not become ready"
        st = Statuses(ns)
        run_cases(ns, st, BEFORE_PLANNER, start, "a", table, READERS_BEFORE_PLANNER)
        s = st.latest()["sim"]
        assert s["distance"] < 0.05, f"the robot moved on rogue trajectories alone: {s}"

        planner = ns.start("planner", "planner_node", ["--robot", ROBOT])
        assert planner.wait_for("planner ready", 30), "planner did not become ready"
        assert planner.wait_for(r"map: \d+x\d+ cells", 30), "the planner never took the real map"
        run_cases(ns, st, WITH_PLANNER, start, "b", table, READERS_WITH_PLANNER)

        goal = sc["goal"]
        mission = ns.start("mission", "mission", ["--goal-x", str(goal["x"]), "--goal-y", str(goal["y"]),
                                                  "--goal-radius", str(goal.get("radius", 0.5)), "--robot",
                                                  ROBOT, "--timeout-s", "120"])
        assert mission.wait_for(r"speed 0\.[2-9]|speed 1\.", 60), "the robot never got going"
        here = st.latest()["sim"]
        run_cases(ns, st, WHILE_MOVING, {"x": here["x"], "y": here["y"]}, "c", table, READERS_WITH_PLANNER)
        code = mission.popen.wait(timeout=200)
        summary = harness.last_json_line(mission.output(), "arrived")
        assert code == 0 and summary and summary["arrived"], f"the goal was not reached: {summary}"
        assert summary["collisions"] == 0, f"collisions: {summary}"
        check_named(planner, ["map refused", "map_updates refused", "goal_pose refused", "odom refused"])
        check_named(controller, ["trajectory refused", "trajectory ignored", "odom refused"])
        check_named(sim, ["cmd_vel refused"])
        check_named(mapping, ["scan ignored"])
    print("case | node | input | counted | reason (numbers as #)")
    for row in table:
        print(" | ".join(str(v) for v in row))
    print(f"rogue {vendor}: passed ({len(table)} cases)")


if __name__ == "__main__":
    main(sys.argv[1])
