"""Two network namespaces joined by a veth pair: an offboard computer and a robot, as a test bed.

The test makes them and always removes them (context manager, atexit and SIGTERM from ctest's timeout). Their
addresses exist only inside these namespaces. Faults are nftables rules inside the namespaces: this kernel
has no netem. The host's external interface is watched: none of this traffic may reach it.
"""
import atexit
import os
import signal
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "integration"))
sys.path.insert(0, os.path.join(HERE, ".."))
import harness  # noqa: E402
import host  # noqa: E402
from harness import NodeSet  # noqa: E402


def run(*argv, check=True):
    r = subprocess.run(list(argv), capture_output=True, text=True)
    if check and r.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)}: {r.stderr.strip()}")
    return r


def counters(interface, netns=None):
    rx, tx = host.packets(interface, netns)
    return {"rx_packets": rx, "tx_packets": tx}


def _on_sigterm(signum, frame):
    raise SystemExit(f"signal {signum}: cleaning up")


def sweep_stale_namespaces():
    """Namespaces left by test processes killed before their cleanup ran."""
    out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    for name in (line.split()[0] for line in out.splitlines() if line.startswith("dtrrt-")):
        pid = name.rsplit("-", 2)[-2]
        if pid.isdigit() and not os.path.exists(f"/proc/{pid}"):
            run("ip", "netns", "del", name, check=False)


class Link:
    """Namespaces `off` and `on` (the robot) joined by a veth pair, 10.231.<net>.1 and .2."""

    def __init__(self, tag, net):
        # The test's pid in the names: two suites on one machine (or a developer's run beside CI) must not
        # delete each other's namespaces. Those of test processes that no longer exist are swept.
        sweep_stale_namespaces()
        self.off = f"dtrrt-{tag}-{os.getpid()}-off"
        self.on = f"dtrrt-{tag}-{os.getpid()}-on"
        self.off_if = f"vo{net}"
        self.on_if = f"vr{net}"
        self.off_ip = f"10.231.{net}.1"
        self.on_ip = f"10.231.{net}.2"
        self.external = host.external_interface()
        self.external_before = counters(self.external)
        self.closed = False
        atexit.register(self.close)
        signal.signal(signal.SIGTERM, _on_sigterm)
        for ns in (self.off, self.on):
            run("ip", "netns", "del", ns, check=False)  # left over from a run that was killed
            run("ip", "netns", "add", ns)
            run("ip", "-n", ns, "link", "set", "lo", "up")
        run("ip", "link", "add", self.off_if, "netns", self.off, "type", "veth", "peer", "name", self.on_if,
            "netns", self.on)
        for ns, ifname, ip in ((self.off, self.off_if, self.off_ip), (self.on, self.on_if, self.on_ip)):
            run("ip", "-n", ns, "addr", "add", f"{ip}/24", "dev", ifname)
            run("ip", "-n", ns, "link", "set", ifname, "up")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def close(self):
        if self.closed:
            return
        self.closed = True
        for ns in (self.off, self.on):
            run("ip", "netns", "del", ns, check=False)

    def robot_link(self, up):
        """The robot's end of the veth, up or down (a robot whose network comes up after its nodes)."""
        run("ip", "-n", self.on, "link", "set", self.on_if, "up" if up else "down")

    def multicast(self, enabled):
        for ns, ifname in ((self.off, self.off_if), (self.on, self.on_if)):
            run("ip", "-n", ns, "link", "set", ifname, "multicast", "on" if enabled else "off")

    def _rules(self, out_rule, in_rule=None):
        """Replaces the fault rules in both namespaces: packets out of (and into) the veth meet these."""
        for ns, ifname in ((self.off, self.off_if), (self.on, self.on_if)):
            run("ip", "netns", "exec", ns, "nft", "delete", "table", "inet", "dtrrt_fault", check=False)
            if not out_rule:
                continue
            script = ("table inet dtrrt_fault {\n"
                      f" chain out {{\n type filter hook output priority 0; policy accept;\n"
                      f" oifname \"{ifname}\" {out_rule}\n }}\n")
            if in_rule:
                script += (f" chain in {{\n type filter hook input priority 0; policy accept;\n"
                           f" iifname \"{ifname}\" {in_rule}\n }}\n")
            script += "}\n"
            r = subprocess.run(["ip", "netns", "exec", ns, "nft", "-f", "-"], input=script, text=True,
                               capture_output=True)
            if r.returncode != 0:
                raise RuntimeError(f"nft in {ns}: {r.stderr.strip()}")

    def cut(self):
        self._rules("drop", "drop")

    def lose(self, percent):
        """Drops `percent` % of the packets each way: each end drops on its way out only, so that the two
        ends' rules do not compound."""
        self._rules(f"numgen random mod 100 < {int(percent)} drop")

    def restore(self):
        self._rules(None)

    def veth_counters(self):
        return counters(self.off_if, self.off)

    def external_moved(self):
        """Packets the host's external interface sent and received since this link was made."""
        now = counters(self.external)
        return {k: now[k] - self.external_before[k] for k in now}


class SplitSet(NodeSet):
    """A NodeSet whose processes run in one of the two namespaces, with DDS on the veth and the other side
    as unicast peer: what a user sets on two real computers."""

    def __init__(self, link, domain, dds="fastdds"):
        super().__init__(domain, dds=dds)
        self.link = link

    def start_in(self, side, name, exe, args, dds=None):
        ns, ifname, peer = ((self.link.off, self.link.off_if, self.link.on_ip) if side == "off"
                            else (self.link.on, self.link.on_if, self.link.off_ip))
        argv = ["ip", "netns", "exec", ns, os.path.join(harness.BIN_DIR, exe)] + list(args)
        argv += ["--dds", dds or self.dds, "--domain", str(self.domain), "--namespace", self.namespace,
                 "--dds-interface", ifname, "--dds-peer", peer]
        proc = harness.Proc(name, argv, self.log_dir)
        self.procs[name] = proc
        return proc
