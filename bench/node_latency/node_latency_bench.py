#!/usr/bin/env python3
"""Node-set benchmark: latency from a pose update to the next trajectory, and the simulator's control-loop jitter.

Runs the real processes (sim_node, controller_node, mapping, localization, planner_node, mission) on loopback DDS for one mission
per run on a scenario, then prints p50/p99 of both figures as the nodes report them on exit (the planner measures
from a pose's arrival to the next trajectory it sends; the simulator measures how late each 100 Hz tick wakes).

  node_latency_bench.py [--runs N] [--dds fastdds|cyclonedds] [--domain D] SCENARIO.scenario.yaml
"""
import argparse
import json
import os
import re
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "integration"))

import harness  # noqa: E402
from harness import NodeSet, read_scenario, write_world  # noqa: E402


def summary(text, tag):
    for line in reversed(text.splitlines()):
        if tag in line and "{" in line:
            return json.loads(line[line.index("{"):])
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--dds", default="fastdds", choices=["fastdds", "cyclonedds"])
    ap.add_argument("--domain", type=int, default=120)
    ap.add_argument("--bin-dir", default=os.path.join(HERE, "..", "..", "build", "bin"))
    args = ap.parse_args()
    harness.BIN_DIR = os.path.abspath(args.bin_dir)
    sc = read_scenario(args.scenario)
    robot = os.path.join(os.path.dirname(os.path.abspath(args.scenario)), "robot.yaml")
    robot_args = ["--robot", robot] if os.path.exists(robot) else []
    rows = []
    for run in range(args.runs):
        with NodeSet(args.domain + run, dds=args.dds, namespace="bench") as ns:
            world = write_world(ns.log_dir, sc["map"])
            start = sc["start"]
            sim = ns.start("sim", "sim_node", ["--world", world, "--start-x", str(start["x"]), "--start-y",
                                               str(start["y"]), "--start-theta", str(start["theta"])] + robot_args)
            ns.start("controller", "controller_node", robot_args)
            ns.start("mapping", "mapping", ["--map", sc["map"]])
            ns.start("localization", "localization", ["--noise-rate-hz", "20"])
            planner = ns.start("planner", "planner_node", robot_args)
            for p in ns.procs.values():
                if not p.wait_for("ready", 30):
                    sys.exit(f"{p.name} did not start")
            mission = ns.start("mission", "mission", ["--goal-x", str(sc["goal"]["x"]), "--goal-y",
                                                      str(sc["goal"]["y"]), "--timeout-s", "120"] + robot_args)
            mission.popen.wait(timeout=180)
            planner.stop()
            sim.stop()
            p = summary(planner.output(), "planner summary")
            s = summary(sim.output(), "sim summary")
            if not p or not s:
                sys.exit("a node printed no summary")
            rows.append((p, s))
            print(f"run {run}: pose->trajectory p50 {p['pose_to_trajectory_p50_ms']:.1f} ms, "
                  f"p99 {p['pose_to_trajectory_p99_ms']:.1f} ms ({p['samples']} samples); "
                  f"sim jitter p50 {s['jitter_p50_us']:.0f} us, p99 {s['jitter_p99_us']:.0f} us", flush=True)
    med = statistics.median
    print()
    print(f"{'figure':<34}{'p50 (median of runs)':>22}{'p99 (median of runs)':>22}")
    print(f"{'pose update -> next trajectory':<34}{med(r[0]['pose_to_trajectory_p50_ms'] for r in rows):>19.1f} ms"
          f"{med(r[0]['pose_to_trajectory_p99_ms'] for r in rows):>19.1f} ms")
    print(f"{'sim 100 Hz loop wake-up jitter':<34}{med(r[1]['jitter_p50_us'] for r in rows):>19.0f} us"
          f"{med(r[1]['jitter_p99_us'] for r in rows):>19.0f} us")
    print("(the planner cycles at 10 Hz, so a pose waits up to one cycle: the floor of the latency is the cadence)")


if __name__ == "__main__":
    main()
