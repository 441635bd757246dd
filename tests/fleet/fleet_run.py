"""Runs deploy/fleet.yaml with N robots through dtrrt_launch and reads what every robot's nodes report.

Used by the fleet test (tests/fleet/fleet_test.py) and the fleet benchmark (bench/fleet/fleet_bench.py).
"""
import json
import os
import re
import signal
import subprocess
import tempfile
import time

BIN_DIR = os.environ.get("DTRRT_BIN_DIR", "")
SOURCE_DIR = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
FLEET = os.path.join(SOURCE_DIR, "deploy", "fleet.yaml")
STAMP = re.compile(r"^\[(\S+)\s*\] \[(\d\d):(\d\d):(\d\d\.\d+)\]")


def seconds(line):
    m = STAMP.match(line)
    return None if not m else int(m.group(2)) * 3600 + int(m.group(3)) * 60 + float(m.group(4))


def run_fleet(robots, domain, dds="fastdds", timeout_s=240, extra_sets=()):
    """Launches the fleet and waits for it; always stops every process it started. Returns a dict."""
    out_dir = tempfile.mkdtemp(prefix=f"dtrrt-fleet-{robots}-")
    argv = [os.path.join(BIN_DIR, "dtrrt_launch"), FLEET, "--robots", str(robots), "--domain", str(domain),
            "--dds", dds, "--set", f"out_dir={out_dir}"] + [a for s in extra_sets for a in ("--set", s)]
    log_path = os.path.join(out_dir, "launch.log")
    started = time.monotonic()
    with open(log_path, "w") as log:
        # Its own process group: on a timeout the launcher and every node it started are killed.
        proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            code = proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
            code = None
    wall = time.monotonic() - started
    text = open(log_path).read()
    result = {"exit_code": code, "wall_s": wall, "log": text, "log_path": log_path, "robots": []}
    for k in range(1, robots + 1):
        name = f"robot{k}"
        r = {"name": name}
        for key, file in (("mission", "summary.json"), ("sim", "sim_summary.json"),
                          ("controller", "controller_summary.json")):
            path = os.path.join(out_dir, name, file)
            r[key] = json.load(open(path)) if os.path.exists(path) else None
        lines = [l for l in text.splitlines()]
        planner = [l for l in lines if l.startswith(f"[planner_{k} ")]
        summary = [l for l in planner if "planner summary {" in l]
        r["planner"] = json.loads(summary[-1][summary[-1].index("{"):]) if summary else None
        r["goal_requests"] = [l for l in planner if "goal request" in l]
        r["map_updates"] = r["planner"]["map_updates"] if r["planner"] else 0
        mission = [l for l in lines if l.startswith(f"[mission_{k} ")]
        ready = [seconds(l) for l in mission if "mission ready" in l]
        sent = [seconds(l) for l in mission if "goal sent" in l]
        r["discovery_s"] = sent[0] - ready[0] if ready and sent else None
        result["robots"].append(r)
    return result
