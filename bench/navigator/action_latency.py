#!/usr/bin/env python3
"""The navigator's action latencies, as a ROS 2 client sees them: the real node set on loopback (the open
scenario, the imperfect base), and a fresh action client per goal (as a mission script starts).

Prints p50 / p99 of: send_goal to its acceptance (the reply, which waits for the server's reply writer to
match the new client's reader), and cancel to the CANCELED result (which the navigator gives once the robot has
been at rest for rest_hold_s, 0.5 s), each goal cancelled 4 s in, at full speed, then a goal back to the start. Not a test: the figures depend
on the machine.

  python3 bench/navigator/action_latency.py [--goals 10] [--bin-dir build/bin]
"""
import argparse
import os
import re
import statistics
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration"))
import harness  # noqa: E402
from harness import NodeSet, read_scenario, write_world  # noqa: E402


def pct(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(q * (len(values) - 1))))]


def main():
    shared = os.environ.get("DTRRT_SHARED_DIR", os.path.join(SOURCE, "..", "shared"))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--goals", type=int, default=10)
    p.add_argument("--domain", type=int, default=205)
    p.add_argument("--bin-dir", default=os.path.join(SOURCE, "build", "bin"))
    p.add_argument("--shared", default=shared)
    args = p.parse_args()
    harness.BIN_DIR = args.bin_dir
    sc = read_scenario(os.path.join(args.shared, "scenarios", "open.scenario.yaml"))
    robot = os.path.join(args.shared, "scenarios", "robot.yaml")
    accept_ms, cancel_ms = [], []
    with NodeSet(args.domain, namespace="nb") as ns:
        world = write_world(ns.log_dir, sc["map"])
        s = sc["start"]
        ns.start("sim", "sim_node", ["--world", world, "--robot", robot, "--start-x", str(s["x"]), "--start-y",
                                     str(s["y"])])
        ns.start("controller", "controller_node", ["--robot", robot])
        ns.start("mapping", "mapping", ["--map", sc["map"]])
        ns.start("localization", "localization", ["--noise-sigma-xy", "0.01", "--noise-rate-hz", "20"])
        ns.start("planner", "planner_node", ["--robot", robot])
        ns.start("navigator", "navigator", [])
        for proc in ns.procs.values():
            if not proc.wait_for("ready", 30):
                sys.exit(f"{proc.name} did not start:\n{proc.output()[-2000:]}")
        # Each trial: a goal across the room cancelled 4 s in (at full speed), then a goal back to the start.
        def run(name, args):
            c = ns.start(name, "action_client", args + ["--timeout-s", "90"])
            c.popen.wait(timeout=120)
            out = c.output()
            a = re.search(r"^ACCEPTED (\d+)", out, re.M)
            r = re.search(r"^RESULT (-?\d+)", out, re.M)
            if not (a and r):
                sys.exit(f"{name}: no result:\n{out[-2000:]}")
            accept_ms.append(int(a.group(1)))
            return out, int(r.group(1))
        for k in range(args.goals):
            out, status = run(f"cancel{k}", ["to", str(sc["goal"]["x"]), str(s["y"]), "--cancel-after", "4"])
            cs = re.search(r"^CANCELING (\d+)", out, re.M)
            e = re.search(r"^ENDED (\d+)", out, re.M)
            if status != 5 or not (cs and e):
                sys.exit(f"trial {k} did not end CANCELED:\n{out[-2000:]}")
            cancel_ms.append(int(e.group(1)) - int(cs.group(1)))
            out, status = run(f"back{k}", ["to", str(s["x"]), str(s["y"])])
            if status != 4:
                sys.exit(f"trial {k}: the goal back did not succeed:\n{out[-2000:]}")
    print("| latency | p50 ms | p99 ms | n |")
    print("|---|---|---|---|")
    print(f"| send_goal to accepted (a new client) | {statistics.median(accept_ms):.0f} | {pct(accept_ms, 0.99)} | "
          f"{len(accept_ms)} |")
    print(f"| cancel to CANCELED (at rest, held 0.5 s) | {statistics.median(cancel_ms):.0f} | {pct(cancel_ms, 0.99)} | "
          f"{len(cancel_ms)} |")


if __name__ == "__main__":
    main()
