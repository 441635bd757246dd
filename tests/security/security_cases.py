"""DDS Security cases: the real nodes with --secure on loopback, each case on its own domain (140-149).

Run one case: python3 security_cases.py CASE_NAME. ctest runs each as its own test (label `security`). Every case
makes its own PKI with scripts/make_pki.sh in a temporary directory; none is ever committed.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "integration"))

import cases as it  # noqa: E402  (the integration cases: node starts, missions, arrival checks)
import harness  # noqa: E402
from harness import NodeSet, read_scenario, write_world  # noqa: E402

MAKE_PKI = os.path.join(HERE, "..", "..", "scripts", "make_pki.sh")
LAUNCH_DIR = os.path.join(HERE, "..", "..", "deploy")
OPEN = os.path.join(it.SCENARIOS, "open.scenario.yaml")


def make_pki(directory):
    out = subprocess.run(["bash", MAKE_PKI, directory], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, f"make_pki.sh failed: {out.stdout}{out.stderr}"
    return directory


class SecureNodeSet(NodeSet):
    """A NodeSet whose DDS processes get --secure PKI (and their node name's certificate) unless told otherwise."""

    def __init__(self, domain, dds):
        super().__init__(domain, dds=dds, namespace="sec")
        self.pki = make_pki(os.path.join(self.log_dir, "pki"))

    def start(self, name, exe, args, dds=None, transport=True, secure=True):
        extra = []
        if transport and secure is True:
            extra = ["--secure", self.pki]
        elif transport and secure:  # (directory, identity)
            extra = ["--secure", secure[0], "--secure-identity", secure[1]]
        return super().start(name, exe, list(args) + extra, dds=dds, transport=transport)


def rogues(ns):
    """Every way in that must fail: (label, secure setting, whether its own participant may refuse the writer,
    whether the node set's participants must stay unknown to it). Only the lax rogue authenticates and then
    matches the node set's readers on its own side (its governance checks nothing); the node set's side
    refuses its writer, so its samples go nowhere."""
    p = ns.pki
    return [
        ("unauthenticated", False, False, True),  # no DDS Security at all
        ("outsider", (os.path.join(p, "test-outsider"), "outsider"), False, True),  # an untrusted CA
        ("forged", (os.path.join(p, "test-forged"), "rogue"), False, True),  # real identity, own permissions CA
        ("restricted", (p, "rogue"), True, True),  # real identity and permissions, no right to write
        ("lax", (os.path.join(p, "test-lax"), "rogue"), False, False),  # the same, its access control off
    ]


def run_rogues(ns, dds, command, for_s=8.0):
    """Starts every rogue at once; returns {label: (exit code, output)} once all have finished."""
    procs = {}
    for label, secure, _, _ in rogues(ns):
        procs[label] = ns.start(f"rogue-{label}", "secure_rogue", command + ["--for-s", str(for_s)], dds=dds,
                                secure=secure)
    results = {}
    for label, proc in procs.items():
        code = it.wait_exit(proc, for_s + 40)
        results[label] = (code, proc.output())
        print(f"rogue {label}: exit {code}: {proc.output().strip().splitlines()[-1:]}")
    for label, _, may_refuse, unmatched in rogues(ns):
        code, out = results[label]
        if may_refuse and code == 4:
            assert "REFUSED" in out, f"{label}: exit 4 without a reason"
            continue
        assert code == 0 and "SENT" in out, f"rogue {label} did not run: exit {code}: {out}"
        if unmatched:
            assert "matched 0" in out, f"rogue {label}'s writer matched a reader of the node set: {out}"
    return results


def sim_summary(ns, name="sim"):
    ns.procs[name].stop()
    path = os.path.join(ns.log_dir, f"{name}.json")
    s = json.load(open(path))
    print(f"{name} summary:", json.dumps(s))
    return s


def start_sim(ns, dds, name="sim"):
    """The robot: the world and base, its controller and localization, each with its own identity. Returns the
    scenario and the controller, whose log says whether it tracked a trajectory."""
    sc = read_scenario(OPEN)
    world = write_world(ns.log_dir, sc["map"])
    start = sc["start"]
    cmd_vel = name.replace("-", "_") + "/cmd_vel"  # each robot its own
    sim = ns.start(name, "sim_node", ["--world", world, "--robot", it.ROBOT, "--start-x", str(start["x"]),
                                      "--start-y", str(start["y"]), "--start-theta", str(start["theta"]),
                                      "--summary-file", os.path.join(ns.log_dir, f"{name}.json"), "--cmd-vel-topic",
                                      cmd_vel], dds=dds, secure=(ns.pki, "sim_node"))
    controller = ns.start(f"{name}-controller", "controller_node", ["--robot", it.ROBOT, "--cmd-vel-topic", cmd_vel],
                          dds=dds, secure=(ns.pki, "controller"))
    loc = ns.start(f"{name}-localization", "localization", ["--noise-rate-hz", "20"], dds=dds,
                   secure=(ns.pki, "localization"))
    for p in (sim, controller, loc):
        assert p.wait_for("ready", 30), f"{p.name} did not become ready"
    return sc, controller


def case_trajectory(dds, domain):
    """Rogues send a trajectory the robot could follow: the secure controller follows none; then the tester
    identity, allowed to write it, sends the same and the robot drives (the rogues' samples would have moved it)."""
    with SecureNodeSet(domain, dds) as ns:
        sc, sim = start_sim(ns, dds)
        s0 = sc["start"]
        run_rogues(ns, dds, ["trajectory", "--x", str(s0["x"]), "--y", str(s0["y"]), "--theta", str(s0["theta"])])
        s = sim_summary(ns)
        assert s["distance_m"] < 0.05, f"the robot moved {s['distance_m']:.2f} m on a rogue's trajectory"
        assert "mode: tracking" not in sim.output(), "the controller tracked a rogue's trajectory"
        for name in ("sim-controller", "sim-localization"):  # the control robot's odometry and tf are its own
            ns.procs[name].stop()
        _, control = start_sim(ns, dds, name="sim-control")
        tester = ns.start("tester", "secure_rogue", ["trajectory", "--x", str(s0["x"]), "--y", str(s0["y"]),
                                                     "--theta", str(s0["theta"]), "--for-s", "6"], dds=dds,
                          secure=(ns.pki, "tester"))
        code = it.wait_exit(tester, 60)
        assert code == 0, f"the tester could not send: {tester.output()}"
        c = sim_summary(ns, "sim-control")
        assert c["distance_m"] > 0.5, f"the permitted trajectory moved the robot only {c['distance_m']:.2f} m"
        assert c["collisions"] == 0


def case_goal(dds, domain):
    """The secure mission's goal is reached, so the node set works with security on; then rogues send goals to
    the secure planner: it takes none and the robot stays at the goal. The rogues join only after the node set
    has matched: Fast DDS 2.9.1 can lose a pair's endpoint match for good when five participants authenticate
    during its start-up (SECURITY.md), which would test that vendor bug rather than the refusal."""
    with SecureNodeSet(domain, dds) as ns:
        sc, _ = it.open_node_set(ns, dds)
        it.check_arrival(it.run_mission(ns, sc["goal"], dds=dds))
        run_rogues(ns, dds, ["goal", "--x", "8.0", "--y", "5.0"])
        planner = ns.procs["planner"].output()
        assert planner.count("goal request") == 1, "the planner took a rogue's goal"
        assert "refused goal_pose" not in planner, "a rogue's goal reached the planner"
        s = sim_summary(ns)
        assert s["collisions"] == 0
        g = sc["goal"]
        assert math.hypot(s["x"] - g["x"], s["y"] - g["y"]) < g["radius"] + 0.3, f"the robot left the goal: {s}"


def case_pair(dds, domain):
    """Two secure participants of one vendor hear each other (same-vendor pairs must pass)."""
    with SecureNodeSet(domain, dds) as ns:
        a = ns.start("a", "secure_rogue", ["ping", "--for-s", "15"], dds=dds, secure=(ns.pki, "tester"))
        b = ns.start("b", "secure_rogue", ["ping", "--for-s", "15"], dds=dds, secure=(ns.pki, "tester"))
        for p in (a, b):
            assert it.wait_exit(p, 60) == 0, f"{p.name} did not hear the other: {p.output()}"
            print(p.name, p.output().strip().splitlines()[-1])


def case_bad_files():
    """Missing or wrong security files: the node exits 2 with a line naming the file, on either vendor."""
    work = tempfile.mkdtemp(prefix="dtrrt-sec-files-")
    try:
        pki = make_pki(os.path.join(work, "pki"))

        def variant(name, edit):
            d = os.path.join(work, name)
            shutil.copytree(pki, d)
            edit(d)
            return d

        def truncate(path):
            data = open(path, "rb").read()
            open(path, "wb").write(data[: len(data) // 2])

        def tamper(path):  # one grant's topic changed after signing
            text = open(path).read().replace("*/trajectory", "*/trajectorx", 1)
            open(path, "w").write(text)

        def no_grant(d):  # a certificate of the real CA whose subject has no grant
            key = os.path.join(d, "planner.key")
            subprocess.run(["openssl", "req", "-new", "-key", key, "-subj", "/CN=nobody", "-out",
                            os.path.join(work, "nobody.csr")], check=True, capture_output=True)
            subprocess.run(["openssl", "x509", "-req", "-in", os.path.join(work, "nobody.csr"), "-CA",
                            os.path.join(d, "identity_ca.pem"), "-CAkey",
                            os.path.join(d, "private", "identity_ca.key"), "-days", "10", "-out",
                            os.path.join(d, "planner.pem")], check=True, capture_output=True)

        cases = [
            ("no directory", os.path.join(work, "absent"), "absent"),
            ("no certificate", variant("nocert", lambda d: os.remove(os.path.join(d, "planner.pem"))), "planner.pem"),
            ("truncated certificate", variant("cut", lambda d: truncate(os.path.join(d, "planner.pem"))),
             "planner.pem"),
            ("another node's key", variant("key", lambda d: shutil.copy(os.path.join(d, "mapping.key"),
                                                                         os.path.join(d, "planner.key"))),
             "planner.key"),
            ("untrusted CA", variant("ca", lambda d: shutil.copy(os.path.join(d, "test-outsider", "identity_ca.pem"),
                                                                  os.path.join(d, "identity_ca.pem"))),
             "planner.pem"),
            ("governance of another CA", variant("gov", lambda d: shutil.copy(
                os.path.join(d, "test-outsider", "governance.p7s"), os.path.join(d, "governance.p7s"))),
             "governance.p7s"),
            ("tampered permissions", variant("perm", lambda d: tamper(os.path.join(d, "permissions.p7s"))),
             "permissions.p7s"),
            ("no grant", variant("grant", no_grant), "permissions.p7s"),
            ("garbage governance", variant("junk", lambda d: open(os.path.join(d, "governance.p7s"), "w").write("x")),
             "governance.p7s"),
        ]
        for i, (label, directory, named) in enumerate(cases):
            dds = ("fastdds", "cyclonedds")[i % 2]
            out = subprocess.run([os.path.join(harness.BIN_DIR, "planner_node"), "--robot", it.ROBOT, "--dds", dds,
                                  "--domain", "140", "--secure", directory], capture_output=True, text=True,
                                 timeout=60)
            text = out.stdout + out.stderr
            lines = [l for l in text.splitlines() if "--secure" in l]
            print(f"{label} ({dds}): exit {out.returncode}: {lines[-1] if lines else text[-300:]}")
            assert out.returncode == 2, f"{label}: exit {out.returncode}, expected 2: {text[-2000:]}"
            errors = [l for l in text.splitlines() if "cannot start" in l and "--secure" in l]
            assert errors and named in errors[-1], f"{label}: no error naming {named}: {text[-2000:]}"
    finally:
        shutil.rmtree(work, ignore_errors=True)


def launch(args, timeout=60):
    out = subprocess.run([os.path.join(harness.BIN_DIR, "dtrrt_launch")] + args, capture_output=True, text=True,
                         timeout=timeout)
    return out.returncode, out.stdout + out.stderr


def case_mixed_refused():
    """The launcher refuses a secure node set on two vendors, naming the nodes; one vendor is fine."""
    code, out = launch([os.path.join(LAUNCH_DIR, "demo-mixed.yaml"), "--secure", "/nonexistent", "--dry-run"])
    print(out.strip().splitlines()[-1])
    assert code == 2, f"mixed secure set: exit {code}: {out}"
    for part in ("one DDS vendor", "fastdds: ", "cyclonedds: ", "planner", "sim"):
        assert part in out, f"the refusal does not say '{part}': {out}"
    code, out = launch([os.path.join(LAUNCH_DIR, "demo-secure.yaml"), "--dry-run"])
    assert code == 0, f"demo-secure.yaml: exit {code}: {out}"
    commands = [l for l in out.splitlines() if "--domain" in l]
    assert commands and all("--secure" in l for l in commands), f"a DDS node without --secure: {out}"
    code, out = launch([os.path.join(LAUNCH_DIR, "demo-secure.yaml"), "--dds", "fastdds", "--dry-run"])
    assert code == 0, f"demo-secure.yaml on Fast DDS: exit {code}: {out}"  # one vendor either way


def case_pki():
    """make_pki.sh: every certificate verifies against its CA, every document against the permissions CA, and the
    rogue may write neither trajectory nor goal_pose."""
    work = tempfile.mkdtemp(prefix="dtrrt-sec-pki-")
    try:
        pki = make_pki(os.path.join(work, "pki"))
        ids = ["planner", "controller", "sim_node", "mapping", "localization", "mission", "bridge", "tester", "rogue"]
        for name in ids:
            subprocess.run(["openssl", "verify", "-CAfile", os.path.join(pki, "identity_ca.pem"),
                            os.path.join(pki, name + ".pem")], check=True, capture_output=True)
        for doc in ("governance.p7s", "permissions.p7s"):
            subprocess.run(["openssl", "smime", "-verify", "-text", "-in", os.path.join(pki, doc), "-CAfile",
                            os.path.join(pki, "permissions_ca.pem"), "-out", os.devnull], check=True,
                           capture_output=True)
        text = open(os.path.join(pki, "src", "permissions.xml")).read()
        rogue = text[text.index('<grant name="rogue">'):]
        rogue = rogue[: rogue.index("</grant>")]
        assert "trajectory" not in rogue and "goal_pose" not in rogue, rogue
        again = subprocess.run(["bash", MAKE_PKI, "--if-missing", pki], capture_output=True, text=True)
        assert again.returncode == 0 and "already" in again.stdout, again.stdout + again.stderr
    finally:
        shutil.rmtree(work, ignore_errors=True)


def case_demo_secure():
    """deploy/demo-secure.yaml, PKI step included, reaches the goal with the launcher."""
    work = tempfile.mkdtemp(prefix="dtrrt-sec-demo-")
    try:
        code, out = launch([os.path.join(LAUNCH_DIR, "demo-secure.yaml"), "--domain", "149", "--set",
                            f"out_dir={work}", "--set", f"pki_dir={work}/pki", "--set", "bridge_port=0"],
                           timeout=280)
        print("\n".join(l for l in out.splitlines() if "SUMMARY" in l))
        assert code == 0, f"demo-secure.yaml: exit {code}: {out[-6000:]}"
        s = json.load(open(os.path.join(work, "summary.json")))
        assert s["arrived"] is True and s["collisions"] == 0, s
    finally:
        shutil.rmtree(work, ignore_errors=True)


CASES = {
    "pki": case_pki,
    "bad_files": case_bad_files,
    "mixed_refused": case_mixed_refused,
    "pair_fastdds": lambda: case_pair("fastdds", 141),
    "pair_cyclonedds": lambda: case_pair("cyclonedds", 142),
    "trajectory_fastdds": lambda: case_trajectory("fastdds", 143),
    "trajectory_cyclonedds": lambda: case_trajectory("cyclonedds", 144),
    "goal_fastdds": lambda: case_goal("fastdds", 145),
    "goal_cyclonedds": lambda: case_goal("cyclonedds", 146),
    "demo_secure": case_demo_secure,
}

if __name__ == "__main__":
    name = sys.argv[1]
    CASES[name]()
    print(f"case {name}: passed")
