"""Runs a compose node set under podman-compose for one test and always removes what it made.

Each run has its own compose project name (so its own containers and networks), its own DDS domain and a temporary
image; all of them are removed when the test ends, passed, failed or raised (a context manager, atexit, and
SIGTERM turned into an exit). A run killed outright (ctest's timeout) is swept by the next test: a project whose
test process is gone is removed.
"""
import atexit
import calendar
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SOURCE_DIR = os.environ.get("DTRRT_SOURCE_DIR") or os.path.abspath(os.path.join(os.path.dirname(__file__), "../../.."))
BIN_DIR = os.environ.get("DTRRT_BIN_DIR", os.path.join(SOURCE_DIR, "build/bin"))
COMPOSE_DIR = os.path.join(SOURCE_DIR, "deploy/compose")
PREFIX = "dtrrt-t-"
SKIP = 77
PROJECT_LABEL = "io.podman.compose.project"
SERVICE_LABEL = "com.docker.compose.service"
ENV = dict(os.environ, CONTAINERS_CONF=os.environ.get("CONTAINERS_CONF")
           or os.path.join(SOURCE_DIR, "deploy/containers.conf"))


def require_engine():
    """Exit 77 (skip) when podman or podman-compose is missing, or fail when DTRRT_REQUIRE_CONTAINERS=1."""
    missing = [tool for tool in ("podman", "podman-compose") if shutil.which(tool) is None]
    if not missing:
        return
    message = (f"{' and '.join(missing)} not found on PATH; install them with bash scripts/deps.sh "
               "(apt-get install podman podman-compose runc netavark aardvark-dns)")
    if os.environ.get("DTRRT_REQUIRE_CONTAINERS") == "1":
        print(f"FAIL: {message}; DTRRT_REQUIRE_CONTAINERS=1 requires them", file=sys.stderr)
        sys.exit(1)
    print(f"SKIP: {message}")
    sys.exit(SKIP)


def podman(*args, check=True, timeout=60):
    out = subprocess.run(["podman", *args], env=ENV, capture_output=True, text=True, timeout=timeout)
    if check and out.returncode != 0:
        raise RuntimeError(f"podman {' '.join(args)} failed ({out.returncode}): {out.stderr.strip()}")
    return out.stdout


def remove_project(project):
    """Containers, networks, the temporary image and the nft table of a project; never raises."""
    for what, lister, remover in (
            ("containers", ["ps", "-aq"], ["rm", "-f", "-t", "2"]),
            ("networks", ["network", "ls", "-q"], ["network", "rm", "-f"])):
        try:
            ids = podman(*lister, "--filter", f"label={PROJECT_LABEL}={project}").split()
            if ids:
                podman(*remover, *ids, timeout=120)
        except Exception as e:  # noqa: BLE001 - cleanup goes on with the rest
            print(f"cleanup of {project} {what}: {e}", file=sys.stderr)
    podman("rmi", "-f", image_of(project), check=False)
    if shutil.which("nft"):
        subprocess.run(["nft", "delete", "table", "bridge", nft_table_of(project)], capture_output=True, timeout=10)


def image_of(project):
    return f"localhost/dtrrt-test:{project}"


def nft_table_of(project):
    return re.sub(r"\W", "_", project)


def sweep_stale():
    """Projects of earlier test processes that no longer exist (killed before their cleanup ran)."""
    names = podman("ps", "-a", "--format", "{{index .Labels \"" + PROJECT_LABEL + "\"}}", check=False).split()
    names += [n.split("_")[0] for n in podman("network", "ls", "--format", "{{.Name}}", check=False).split()]
    names += podman("images", "--format", "{{.Tag}}", "localhost/dtrrt-test", check=False).split()
    for project in {n for n in names if n.startswith(PREFIX)}:
        pid = project.rsplit("-", 1)[-1]
        if pid.isdigit() and not os.path.exists(f"/proc/{pid}"):
            remove_project(project)


def nft(*args):
    subprocess.run(["nft", *args], check=True, capture_output=True, text=True, timeout=10)


