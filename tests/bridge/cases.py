"""End-to-end cases of the bridge: the real nodes on their own DDS domain, the bridge, and a Node.js client
(tests/bridge/*.mjs) that talks to it as Foxglove, a browser or a misbehaving client would.

Run one case: python3 cases.py CASE_NAME (client_fastdds, client_cyclonedds, viewer, bad_input, slow_clients),
with DTRRT_BIN_DIR and DTRRT_SHARED_DIR set as for tests/integration. Needs node (20+) and, for `viewer`,
Debian's chromium at /usr/bin/chromium; runs `npm ci` here first when node_modules is missing.
"""
import importlib.util
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
INTEGRATION = os.path.join(HERE, "..", "integration")
sys.path.insert(0, INTEGRATION)

import harness  # noqa: E402
from harness import NodeSet, last_json_line, read_scenario, write_world  # noqa: E402

# The node-set helpers of the integration cases (loaded by path: this file is also called cases.py).
_spec = importlib.util.spec_from_file_location("integration_cases", os.path.join(INTEGRATION, "cases.py"))
it = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(it)

SCENARIOS = os.path.join(harness.SHARED_DIR, "scenarios")
OPEN = os.path.join(SCENARIOS, "open.scenario.yaml")
NAMESPACE = "br"
CHROMIUM = os.environ.get("DTRRT_CHROMIUM", "/usr/bin/chromium")


def map_facts(map_yaml):
    """width, height (from the PGM header), resolution and origin of a map_server map."""
    meta = open(map_yaml).read()
    image = re.search(r"image:\s*(\S+)", meta).group(1)
    resolution = float(re.search(r"resolution:\s*([0-9.eE+-]+)", meta).group(1))
    origin = [float(v) for v in re.search(r"origin:\s*\[([^\]]*)\]", meta).group(1).split(",")[:2]]
    with open(os.path.join(os.path.dirname(map_yaml), image), "rb") as f:
        header = f.read(512)
    # P5, width, height, maxval: whitespace-separated, '#' comments allowed between them.
    tokens = re.sub(rb"#[^\n]*", b" ", header).split()
    assert tokens[0] in (b"P5", b"P2"), f"{image} is not a PGM"
    return {"width": int(tokens[1]), "height": int(tokens[2]), "resolution": resolution, "origin": origin}


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def ensure_node_modules():
    if os.path.isdir(os.path.join(HERE, "node_modules")):
        return
    print("node_modules missing: npm ci", flush=True)
    subprocess.run(["npm", "ci", "--no-audit", "--no-fund"], cwd=HERE, check=True, timeout=600)


