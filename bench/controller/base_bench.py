#!/usr/bin/env python3
"""The ideal base against the imperfect one (delay, lag, drifting wheel odometry): the real node set on loopback
(sim_node, controller_node, mapping, localization, planner_node, mission), a few missions per scenario and base.

Prints per scenario and base: arrived, travel time over the lower bound (median), the controller's tracking error
(cross-track and along-track, p50 and p95 of its per-run figures' medians), the latency the onboard hop adds
(odometry arrival to the next cmd_vel, p50 / p99) and the cmd_vel period (p50 / p99). Not a test: the figures
depend on the machine.

  python3 bench/controller/base_bench.py [--runs 3] [--scenarios open,obstacles,narrow] [--dds fastdds]
"""
import argparse
import json
import os
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration"))
import harness  # noqa: E402
from harness import NodeSet, last_json_line, read_scenario, write_world  # noqa: E402


def one_run(args, scenario, ideal, domain):
    sc = read_scenario(os.path.join(args.shared, "scenarios", f"{scenario}.scenario.yaml"))
    robot = os.path.join(args.shared, "scenarios", "robot.yaml")
    with NodeSet(domain, dds=args.dds, namespace="bb") as ns:
        world = write_world(ns.log_dir, sc["map"])
        s = sc["start"]
        ns.start("sim", "sim_node", ["--world", world, "--robot", robot, "--start-x", str(s["x"]), "--start-y",
                                     str(s["y"]), "--start-theta", str(s.get("theta", 0.0)), "--ideal-base",
                                     "true" if ideal else "false"])
        controller = ns.start("controller", "controller_node",
                              ["--robot", robot, "--summary-file", os.path.join(ns.log_dir, "controller.json")])
        ns.start("mapping", "mapping", ["--map", sc["map"]])
        # The demo's localization: 1 cm and 0.005 rad of noise at 20 Hz. (At its defaults, 2 cm and 0.01 rad,
        # the planner's trajectories, which keep no margin for the localization's error, touch the narrow
        # scenario's doorway now and then.)
        ns.start("localization", "localization", ["--noise-sigma-xy", "0.01", "--noise-sigma-theta", "0.005",
                                                  "--noise-rate-hz", "20"])
        ns.start("planner", "planner_node", ["--robot", robot])
        for p in ns.procs.values():
            if not p.wait_for("ready", 30):
                sys.exit(f"{p.name} did not start:\n{p.output()[-2000:]}")
        mission = ns.start("mission", "mission", ["--goal-x", str(sc["goal"]["x"]), "--goal-y", str(sc["goal"]["y"]),
                                                  "--robot", robot, "--timeout-s", "150"])
        mission.popen.wait(timeout=200)
        controller.stop()
        m = last_json_line(mission.output(), "arrived") or {}
        c = json.load(open(os.path.join(ns.log_dir, "controller.json")))
        return m, c


def med(values):
    values = [v for v in values if v is not None and v >= 0]
    return statistics.median(values) if values else float("nan")


def main():
    shared = os.environ.get("DTRRT_SHARED_DIR", os.path.join(SOURCE, "..", "shared"))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--scenarios", default="open,obstacles,narrow")
    p.add_argument("--dds", choices=("fastdds", "cyclonedds"), default="fastdds")
    p.add_argument("--domain", type=int, default=180)
    p.add_argument("--bin-dir", default=os.path.join(SOURCE, "build", "bin"))
    p.add_argument("--shared", default=shared)
    args = p.parse_args()
    harness.BIN_DIR = args.bin_dir
    print("| scenario | base | arrived | travel / bound p50 | cross-track p50 / p95 m | along-track p50 / p95 m | "
          "odom -> cmd_vel p50 / p99 ms | cmd_vel period p50 / p99 ms |")
    print("|---|---|---|---|---|---|---|---|")
    domain = args.domain
    for scenario in args.scenarios.split(","):
        for ideal in (True, False):
            rows = []
            for _ in range(args.runs):
                rows.append(one_run(args, scenario, ideal, domain))
                domain += 1
            ms, cs = [r[0] for r in rows], [r[1] for r in rows]
            arrived = sum(1 for m in ms if m.get("arrived"))
            print(f"| {scenario} | {'ideal' if ideal else 'imperfect'} | {arrived}/{len(rows)} | "
                  f"{med([m.get('ratio') for m in ms]):.2f} | "
                  f"{med([c['cross_track_p50_m'] for c in cs]):.3f} / {med([c['cross_track_p95_m'] for c in cs]):.3f} | "
                  f"{med([c['along_track_p50_m'] for c in cs]):.3f} / {med([c['along_track_p95_m'] for c in cs]):.3f} | "
                  f"{med([c['odom_to_cmd_p50_ms'] for c in cs]):.1f} / {med([c['odom_to_cmd_p99_ms'] for c in cs]):.1f} | "
                  f"{med([c['cmd_period_p50_ms'] for c in cs]):.2f} / {med([c['cmd_period_p99_ms'] for c in cs]):.2f} |",
                  flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
