#!/usr/bin/env python3
"""Soak: one live node set, missions back to back to goals drawn at random, for a given time.

Prints every node's RSS growth, and the counts that must stay at zero: deadline misses, collisions, refused
trajectories, failed goals, protective stops and processes that died. Exit 0 when every count is zero, 1 when
one is not, 2 on bad arguments. Not a test: its figures depend on the machine and the time given.

  python3 bench/soak/soak.py --minutes 30 [--scenario FILE.scenario.yaml] [--dds fastdds|cyclonedds]
"""
import argparse
import collections
import json
import os
import random
import re
import socket
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration"))
import harness  # noqa: E402  (the integration tests' process handling: process groups, logs, stop on exit)
from harness import NodeSet, last_json_line, read_scenario, write_world  # noqa: E402

NODES = ("sim", "controller", "mapping", "localization", "planner", "bridge")


def parse_args():
    shared = os.environ.get("DTRRT_SHARED_DIR", os.path.join(SOURCE, "..", "shared"))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--minutes", type=float, default=30.0, help="how long to run missions (default 30)")
    p.add_argument("--scenario", default=os.path.join(shared, "scenarios", "obstacles.scenario.yaml"))
    p.add_argument("--robot", default=os.path.join(shared, "scenarios", "robot.yaml"))
    p.add_argument("--dds", choices=("fastdds", "cyclonedds"), default="fastdds")
    p.add_argument("--domain", type=int, default=115, help="DDS domain (default 115, apart from tests and demo)")
    p.add_argument("--seed", type=int, default=1, help="seed of the goal draw")
    p.add_argument("--min-distance", type=float, default=3.0, help="least distance of a goal from the robot (m)")
    p.add_argument("--mission-timeout", type=float, default=90.0, help="a goal not reached by then failed (s)")
    p.add_argument("--bin-dir", default=os.path.join(SOURCE, "build", "bin"))
    p.add_argument("--json", help="write the figures here as JSON too")
    a = p.parse_args()
    if not a.minutes > 0:
        p.error("--minutes must be > 0")
    for path, what in ((a.scenario, "--scenario"), (a.robot, "--robot"), (a.bin_dir, "--bin-dir")):
        if not os.path.exists(path):
            p.error(f"{what}: {path} does not exist")
    return a


def read_map(map_yaml):
    """Free cells of a map_server map (PGM only): (width, height, resolution, origin, free[row-major, y up])."""
    text = open(map_yaml).read()

    def key(name, default=None):
        m = re.search(rf"^{name}:\s*(.+)$", text, re.M)
        return m.group(1).strip() if m else default

    image = os.path.join(os.path.dirname(map_yaml), key("image"))
    resolution = float(key("resolution"))
    origin = [float(v) for v in key("origin").strip("[]").split(",")[:2]]
    negate = int(key("negate", "0"))
    free_thresh = float(key("free_thresh", "0.196"))
    data = open(image, "rb").read()
    if not data.startswith(b"P5"):
        raise SystemExit(f"soak: {image}: only binary PGM (P5) maps are read here")
    # Header: magic, width, height, maxval, each after whitespace, with # comments.
    fields, pos = [], 2
    while len(fields) < 3:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(int(data[pos:end]))
        pos = end
    width, height, maxval = fields
    pixels = data[pos + 1:pos + 1 + width * height]
    free = bytearray(width * height)
    for row in range(height):  # image rows go down, map rows go up
        for col in range(width):
            v = pixels[row * width + col] / maxval
            occ = v if negate else 1.0 - v
            free[(height - 1 - row) * width + col] = occ < free_thresh
    return width, height, resolution, origin, free