class ComposeRun:
    """One compose project: `with ComposeRun(...) as run: run.up(); ...`."""

    def __init__(self, case, compose_file, domain, env=None):
        self.project = f"{PREFIX}{case.replace('_', '-')}-{os.getpid()}"
        self.file = os.path.join(COMPOSE_DIR, compose_file)
        self.out_dir = tempfile.mkdtemp(prefix=f"{self.project}-")
        self.image = image_of(self.project)
        self.env = dict(ENV, DTRRT_IMAGE=self.image, DTRRT_DOMAIN=str(domain), DTRRT_OUT_DIR=self.out_dir,
                        **(env or {}))
        self.nft_table = None
        self.removed = False
        atexit.register(self.remove)
        signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))

    def __enter__(self):
        sweep_stale()
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self.dump()
        self.remove()
        if exc_type is None:
            shutil.rmtree(self.out_dir, ignore_errors=True)
        else:
            print(f"outputs kept in {self.out_dir}", file=sys.stderr)
        return False

    def build_image(self):
        subprocess.run(["bash", os.path.join(SOURCE_DIR, "deploy/build-image.sh"), "--tag", self.image, BIN_DIR],
                       env=self.env, check=True, timeout=300)

    def compose(self, *args, timeout=180):
        with open(os.path.join(self.out_dir, "compose.log"), "a") as log:
            subprocess.run(["podman-compose", "-p", self.project, "-f", self.file, *args], env=self.env,
                           stdout=log, stderr=subprocess.STDOUT, check=True, timeout=timeout)

    def create_network(self, name):
        """Makes the project's network as podman-compose would (it reuses one that exists); returns its subnet."""
        full = f"{self.project}_{name}"
        podman("network", "create", "--internal", "--label", f"{PROJECT_LABEL}={self.project}",
               "--label", f"com.docker.compose.project={self.project}", full)
        return json.loads(podman("network", "inspect", full))[0]["subnets"][0]["subnet"]

    def block_multicast(self, subnet):
        """Drops every IPv4 multicast packet the bridge would forward between this project's containers."""
        self.nft_table = nft_table_of(self.project)
        nft("add", "table", "bridge", self.nft_table)
        nft("add", "chain", "bridge", self.nft_table, "mcast",
            "{ type filter hook forward priority 0; policy accept; }")
        nft("add", "rule", "bridge", self.nft_table, "mcast", "ip", "saddr", subnet, "ip", "daddr", "224.0.0.0/4",
            "counter", "drop")

    def multicast_dropped(self):
        text = subprocess.run(["nft", "list", "table", "bridge", self.nft_table], capture_output=True, text=True,
                              timeout=10).stdout
        return int(re.search(r"counter packets (\d+)", text).group(1))

    def up(self):
        self.compose("up", "-d")

    def container(self, service):
        names = podman("ps", "-a", "--filter", f"label={PROJECT_LABEL}={self.project}",
                       "--filter", f"label={SERVICE_LABEL}={service}", "--format", "{{.Names}}").split()
        assert names, f"no container for service {service}"
        return names[0]

    def inspect(self, service):
        return json.loads(podman("inspect", self.container(service)))[0]

    def logs(self, service):
        return "\n".join(text for _, text in self.log_lines(service))

    def log_lines(self, service):
        """(host wall time, text) of every line the service's container printed, restarts included."""
        out = subprocess.run(["podman", "logs", "-t", self.container(service)], env=ENV, capture_output=True,
                             text=True, timeout=30)
        lines = []
        for line in (out.stdout + out.stderr).splitlines():
            m = re.match(r"(\S+?)(\.\d+)?Z (.*)", line)
            if m:
                t = calendar.timegm(time.strptime(m.group(1), "%Y-%m-%dT%H:%M:%S")) + float(m.group(2) or 0)
                lines.append((t, m.group(3)))
        return sorted(lines, key=lambda x: x[0])

    def wait_exit(self, service, timeout_s):
        """Exit code of a service's container once it has exited."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            state = self.inspect(service)["State"]
            if state["Status"] in ("exited", "stopped"):
                return state["ExitCode"]
            time.sleep(1.0)
        raise AssertionError(f"{service} did not exit within {timeout_s} s")

    def wait_log(self, service, pattern, timeout_s, after=0.0):
        """The first match of pattern in the service's log lines printed after wall time `after`, or None."""
        deadline = time.monotonic() + timeout_s
        regex = re.compile(pattern)
        while time.monotonic() < deadline:
            for t, text in self.log_lines(service):
                m = regex.search(text) if t >= after else None
                if m:
                    return m
            time.sleep(0.5)
        return None

    def crash(self, service):
        """kill -9 of the service's process from the host, as a crash would be (not `podman kill`, see README)."""
        info = self.inspect(service)
        pid = info["State"]["Pid"]
        assert info["State"]["Status"] == "running" and pid > 1, f"{service} is not running: {info['State']}"
        self.killed_at = time.time()  # after the inspect, which takes up to a second under load
        os.kill(pid, signal.SIGKILL)
        return info["RestartCount"]

    def wait_restarted(self, service, restarts_before, timeout_s):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            info = self.inspect(service)
            if info["RestartCount"] > restarts_before and info["State"]["Status"] == "running":
                return
            time.sleep(0.2)
        raise AssertionError(f"{service} was not restarted within {timeout_s} s")

    def eth0_packets(self, service):
        """(rx, tx) packets of the container's eth0, read from its network namespace."""
        pid = self.inspect(service)["State"]["Pid"]
        for line in open(f"/proc/{pid}/net/dev"):
            name, _, data = line.partition(":")
            if name.strip() == "eth0":
                fields = data.split()
                return int(fields[1]), int(fields[9])
        raise AssertionError(f"{service} has no eth0")

    def remove(self):
        if self.removed:
            return
        self.removed = True
        remove_project(self.project)

    def dump(self):
        for service in ("sim", "controller", "mapping", "localization", "planner", "mission"):
            try:
                sys.stderr.write(f"----- {service}\n{self.logs(service)[-15000:]}\n")
            except Exception as e:  # noqa: BLE001
                sys.stderr.write(f"----- {service}: no log ({e})\n")
        log = os.path.join(self.out_dir, "compose.log")
        if os.path.exists(log):
            sys.stderr.write("----- podman-compose\n" + open(log).read()[-5000:] + "\n")
