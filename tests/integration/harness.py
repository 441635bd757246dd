"""Starts the real node processes for an integration test and always stops them.

Every process runs in its own process group, its output goes to a log file (printed when a test fails), and all
of them are killed when the test ends, whether it passed, failed or raised.
"""
import atexit
import ctypes
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

BIN_DIR = os.environ.get("DTRRT_BIN_DIR", "")
SHARED_DIR = os.environ.get("DTRRT_SHARED_DIR", "")
SOURCE_DIR = os.environ.get("DTRRT_SOURCE_DIR", "")

PR_SET_PDEATHSIG = 1
_libc = ctypes.CDLL(None, use_errno=True)


def _die_with_the_test():
    """In the child before exec: a test killed outright (ctest's timeout, kill -9) takes its nodes with it."""
    _libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)


def _stop_on_signal(sig, _frame):
    # SystemExit unwinds the test's `with NodeSet(...)`, which stops every node and prints their logs.
    raise SystemExit(128 + sig)


for _sig in (signal.SIGTERM, signal.SIGHUP):
    signal.signal(_sig, _stop_on_signal)


class Proc:
    def __init__(self, name, argv, log_dir, env=None):
        self.name = name
        self.argv = argv
        self.log_path = os.path.join(log_dir, f"{name}.log")
        self.log = open(self.log_path, "w")
        full_env = dict(os.environ)
        full_env.update(env or {})
        self.popen = subprocess.Popen(argv, stdout=self.log, stderr=subprocess.STDOUT, env=full_env,
                                      start_new_session=True, preexec_fn=_die_with_the_test)

    def output(self):
        self.log.flush()
        with open(self.log_path, errors="replace") as f:
            return f.read()

    def alive(self):
        return self.popen.poll() is None

    def signal(self, sig):
        if self.alive():
            try:
                os.killpg(self.popen.pid, sig)
            except ProcessLookupError:
                pass

    def stop(self, grace_s=3.0):
        self.signal(signal.SIGINT)
        try:
            self.popen.wait(timeout=grace_s)
        except subprocess.TimeoutExpired:
            self.signal(signal.SIGKILL)
            self.popen.wait(timeout=5)
        self.log.flush()

    def wait_for(self, pattern, timeout_s):
        """Waits until a line of this process's output matches pattern; returns the match or None."""
        deadline = time.monotonic() + timeout_s
        regex = re.compile(pattern)
        while time.monotonic() < deadline:
            m = regex.search(self.output())
            if m:
                return m
            if not self.alive():
                return regex.search(self.output())
            time.sleep(0.05)
        return None


class NodeSet:
    """A group of processes on one DDS domain; use it as a context manager."""

    def __init__(self, domain, dds="fastdds", namespace="it"):
        self.domain = domain
        self.dds = dds
        self.namespace = namespace
        self.log_dir = tempfile.mkdtemp(prefix=f"dtrrt-it-{domain}-")
        self.procs = {}
        atexit.register(self.stop_all)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        failed = exc_type is not None
        self.stop_all()
        if failed:
            self.dump()
        return False

    def start(self, name, exe, args, dds=None, transport=True):
        argv = [os.path.join(BIN_DIR, exe)] + list(args)
        if transport:
            argv += ["--dds", dds or self.dds, "--domain", str(self.domain), "--namespace", self.namespace]
        proc = Proc(name, argv, self.log_dir)
        self.procs[name] = proc
        return proc

    def stop_all(self):
        for proc in list(self.procs.values()):
            proc.stop()

    def dump(self):
        for name, proc in self.procs.items():
            sys.stderr.write(f"----- {name}: {' '.join(proc.argv)} (exit {proc.popen.returncode})\n")
            sys.stderr.write(proc.output()[-20000:])
            sys.stderr.write("\n")


def last_json_line(text, key):
    """The last line of text that is a JSON object holding key."""
    for line in reversed(text.splitlines()):
        start = line.find("{")
        if start < 0:
            continue
        try:
            obj = json.loads(line[start:])
        except json.JSONDecodeError:
            continue
        if key in obj:
            return obj
    return None


def read_scenario(path):
    """The few keys of a *.scenario.yaml the tests need, without a YAML module (stdlib only)."""
    text = open(path).read()

    def number_map(key):
        m = re.search(key + r":\s*\{([^}]*)\}", text)
        out = {}
        for part in m.group(1).split(","):
            k, v = part.split(":")
            out[k.strip()] = float(v)
        return out

    map_file = re.search(r"^map:\s*(\S+)", text, re.M).group(1)
    return {
        "map": os.path.join(os.path.dirname(os.path.abspath(path)), map_file),
        "start": number_map("start"),
        "goal": number_map("goal"),
    }


def write_world(directory, map_path, obstacles=""):
    path = os.path.join(directory, "world.yaml")
    with open(path, "w") as f:
        f.write(f"map: {map_path}\n")
        if obstacles:
            f.write("obstacles:\n" + obstacles)
    return path
