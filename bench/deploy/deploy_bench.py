"""Figures of the offboard/onboard split (a benchmark, not a test): on loopback, across a veth pair between
two network namespaces, and (with --containers) across compose containers.

  pose -> trajectory: the planner's time from a pose arriving to the trajectory sent (p50/p99), and the
                      trajectory's time from sent to received by the robot (p50/p99);
  link cut:           time from the cut to the robot at rest, against the deadline plus its braking time;
  link back:          time from the link's return to the robot tracking a new trajectory.

Run as root: python3 bench/deploy/deploy_bench.py [--cuts N] [--dds fastdds|cyclonedds] [--containers]
Needs DTRRT_BIN_DIR (default build/bin) and DTRRT_SHARED_DIR (default ../shared).
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
os.environ.setdefault("DTRRT_BIN_DIR", os.path.join(ROOT, "build", "bin"))
os.environ.setdefault("DTRRT_SHARED_DIR", os.path.normpath(os.path.join(ROOT, "..", "shared")))
sys.path.insert(0, os.path.join(ROOT, "tests", "deploy", "netns"))
import cases  # noqa: E402
from netns import Link, SplitSet, harness  # noqa: E402


def p(values, q):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q / 100.0 * (len(v) - 1))))]


def planner_latency(planner):
    s = harness.last_json_line(planner.output(), "pose_to_trajectory_p50_ms")
    return s or {}


def run_loopback(dds):
    sc = cases.scenario()
    with harness.NodeSet(118, dds=dds) as ns:
        world = harness.write_world(ns.log_dir, sc["map"])
        sim = ns.start("sim", "sim_node", ["--world", world, "--robot", cases.ROBOT, "--start-x",
                                           str(sc["start"]["x"]), "--start-y", str(sc["start"]["y"]),
                                           "--summary-file", os.path.join(ns.log_dir, "sim.json")])
        ns.start("controller", "controller_node", ["--robot", cases.ROBOT])
        ns.start("localization", "localization", ["--noise-rate-hz", "20"])
        ns.start("mapping", "mapping", ["--map", sc["map"]])
        planner = ns.start("planner", "planner_node", ["--robot", cases.ROBOT])
        for proc in ns.procs.values():
            assert proc.wait_for("ready", 30), proc.name
        mission = ns.start("mission", "mission", ["--goal-x", str(sc["goal"]["x"]), "--goal-y",
                                                  str(sc["goal"]["y"]), "--robot", cases.ROBOT])
        mission.popen.wait(timeout=200)
        planner.stop()
        sim.stop()
        return {"planner": planner_latency(planner), "sim": json.load(open(os.path.join(ns.log_dir, "sim.json")))}


def run_veth(dds, cuts):
    sc = cases.scenario()
    rest, back, bounds = [], [], []
    with Link("bench", 19) as link, SplitSet(link, 119, dds=dds) as ns:
        world = harness.write_world(ns.log_dir, sc["map"])
        sim = cases.start_onboard(ns, world, sc["start"])
        planner, mission = cases.start_offboard(ns, sc["map"], sc["goal"], timeout_s=300)
        for k in range(cuts):
            pattern = r"speed 0\.[7-9]|speed 1\.0"
            seen = len(re.findall(pattern, mission.output()))
            deadline = time.time() + 60
            while len(re.findall(pattern, mission.output())) <= seen and time.time() < deadline:
                time.sleep(0.05)
            cut_at = time.time()
            link.cut()
            time.sleep(3.0)
            link.restore()
            restored = time.time()
            measured = cases.rest_after_cut(sim.output(), cut_at)
            if measured:
                rest.append(measured[0])
                bounds.append(cases.DEADLINE_S + measured[1] / cases.A_MAX)
            deadline = time.time() + 20
            while time.time() < deadline:
                line = cases.first_line_after(sim.output(), r"mode: tracking", restored)
                if line:
                    back.append(cases.wall_time(line) - restored)
                    break
                time.sleep(0.05)
            if mission.popen.poll() is not None:
                break
        mission.popen.wait(timeout=300)
        planner.stop()
        sim.stop()
        return {"planner": planner_latency(planner), "sim": json.load(open(os.path.join(ns.log_dir, "sim.json"))),
                "rest_s": rest, "bound_s": bounds, "back_s": back}


def run_containers(dds, cuts):
    """The compose split set (deploy/compose/split.yaml); a cut drops everything the bridge forwards on the
    link network (nftables, bridge family), as a cable pulled between the two groups would."""
    import importlib.util
    containers = os.path.join(ROOT, "tests", "deploy", "containers")
    sys.path.insert(0, containers)
    import compose_harness as h  # noqa: E402
    # The netns cases module is `cases` already: load the container one under its own name.
    spec = importlib.util.spec_from_file_location("container_cases", os.path.join(containers, "cases.py"))
    ccases = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ccases)
    rest, back, bounds = [], [], []
    with h.ComposeRun("bench", "split.yaml", 128, {"DTRRT_DDS": dds, "DTRRT_TIMEOUT_S": "300"}) as run:
        run.env.update(ccases.open_scenario(run))
        run.build_image()
        subnet = run.create_network("link")
        table = h.nft_table_of(run.project) + "_cut"
        run.up()
        after = 0.0
        try:
            for _ in range(cuts):
                if not run.wait_log("mission", r"speed 0\.[7-9]|speed 1\.0", 60, after=after):
                    break
                cut_at = time.time()
                h.nft("add", "table", "bridge", table)
                h.nft("add", "chain", "bridge", table, "cut", "{ type filter hook forward priority 0; policy accept; }")
                h.nft("add", "rule", "bridge", table, "cut", "ip", "saddr", subnet, "drop")
                time.sleep(3.0)
                h.nft("delete", "table", "bridge", table)
                restored = time.time()
                lines = [(t, x) for t, x in run.log_lines("controller") if t >= cut_at]
                braking = next(((t, x) for t, x in lines if "mode: braking" in x), None)
                stopped = next(((t, x) for t, x in lines if "mode: stopped" in x), None)
                if braking and stopped:
                    v = float(re.search(r"v (-?[0-9.]+)", braking[1]).group(1))
                    rest.append(stopped[0] - cut_at)
                    bounds.append(cases.DEADLINE_S + v / cases.A_MAX)
                m = None
                deadline = time.time() + 20
                while time.time() < deadline and not m:
                    m = next((t for t, x in run.log_lines("controller") if t >= restored and "mode: tracking" in x),
                             None)
                    time.sleep(0.2)
                if m:
                    back.append(m - restored)
                after = time.time()
        finally:  # the link comes back whatever happened (the table is gone already after a normal cut)
            subprocess.run(["nft", "delete", "table", "bridge", table], capture_output=True)
        run.wait_exit("mission", 300)
        run.compose("stop", "-t", "10")
        sim = json.load(open(os.path.join(run.out_dir, "sim_summary.json")))
        planner = harness.last_json_line(run.logs("planner"), "pose_to_trajectory_p50_ms") or {}
    return {"planner": planner, "sim": sim, "rest_s": rest, "bound_s": bounds, "back_s": back}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cuts", type=int, default=3, help="link cuts in the veth run")
    ap.add_argument("--dds", default="fastdds", choices=["fastdds", "cyclonedds"])
    ap.add_argument("--containers", action="store_true", help="also run the compose split set (podman)")
    args = ap.parse_args()
    if os.geteuid() != 0:
        sys.exit("deploy_bench: the veth run makes network namespaces: run it as root")
    rows = []
    lo = run_loopback(args.dds)
    rows.append(("loopback", lo))
    veth = run_veth(args.dds, args.cuts)
    rows.append(("veth", veth))
    if args.containers:
        rows.append(("containers", run_containers(args.dds, args.cuts)))
    print(f"\n{'setting':10} {'plan p50':>9} {'plan p99':>9} {'send p50':>9} {'send p99':>9}   (ms; {args.dds})")
    for name, r in rows:
        pl, s = r["planner"], r["sim"]
        print(f"{name:10} {pl.get('pose_to_trajectory_p50_ms', float('nan')):9.2f} "
              f"{pl.get('pose_to_trajectory_p99_ms', float('nan')):9.2f} "
              f"{s.get('trajectory_latency_p50_ms', float('nan')):9.2f} {s.get('trajectory_latency_p99_ms', float('nan')):9.2f}")
    for name, r in rows:
        if r.get("rest_s"):
            print(f"{name}: link cut -> at rest: median {statistics.median(r['rest_s']):.2f} s, max "
                  f"{max(r['rest_s']):.2f} s over {len(r['rest_s'])} cuts; bound (deadline + v/a_max) median "
                  f"{statistics.median(r['bound_s']):.2f} s")
        if r.get("back_s"):
            print(f"{name}: link back -> tracking a new trajectory: median {statistics.median(r['back_s']):.2f} s, "
                  f"max {max(r['back_s']):.2f} s over {len(r['back_s'])}")
    print(json.dumps({name: {k: v for k, v in r.items() if k != 'sim'} | {"sim": r["sim"]} for name, r in rows}))


if __name__ == "__main__":
    main()
