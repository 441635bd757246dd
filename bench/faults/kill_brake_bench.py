#!/usr/bin/env python3
"""Kill-to-brake: kill -9 of the planner while the robot drives, many times, on each vendor pairing.

For every kill it reads the robot side's log and reports which brake fired first (the planner's liveliness
lease, the trajectory's deadline, the onboard staleness check, or the plan running out), when each brake was
heard after the kill, and when the robot was at rest, against the bound deadline + braking time. Then it
restarts the planner, lets the robot get up to speed again and kills it again; missions go back and forth
across the open scenario. Not a test: it prints figures (p50 and max per pairing).

  python3 bench/faults/kill_brake_bench.py [--kills 20] [--pairs fastdds:cyclonedds,...] [--json FILE]

A pairing is PLANNER_VENDOR:ROBOT_VENDOR.
"""
import argparse
import datetime
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration"))
import harness  # noqa: E402
from harness import NodeSet, read_scenario, write_world  # noqa: E402

ALL_PAIRS = ("fastdds:fastdds", "fastdds:cyclonedds", "cyclonedds:fastdds", "cyclonedds:cyclonedds")
# What the robot side logs for each brake (the first one sets the braking mode; later ones are logged too).
BRAKES = {
    "liveliness": r"planner liveliness lost",
    "deadline": r"trajectory deadline missed",
    "stale": r"mode: braking \(trajectory is stale\)",
    "ended": r"mode: braking \(trajectory ended\)",
}
FIRST = r"mode: braking \(([^)]*)\)"
# At rest: stopped, or a new trajectory taken up from (nearly) rest before the stop was logged.
REST = r"mode: stopped|mode: tracking \(tracking\) at \([^)]*\), v 0\.0[0-4]"


def log_time(line):
    """Wall time of a [HH:MM:SS.mmm] log line (local time, today)."""
    m = re.search(r"\[(\d\d:\d\d:\d\d\.\d{3})\]", line)
    if not m:
        return None
    clock = datetime.datetime.strptime(m.group(1), "%H:%M:%S.%f").time()
    return datetime.datetime.combine(datetime.date.today(), clock).timestamp()


def first_after(text, pattern, t0, t1=float("inf")):
    regex = re.compile(pattern)
    for line in text.splitlines():
        t = log_time(line)
        if t is None or t < t0 or t > t1:
            continue
        m = regex.search(line)
        if m:
            return t, m
    return None


def reason_kind(reason):
    """The brake a `mode: braking (reason)` line names."""
    for kind, words in (("liveliness", "liveliness"), ("deadline", "deadline"), ("stale", "stale"),
                        ("ended", "ended")):
        if words in reason:
            return kind
    return reason


class Rig:
    def __init__(self, ns, args, planner_dds, robot_dds):
        self.ns, self.args, self.planner_dds, self.robot_dds = ns, args, planner_dds, robot_dds
        self.sc = read_scenario(os.path.join(args.shared, "scenarios", "open.scenario.yaml"))
        self.robot = os.path.join(args.shared, "scenarios", "robot.yaml")
        self.restarts = 0
        self.missions = 0

    def start(self):
        ns, sc = self.ns, self.sc
        world = write_world(ns.log_dir, sc["map"])
        sim = ns.start("sim", "sim_node", ["--world", world, "--robot", self.robot,
                                           "--start-x", str(sc["start"]["x"]), "--start-y",
                                           str(sc["start"]["y"])], dds=self.robot_dds)
        # The robot side: its controller is what brakes, and its log says when and why.
        self.sim = ns.start("controller", "controller_node", ["--robot", self.robot], dds=self.robot_dds)
        mapping = ns.start("mapping", "mapping", ["--map", sc["map"]], dds=self.robot_dds)
        loc = ns.start("localization", "localization", [], dds=self.robot_dds)
        for p in (sim, self.sim, mapping, loc):
            assert p.wait_for("ready", 30), f"{p.name} did not become ready"
        self.start_planner()
        self.next_mission()

    def start_planner(self):
        name = f"planner{self.restarts}"
        self.restarts += 1
        self.planner = self.ns.start(name, "planner_node", ["--robot", self.robot], dds=self.planner_dds)
        assert self.planner.wait_for("planner ready", 30), "planner did not become ready"

    def next_mission(self):
        goal = self.sc["goal"] if self.missions % 2 == 0 else self.sc["start"]
        self.missions += 1
        self.mission = self.ns.start(f"mission{self.missions}", "mission",
                                     ["--goal-x", str(goal["x"]), "--goal-y", str(goal["y"]), "--goal-radius",
                                      "0.5", "--robot", self.robot, "--timeout-s", "120"],
                                     dds=self.planner_dds)

    def wait_speed(self, after, timeout_s=60.0):
        """Waits until the robot drives at 0.7 m/s or more (the mission's progress lines)."""
        deadline = time.time() + timeout_s
        seen = 0
        while time.time() < deadline:
            if not self.mission.alive():
                self.next_mission()
                seen = 0
                continue
            text = self.mission.output()
            speeds = [float(v) for v in re.findall(r"speed\s+([0-9.]+)", text)]
            if len(speeds) > seen:
                seen = len(speeds)
                if speeds[-1] >= 0.7 and time.time() > after:
                    return True
            time.sleep(0.05)
        return False

    def kill_once(self):
        killed_at = time.time()
        os.kill(self.planner.popen.pid, signal.SIGKILL)
        self.planner.popen.wait(timeout=5)
        time.sleep(self.args.settle_s)
        row = {"kill": killed_at}
        row.update(brakes_after(self.sim.output(), killed_at))
        self.start_planner()
        return row