def run_node(ns, script, args, timeout_s):
    """Runs tests/bridge/SCRIPT with node in its own process group; returns (exit code, output, summary)."""
    ensure_node_modules()
    argv = ["node", os.path.join(HERE, script)] + [str(a) for a in args]
    print("running:", " ".join(argv), flush=True)
    log_path = os.path.join(ns.log_dir, script.replace(".mjs", ".log"))
    with open(log_path, "w") as log:
        p = subprocess.Popen(argv, cwd=HERE, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            code = p.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            # SIGTERM first: playwright closes the browser it launched on SIGTERM.
            for sig in (signal.SIGTERM, signal.SIGKILL):
                try:
                    os.killpg(p.pid, sig)
                except ProcessLookupError:
                    pass
                try:
                    p.wait(timeout=5)
                    break
                except subprocess.TimeoutExpired:
                    continue
            code = None
    out = open(log_path, errors="replace").read()
    print(out, flush=True)
    assert code is not None, f"{script} did not finish within {timeout_s} s"
    return code, out, last_json_line(out, "ok")


def start_bridge(ns, extra=()):
    port = free_port()
    bridge = ns.start("bridge", "bridge", ["--port", str(port)] + list(extra))
    assert bridge.wait_for("bridge ready", 30), "the bridge did not log 'bridge ready'"
    assert bridge.alive(), "the bridge exited after 'bridge ready'"
    return bridge, port


def node_set(ns, dds, bridge_args=()):
    """Robot side (sim, mapping, localization), planner and bridge of the open scenario."""
    sc = read_scenario(OPEN)
    world = write_world(ns.log_dir, sc["map"])
    it.start_robot_side(ns, world, sc["start"], dds=dds)
    it.start_planner(ns, dds=dds)
    bridge, port = start_bridge(ns, bridge_args)
    return sc, map_facts(sc["map"]), bridge, port


def check_no_collision(ns):
    s = it.sim_summary(ns)
    print("sim summary:", json.dumps(s))
    assert s["collisions"] == 0, f"{s['collisions']} collisions"


def client_case(dds, domain):
    with NodeSet(domain, dds=dds, namespace=NAMESPACE) as ns:
        sc, m, bridge, port = node_set(ns, dds)
        g = sc["goal"]
        code, out, summary = run_node(ns, "foxglove_client.mjs",
                                      ["--url", f"ws://127.0.0.1:{port}", "--map-width", m["width"],
                                       "--map-height", m["height"], "--map-resolution", m["resolution"],
                                       "--goal-x", g["x"], "--goal-y", g["y"], "--radius", g.get("radius", 0.5),
                                       "--timeout-s", 120], timeout_s=240)
        assert code == 0, f"foxglove_client.mjs failed (exit {code})"
        assert summary and summary["ok"] is True, "foxglove_client.mjs printed no summary"
        assert summary["grid"] == [m["width"], m["height"]]
        assert bridge.alive(), "the bridge died"
        check_no_collision(ns)


def case_client_fastdds():
    client_case("fastdds", 130)


def case_client_cyclonedds():
    client_case("cyclonedds", 131)


def case_viewer():
    assert os.access(CHROMIUM, os.X_OK), f"no {CHROMIUM}: apt-get install chromium"
    with NodeSet(132, namespace=NAMESPACE) as ns:
        sc, m, bridge, port = node_set(ns, "fastdds")
        g = sc["goal"]
        shot = os.path.join(ns.log_dir, "viewer.png")
        code, out, summary = run_node(ns, "viewer.mjs",
                                      ["--url", f"http://127.0.0.1:{port}/", "--screenshot", shot,
                                       "--goal-x", g["x"], "--goal-y", g["y"], "--radius", g.get("radius", 0.5),
                                       "--chromium", CHROMIUM, "--timeout-s", 120], timeout_s=300)
        assert code == 0, f"viewer.mjs failed (exit {code}); screenshots in {ns.log_dir}"
        assert summary and summary["ok"] is True, "viewer.mjs printed no summary"
        assert os.path.getsize(shot) > 0
        print("screenshots:", ", ".join(summary["screenshots"]))
        keep = os.environ.get("DTRRT_SCREENSHOT_DIR")  # scripts/viewer_screenshot.sh keeps them
        if keep:
            os.makedirs(keep, exist_ok=True)
            for path in summary["screenshots"]:
                shutil.copy(path, keep)
        assert bridge.alive(), "the bridge died"
        check_no_collision(ns)


def case_bad_input():
    with NodeSet(133, namespace=NAMESPACE) as ns:
        sc, m, bridge, port = node_set(ns, "fastdds")
        code, out, summary = run_node(ns, "bad_input.mjs", ["--url", f"ws://127.0.0.1:{port}"], timeout_s=300)
        assert summary is not None, "bad_input.mjs printed no summary"
        print("passed:", ", ".join(summary["passed"]))
        print("failed:", ", ".join(summary["failed"]) or "none")
        assert code == 0, f"bad_input.mjs failed (exit {code}): {summary['failed']} {summary['problems']}"
        assert bridge.alive(), "the bridge died"
        requests = [l for l in ns.procs["planner"].output().splitlines() if "goal request" in l]
        assert not requests, f"a bad goal reached the planner: {requests}"


def case_slow_clients():
    with NodeSet(134, namespace=NAMESPACE) as ns:
        sc, m, bridge, port = node_set(ns, "fastdds", ["--client-buffer-kib", "4096"])
        g = sc["goal"]
        code, out, summary = run_node(ns, "slow_clients.mjs",
                                      ["--url", f"ws://127.0.0.1:{port}", "--bridge-pid", bridge.popen.pid,
                                       "--duration-s", 20, "--goal-x", g["x"], "--goal-y", g["y"]], timeout_s=150)
        assert summary is not None, "slow_clients.mjs printed no summary"
        assert code == 0, f"slow_clients.mjs failed (exit {code}): {summary['problems']}"
        assert bridge.alive(), "the bridge died"


if __name__ == "__main__":
    name = sys.argv[1]
    started = time.monotonic()
    globals()["case_" + name]()
    print(f"case {name}: passed ({time.monotonic() - started:.1f} s)")
