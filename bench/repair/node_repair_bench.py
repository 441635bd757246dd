#!/usr/bin/env python3
"""Node-set repair benchmark: from a map update arriving at the planner node to the repaired trajectory sent.

Runs the real processes (sim_node, controller_node, mapping, localization, planner_node, mission) on loopback DDS. While the
robot drives, the simulator drops an obstacle on its way (SIGUSR1, --drop-obstacle-distance ahead); mapping
sees it in the scans and publishes map_updates; the planner node repairs its trees at once (it wakes on the
update) and sends a new trajectory. Its summary gives p50/p95 of update arrival -> trajectory sent; this
script prints them per run and the median over runs, with the missions' outcomes.

  node_repair_bench.py [--runs N] [--drops K] [--dds fastdds|cyclonedds] [--domain D] SCENARIO.scenario.yaml...
"""
import argparse
import os
import signal
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "integration"))

import harness  # noqa: E402
from harness import NodeSet, last_json_line, read_scenario, write_world  # noqa: E402


def one_run(sc, robot_args, dds, domain, drops, distance, planner_args=()):
    with NodeSet(domain, dds=dds, namespace="repair") as ns:
        world = write_world(ns.log_dir, sc["map"])
        start = sc["start"]
        sim = ns.start("sim", "sim_node", ["--world", world, "--start-x", str(start["x"]), "--start-y",
                                           str(start["y"]), "--start-theta", str(start["theta"]),
                                           "--drop-obstacle-distance", str(distance)] + robot_args)
        ns.start("controller", "controller_node", robot_args)
        ns.start("mapping", "mapping", ["--map", sc["map"]])
        ns.start("localization", "localization", ["--noise-rate-hz", "20"])
        planner = ns.start("planner", "planner_node", robot_args + list(planner_args))
        for p in ns.procs.values():
            if not p.wait_for("ready", 30):
                sys.exit(f"{p.name} did not start:\n{p.output()}")
        mission = ns.start("mission", "mission", ["--goal-x", str(sc["goal"]["x"]), "--goal-y",
                                                  str(sc["goal"]["y"]), "--timeout-s", "150"] + robot_args)
        if not mission.wait_for(r"speed 0\.[5-9]|speed 1\.0", 60):
            sys.exit(f"the robot never got up to speed:\n{mission.output()}")
        for _ in range(drops):
            if mission.popen.poll() is not None:
                break
            os.kill(sim.popen.pid, signal.SIGUSR1)
            time.sleep(3.0)
        mission.popen.wait(timeout=200)
        planner.stop()
        sim.stop()
        return (last_json_line(planner.output(), "map_update_samples"), last_json_line(mission.output(), "arrived"),
                last_json_line(sim.output(), "jitter_p50_us"), planner.output())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenarios", nargs="+")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--drops", type=int, default=3)
    ap.add_argument("--distance", type=float, default=3.0, help="m ahead of the robot the obstacle drops")
    ap.add_argument("--dds", default="fastdds", choices=["fastdds", "cyclonedds"])
    ap.add_argument("--domain", type=int, default=118)
    ap.add_argument("--planner-arg", action="append", default=[], help="passed to planner_node (repeatable)")
    ap.add_argument("--show-waits", action="store_true", help="print the planner's lines on updates that waited")
    ap.add_argument("--bin-dir", default=os.path.join(HERE, "..", "..", "build", "bin"))
    args = ap.parse_args()
    harness.BIN_DIR = os.path.abspath(args.bin_dir)
    rows = []
    for path in args.scenarios:
        sc = read_scenario(path)
        robot = os.path.join(os.path.dirname(os.path.abspath(path)), "robot.yaml")
        robot_args = ["--robot", robot] if os.path.exists(robot) else []
        for run in range(args.runs):
            p, m, s, out = one_run(sc, robot_args, args.dds, args.domain, args.drops, args.distance,
                                   args.planner_arg)
            if args.show_waits:
                print("\n".join(line for line in out.splitlines() if "waited" in line))
            if not p:
                sys.exit("the planner printed no summary")
            rows.append(p)
            print(f"{os.path.basename(path)} run {run}: map update -> trajectory p50 "
                  f"{p['map_update_to_trajectory_p50_ms']:.1f} ms, p95 {p['map_update_to_trajectory_p95_ms']:.1f} ms "
                  f"({p['map_update_samples']} updates); planner CPU {p['cpu_percent']:.0f} %; mission "
                  f"{(m or {}).get('outcome', '?')}, collisions {(s or {}).get('collisions', '?')}", flush=True)
    rows = [r for r in rows if r["map_update_samples"] > 0]
    if rows:
        med = statistics.median
        print(f"\nmedian of {len(rows)} runs: map update -> repaired trajectory sent p50 "
              f"{med(r['map_update_to_trajectory_p50_ms'] for r in rows):.1f} ms, "
              f"p95 {med(r['map_update_to_trajectory_p95_ms'] for r in rows):.1f} ms (one cycle: 100 ms)")


if __name__ == "__main__":
    main()
