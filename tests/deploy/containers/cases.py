"""The compose node sets in real containers (podman-compose), each case its own project, domain and image.

Run one case: python3 cases.py CASE_NAME. ctest runs each case as its own test (label `deploy`). Without podman or
podman-compose a case exits 77 (skipped), or fails when DTRRT_REQUIRE_CONTAINERS=1.
"""
import json
import os
import re
import signal
import sys
import time

import compose_harness as h

sys.path.insert(0, os.path.join(h.SOURCE_DIR, "tests/integration"))
sys.path.insert(0, os.path.join(h.SOURCE_DIR, "tests/deploy"))
import host  # noqa: E402
from harness import last_json_line, read_scenario  # noqa: E402  (the integration tests' stdlib helpers)

SCENARIOS = os.path.join(os.environ.get("DTRRT_SHARED_DIR") or os.path.join(h.SOURCE_DIR, "../shared"),
                         "scenarios")
LONG_RUNNING = ("sim", "controller", "localization", "mapping", "planner")
DEADLINE_S, BRAKING_S = 1.0, 1.0 / 0.6  # the trajectory's deadline; v_max / a_max of the scenario robot


def open_scenario(run):
    """The open room (the shortest scenario), as the image holds it; the world file goes to the bound /out."""
    sc = read_scenario(os.path.join(SCENARIOS, "open.scenario.yaml"))
    with open(os.path.join(run.out_dir, "world.yaml"), "w") as f:
        f.write("map: /dtrrt/scenarios/open.map.yaml\n")
    return {"DTRRT_WORLD": "/out/world.yaml", "DTRRT_MAP": "/dtrrt/scenarios/open.map.yaml",
            "DTRRT_ROBOT": "/dtrrt/scenarios/robot.yaml",
            "DTRRT_START_X": str(sc["start"]["x"]), "DTRRT_START_Y": str(sc["start"]["y"]),
            "DTRRT_START_THETA": str(sc["start"].get("theta", 0.0)),
            "DTRRT_GOAL_X": str(sc["goal"]["x"]), "DTRRT_GOAL_Y": str(sc["goal"]["y"])}


def check_mission(run, timeout_s):
    code = run.wait_exit("mission", timeout_s)
    path = os.path.join(run.out_dir, "summary.json")
    s = json.load(open(path)) if os.path.exists(path) else last_json_line(run.logs("mission"), "arrived")
    assert s is not None, "mission wrote no summary"
    print("summary:", json.dumps(s))
    assert code == 0, f"mission exit code {code}: {s.get('outcome')}"
    assert s["arrived"] is True, "not arrived"
    assert s["collisions"] == 0, f"{s['collisions']} collisions"
    return s


def case_demo():
    """The demo node set, one container per process, reaches the goal as scripts/demo.sh does."""
    with h.ComposeRun("demo", "demo.yaml", 120) as run:
        run.build_image()
        run.up()
        check_mission(run, 240)
        assert os.path.getsize(os.path.join(run.out_dir, "demo.svg")) > 0


def split_case(case, vendor, domain, multicast):
    """Offboard/onboard across the link network; the host's external interface carries none of it."""
    with h.ComposeRun(case, "split.yaml", domain, {"DTRRT_DDS": vendor}) as run:
        run.env.update(open_scenario(run))
        run.build_image()
        if not multicast:
            run.block_multicast(run.create_network("link"))
        ext = host.external_interface()
        # The host's own background on that interface, over a quiet window, to tell it from ours.
        base_before, base_t0 = host.packets(ext), time.monotonic()
        time.sleep(5.0)
        base_after, t0 = host.packets(ext), time.monotonic()
        base_rate = (base_after[1] - base_before[1]) / (t0 - base_t0)
        watch = host.ExternalWatch(ext)
        with watch:
            run.up()
            check_mission(run, 200)
        link_rx = link_tx = 0
        for service in LONG_RUNNING:
            rx, tx = run.eth0_packets(service)
            link_rx, link_tx = link_rx + rx, link_tx + tx
        after, duration = host.packets(ext), time.monotonic() - t0
        ext_rx, ext_tx = after[0] - base_after[0], after[1] - base_after[1]
        allowed = 10 + base_rate * duration
        print(f"{vendor}, multicast {'on' if multicast else 'dropped'}: link eth0 of {', '.join(LONG_RUNNING)}: "
              f"tx {link_tx} rx {link_rx} packets; host {ext}: tx +{ext_tx} rx +{ext_rx} in {duration:.0f} s "
              f"(background {base_rate:.2f} tx/s, allowed tx +{allowed:.0f})")
        print(watch.report())
        assert link_tx > 1000, f"only {link_tx} packets on the link: did DDS use it?"
        assert watch.ours == 0, f"this stack's packets crossed {ext}: {watch.report()}"
        # More than the background allows only when the watch saw every packet sent and none was ours: another
        # program's traffic (a second suite's npm ci), not a leak.
        assert ext_tx <= allowed or watch.sent >= ext_tx, (
            f"{ext} sent {ext_tx} packets during the run, more than {allowed:.0f}, and the watch saw only "
            f"{watch.sent}")
        if not multicast:
            dropped = run.multicast_dropped()
            print(f"multicast packets dropped on the link: {dropped}")
            assert dropped > 0, "no multicast was tried: the drop rule saw nothing"