def reachable_cells(width, height, free, clearance_cells, start):
    """Cells at least clearance_cells from any non-free cell and connected to start (4-neighbour flood)."""
    dist = [0 if not f else -1 for f in free]
    frontier = collections.deque(i for i, f in enumerate(free) if not f)
    for i in range(width):  # the map's border counts as an obstacle
        for j in (i, (height - 1) * width + i):
            if dist[j] < 0:
                dist[j] = 1
                frontier.append(j)
    for r in range(height):
        for j in (r * width, r * width + width - 1):
            if dist[j] < 0:
                dist[j] = 1
                frontier.append(j)
    while frontier:
        i = frontier.popleft()
        x, y = i % width, i // width
        for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1), (x + 1, y + 1), (x - 1, y - 1),
                       (x + 1, y - 1), (x - 1, y + 1)):
            if 0 <= nx < width and 0 <= ny < height and dist[ny * width + nx] < 0:
                dist[ny * width + nx] = dist[i] + 1
                frontier.append(ny * width + nx)
    ok = [d >= clearance_cells for d in dist]
    seen = bytearray(width * height)
    if not ok[start]:
        raise SystemExit("soak: the scenario's start has too little clearance for the goal draw")
    seen[start] = 1
    frontier = collections.deque([start])
    while frontier:
        i = frontier.popleft()
        x, y = i % width, i // width
        for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
            j = ny * width + nx
            if 0 <= nx < width and 0 <= ny < height and ok[j] and not seen[j]:
                seen[j] = 1
                frontier.append(j)
    return [i for i in range(width * height) if seen[i]]