class ContainerRig:
    """The compose split set (tests/deploy/containers): the planner offboard, the robot onboard, on one internal
    network. Missions are run inside the mapping container (offboard), alternately to each end of the room."""

    def __init__(self, run, args):
        self.run, self.args = run, args
        self.sc = read_scenario(os.path.join(args.shared, "scenarios", "open.scenario.yaml"))
        self.missions = 0
        self.mission = None

    def start(self):
        import cases  # the deployment tests' scenario set-up
        self.run.env.update(cases.open_scenario(self.run))
        # The compose mission goes to where the robot stands and ends at once; the legs are run below.
        self.run.env.update({"DTRRT_GOAL_X": str(self.sc["start"]["x"]), "DTRRT_GOAL_Y": str(self.sc["start"]["y"])})
        self.run.build_image()
        self.run.up()
        self.run.wait_exit("mission", 120)

    def next_mission(self):
        goal = self.sc["goal"] if self.missions % 2 == 0 else self.sc["start"]
        self.missions += 1
        log = open(os.path.join(self.run.out_dir, f"mission{self.missions}.log"), "w")
        argv = ["podman", "exec", self.run.container("mapping"), "mission", "--goal-x", str(goal["x"]), "--goal-y",
                str(goal["y"]), "--robot", "/dtrrt/scenarios/robot.yaml", "--timeout-s", "120"]
        self.mission = (subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, env=self.run.env), log.name)

    def wait_speed(self, after, timeout_s=90.0):
        deadline = time.time() + timeout_s
        while time.time() < deadline:
            if self.mission is None or self.mission[0].poll() is not None:
                self.next_mission()
            speeds = [float(v) for v in re.findall(r"speed\s+([0-9.]+)", open(self.mission[1]).read())]
            if speeds and speeds[-1] >= 0.7 and time.time() > after:
                return True
            time.sleep(0.1)
        return False

    def kill_once(self):
        info = self.run.inspect("planner")
        restarts = info["RestartCount"]
        killed_at = time.time()
        os.kill(info["State"]["Pid"], signal.SIGKILL)
        self.run.wait_restarted("planner", restarts, 30)
        row = {"kill": killed_at, "restart_s": time.time() - killed_at}
        time.sleep(max(0.0, killed_at + self.args.settle_s - time.time()))
        text = "\n".join(f"[{time.strftime('%H:%M:%S', time.localtime(t))}.{int(1000 * (t % 1)):03d}] {line}"
                         for t, line in self.run.log_lines("controller"))
        row.update(brakes_after(text, killed_at))
        return row


def brakes_after(text, killed_at):
    """Which brake the robot side logged first after the kill, and when it heard of each."""
    row = {}
    first = first_after(text, FIRST, killed_at)
    row["first"] = reason_kind(first[1].group(1)) if first else None
    row["first_s"] = first[0] - killed_at if first else None
    for kind, pattern in BRAKES.items():
        hit = first_after(text, pattern, killed_at)
        row[kind + "_s"] = hit[0] - killed_at if hit else None
    rest = first_after(text, REST, killed_at)
    row["rest_s"] = rest[0] - killed_at if rest else None
    # Writers still alive when the followed one's loss was heard: 1 means the restarted planner was matched first.
    loss = first_after(text, r"lost its liveliness \((\d+) alive", killed_at)
    row["alive_at_loss"] = int(loss[1].group(1)) if loss else None
    return row