def stops_after(run, t):
    """(time, reason) of every `mode: stopped` the controller logged after wall time t."""
    return modes_after(run, "stopped", t)


# At rest: stopped, or a new trajectory taken up from (nearly) rest before the stop was logged (a planner
# plans from rest below 0.02 m/s, and the robot then tracks again without passing v = 0 exactly).
AT_REST = r"stopped \(([^)]*)\)|tracking \(([^)]*)\) at \([^)]*\), v 0\.0[0-4]"


def modes_after(run, mode, t):
    pattern = AT_REST if mode == "rest" else rf"{mode} \(([^)]*)\)"
    return [(lt, next(g for g in m.groups() if g is not None)) for lt, text in run.log_lines("controller")
            if lt >= t
            for m in [re.search(rf"mode: (?:{pattern})", text)] if m]


# The onboard brakes for a lost planner (bench/faults/kill_brake_bench.py measures which fires first).
PLANNER_LOST = ("planner liveliness lost", "trajectory deadline missed", "trajectory is stale")


def check_braked_for_lost_planner(run, killed_at):
    """At rest within the deadline plus the braking time, braking for one of the lost-planner brakes."""
    deadline = time.monotonic() + DEADLINE_S + BRAKING_S + 10
    while time.monotonic() < deadline and not modes_after(run, "rest", killed_at):
        time.sleep(0.5)
    braking, stops = modes_after(run, "braking", killed_at), modes_after(run, "rest", killed_at)
    assert braking, "the robot did not brake after the planner was killed"
    assert stops, "the robot did not come to rest after the planner was killed"
    (brake_t, why), rest = braking[0], stops[0][0] - killed_at
    print(f"braking {brake_t - killed_at:.2f} s after the kill ({why}); at rest {rest:.2f} s after it "
          f"(bound: deadline {DEADLINE_S} s + braking {BRAKING_S:.2f} s)")
    assert why in PLANNER_LOST, f"the robot braked for '{why}', not for the lost planner"
    # 0.5 s of slack: the log's timestamps are the engine's, taken when it reads the container's output.
    assert rest <= DEADLINE_S + BRAKING_S + 0.5, f"at rest only {rest:.2f} s after the kill"


def kill_case(service, domain):
    """kill -9 of one service's process mid-trajectory: restarted by its restart policy, the robot safe."""
    with h.ComposeRun(f"kill_{service}", "split.yaml", domain, {"DTRRT_TIMEOUT_S": "120"}) as run:
        run.env.update(open_scenario(run))
        run.build_image()
        run.up()
        assert run.wait_log("mission", r"speed 0\.[5-9]|speed 1\.0", 90), "the robot never got up to speed"
        restarts = run.crash(service)
        killed_at = run.killed_at
        run.wait_restarted(service, restarts, 30)
        print(f"{service} killed and restarted {time.time() - killed_at:.1f} s later")
        if service == "planner":
            check_braked_for_lost_planner(run, killed_at)
        if service in ("planner", "mapping"):
            assert run.wait_log("planner", r"map: \d+x\d+ cells", 30, after=killed_at), \
                "the map did not arrive again after the restart"
        if service == "localization":
            # The restarted container may wait for the engine's DNS to name its peers again: podman's DNS
            # answered "temporary failure" for up to 30 s after a restart here, and the node waits
            # (peer_resolve_wait_s) or exits and is restarted. Then it publishes; its counter line comes every
            # 10 s.
            assert run.wait_log("localization", r"ready: live", 60, after=killed_at), \
                "the restarted localization did not start again"
            assert run.wait_log("localization", r"poses published [1-9]", 15, after=killed_at), \
                "the restarted localization published no pose"
        check_mission(run, 150)
        stops = stops_after(run, killed_at)
        print("stops after the kill:", [(round(t - killed_at, 2), why) for t, why in stops])
        assert all(why.strip() for _, why in stops), "a stop without its reason"
        assert "COLLISION" not in run.logs("sim")
        # The controller commands the base throughout, zeros while braking: the base never has to time out.
        assert "cmd_vel timed out" not in run.logs("sim"), "the base timed out: the controller stopped sending cmd_vel"


CASES = {
    "demo": case_demo,
    "split_fastdds": lambda: split_case("split_fastdds", "fastdds", 121, multicast=True),
    "split_cyclonedds": lambda: split_case("split_cyclonedds", "cyclonedds", 122, multicast=True),
    "split_fastdds_unicast": lambda: split_case("split_fastdds_unicast", "fastdds", 123, multicast=False),
    "split_cyclonedds_unicast": lambda: split_case("split_cyclonedds_unicast", "cyclonedds", 124, multicast=False),
    "kill_planner": lambda: kill_case("planner", 125),
    "kill_mapping": lambda: kill_case("mapping", 126),
    "kill_localization": lambda: kill_case("localization", 127),
}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in CASES:
        sys.exit(f"usage: cases.py {'|'.join(CASES)}")
    h.require_engine()
    signal.alarm(280)  # below ctest's timeout, so that the cleanup still runs
    signal.signal(signal.SIGALRM, lambda *_: sys.exit("the case ran out of time"))
    started = time.monotonic()
    CASES[sys.argv[1]]()
    print(f"{sys.argv[1]} passed in {time.monotonic() - started:.0f} s")