def rss_kib(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main():
    a = parse_args()
    harness.BIN_DIR = a.bin_dir
    sc = read_scenario(a.scenario)
    map_yaml = sc["map"]
    width, height, res, origin, free = read_map(map_yaml)
    robot_radius = float(re.search(r"radius:\s*([0-9.]+)", open(a.robot).read()).group(1))
    start = sc["start"]
    start_cell = int((start["y"] - origin[1]) / res) * width + int((start["x"] - origin[0]) / res)
    # Goals where the robot fits with room to turn: twice its radius from anything.
    cells = reachable_cells(width, height, free, int(2 * robot_radius / res) + 1, start_cell)
    rng = random.Random(a.seed)
    print(f"soak: {a.minutes:g} min on {os.path.basename(a.scenario)} ({a.dds}, domain {a.domain}), goals drawn "
          f"from {len(cells)} reachable cells, seed {a.seed}", flush=True)

    with NodeSet(a.domain, dds=a.dds, namespace="soak") as ns:
        world = write_world(ns.log_dir, map_yaml)
        procs = {
            "sim": ns.start("sim", "sim_node", ["--world", world, "--robot", a.robot, "--start-x", str(start["x"]),
                                                "--start-y", str(start["y"]),
                                                "--start-theta", str(start.get("theta", 0.0)),
                                                "--summary-file", os.path.join(ns.log_dir, "sim.json")]),
            "controller": ns.start("controller", "controller_node",
                                   ["--robot", a.robot, "--summary-file", os.path.join(ns.log_dir, "controller.json")]),
            "mapping": ns.start("mapping", "mapping", ["--map", map_yaml]),
            "localization": ns.start("localization", "localization", []),
            "planner": ns.start("planner", "planner_node", ["--robot", a.robot]),
            "bridge": ns.start("bridge", "bridge", ["--port", str(free_port())]),
        }
        for name, p in procs.items():
            if not p.wait_for("ready|listening", 30):
                raise SystemExit(f"soak: {name} did not become ready (log in {ns.log_dir})")
        rss_start = {n: rss_kib(p.popen.pid) for n, p in procs.items()}
        rss_warm = None
        x, y = start["x"], start["y"]
        missions, failed, travel_ratios, failures = 0, 0, [], []
        began = time.monotonic()
        while time.monotonic() - began < a.minutes * 60:
            dead = [n for n, p in procs.items() if not p.alive()]
            if dead:
                failures.append(f"process died: {', '.join(dead)}")
                break
            while True:
                c = rng.choice(cells)
                gx, gy = origin[0] + (c % width + 0.5) * res, origin[1] + (c // width + 0.5) * res
                if (gx - x) ** 2 + (gy - y) ** 2 >= a.min_distance ** 2:
                    break
            name = f"mission{missions + 1}"
            m = ns.start(name, "mission", ["--goal-x", f"{gx:.3f}", "--goal-y", f"{gy:.3f}", "--robot", a.robot,
                                           "--timeout-s", str(a.mission_timeout)])
            try:
                m.popen.wait(timeout=a.mission_timeout + 30)
            except Exception:
                m.stop()
            missions += 1
            s = last_json_line(m.output(), "arrived") or {}
            if s.get("arrived"):
                travel_ratios.append(s.get("ratio", float("nan")))
                x, y = gx, gy
            else:
                failed += 1
                # The robot is somewhere on the way; the next goal is drawn from the last one reached.
                failures.append(f"{name} to ({gx:.2f}, {gy:.2f}): {s.get('outcome', 'no summary')}")
            del ns.procs[name]  # its log stays in the log directory
            if rss_warm is None:
                rss_warm = {n: rss_kib(p.popen.pid) for n, p in procs.items()}
            elapsed = time.monotonic() - began
            print(f"soak: {elapsed / 60:5.1f} min, mission {missions}: "
                  f"{'reached' if s.get('arrived') else 'FAILED'} ({gx:.2f}, {gy:.2f})"
                  f"{'' if not s.get('arrived') else ', ratio %.2f' % s.get('ratio', float('nan'))}", flush=True)
        rss_end = {n: rss_kib(p.popen.pid) for n, p in procs.items()}
        alive_at_end = {n: p.alive() for n, p in procs.items()}
        logs = {n: procs[n].output() for n in procs}
        procs["sim"].stop()
        procs["controller"].stop()
        sim = json.load(open(os.path.join(ns.log_dir, "sim.json")))
        controller = json.load(open(os.path.join(ns.log_dir, "controller.json")))
        minutes = (time.monotonic() - began) / 60

    deadline_misses = sum(len(re.findall(r"deadline missed", logs[n])) for n in ("controller", "planner"))
    figures = {
        "minutes": round(minutes, 1),
        "missions": missions,
        "rss_kib": {n: {"start": rss_start[n], "after_first_mission": (rss_warm or {}).get(n), "end": rss_end[n]}
                    for n in procs},
        "deadline_misses": deadline_misses,
        "collisions": sim.get("collisions"),
        "refused_trajectories": controller.get("refused_trajectories"),
        "protective_stops": controller.get("protective_stops"),
        "failed_goals": failed,
        "processes_died": sum(1 for v in alive_at_end.values() if not v),
        "travel_ratio_median": sorted(travel_ratios)[len(travel_ratios) // 2] if travel_ratios else None,
        "sim_jitter_p99_us": sim.get("jitter_p99_us"),
        "failures": failures,
        "log_dir": ns.log_dir,
    }
    print(f"\nsoak: {missions} missions in {minutes:.1f} min ({a.dds}); logs in {ns.log_dir}")
    print(f"{'node':<13}{'RSS start':>12}{'after 1st':>12}{'end':>12}{'growth':>12}  (KiB; growth from the 1st)")
    for n in procs:
        r = figures["rss_kib"][n]
        base = r["after_first_mission"] or r["start"]
        growth = (r["end"] - base) if r["end"] is not None and base is not None else None
        print(f"{n:<13}{r['start'] or '-':>12}{r['after_first_mission'] or '-':>12}{r['end'] or '-':>12}"
              f"{growth if growth is not None else '-':>12}")
    zeros = ("deadline_misses", "collisions", "refused_trajectories", "protective_stops", "failed_goals",
             "processes_died")
    for k in zeros:
        print(f"{k:<22}{figures[k]}")
    print(f"{'travel/bound median':<22}{figures['travel_ratio_median']}")
    for f in failures:
        print("  " + f)
    if a.json:
        with open(a.json + ".tmp", "w") as f:
            json.dump(figures, f, indent=1)
        os.replace(a.json + ".tmp", a.json)
    return 0 if all(figures[k] == 0 for k in zeros) else 1


if __name__ == "__main__":
    sys.exit(main())