def kill_loop(pair, rig, kills):
    rows = []
    rig.start()
    after = time.time()
    while len(rows) < kills:
        if not rig.wait_speed(after):
            print(f"{pair}: the robot never got up to speed", file=sys.stderr)
            break
        row = rig.kill_once()
        rows.append(row)
        print(f"{pair} kill {len(rows)}: first {row['first']} at {fmt(row['first_s'])} s; liveliness "
              f"{fmt(row['liveliness_s'])}, deadline {fmt(row['deadline_s'])}, stale {fmt(row['stale_s'])}, "
              f"rest {fmt(row['rest_s'])}, other writers alive {row['alive_at_loss']}", flush=True)
        after = time.time()
    return rows


def run_pair(args, pair, domain):
    planner_dds, robot_dds = pair.split(":")
    if args.containers:
        sys.path.insert(0, os.path.join(SOURCE, "tests", "deploy", "containers"))
        import compose_harness as h
        h.require_engine()
        env = {"DTRRT_DDS": planner_dds, "DTRRT_ONBOARD_DDS": robot_dds, "DTRRT_TIMEOUT_S": "120"}
        with h.ComposeRun(f"kb_{planner_dds[0]}{robot_dds[0]}", "split.yaml", domain, env) as run:
            return kill_loop(pair, ContainerRig(run, args), args.kills)
    with NodeSet(domain, dds=planner_dds, namespace="kb") as ns:
        return kill_loop(pair, Rig(ns, args, planner_dds, robot_dds), args.kills)


def fmt(v):
    return "-" if v is None else f"{v:.2f}"


def summarize(pair, rows, bound):
    firsts = {}
    for r in rows:
        firsts[r["first"]] = firsts.get(r["first"], 0) + 1
    out = {"pair": pair, "kills": len(rows), "first": firsts}
    for key in ("first_s", "liveliness_s", "deadline_s", "rest_s"):
        vals = [r[key] for r in rows if r[key] is not None]
        out[key] = {"n": len(vals), "p50": statistics.median(vals) if vals else None,
                    "max": max(vals) if vals else None}
    out["rest_over_bound"] = sum(1 for r in rows if r["rest_s"] is None or r["rest_s"] > bound)
    return out


def main():
    shared = os.environ.get("DTRRT_SHARED_DIR", os.path.join(SOURCE, "..", "shared"))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--kills", type=int, default=20)
    p.add_argument("--pairs", default=",".join(ALL_PAIRS))
    p.add_argument("--domain", type=int, default=116)
    p.add_argument("--settle-s", type=float, default=4.0, help="wait after each kill before reading the log")
    p.add_argument("--bin-dir", default=os.path.join(SOURCE, "build", "bin"))
    p.add_argument("--shared", default=shared)
    p.add_argument("--containers", action="store_true",
                   help="the compose split set in podman containers (planner offboard, robot onboard)")
    p.add_argument("--json")
    args = p.parse_args()
    harness.BIN_DIR = args.bin_dir
    os.environ.setdefault("DTRRT_BIN_DIR", args.bin_dir)
    os.environ.setdefault("DTRRT_SHARED_DIR", args.shared)
    bound = 1.0 + 1.0 / 0.6  # deadline + braking from v_max at a_max (the scenario robot)
    results = []
    for k, pair in enumerate(args.pairs.split(",")):
        if pair not in ALL_PAIRS:
            p.error(f"unknown pairing {pair}")
        rows = run_pair(args, pair, args.domain + k)
        results.append({"summary": summarize(pair, rows, bound), "rows": rows})
    print(f"\n| planner : robot | kills | first brake | first p50 / max s | liveliness p50 / max s | "
          f"deadline p50 / max s | at rest p50 / max s (bound {bound:.2f}) | over bound |")
    print("|---|---|---|---|---|---|---|---|")
    for r in results:
        s = r["summary"]
        cell = lambda k: f"{fmt(s[k]['p50'])} / {fmt(s[k]['max'])} ({s[k]['n']})"  # noqa: E731
        print(f"| {s['pair']} | {s['kills']} | {s['first']} | {cell('first_s')} | {cell('liveliness_s')} | "
              f"{cell('deadline_s')} | {cell('rest_s')} | {s['rest_over_bound']} |")
    if args.json:
        json.dump(results, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
