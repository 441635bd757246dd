"""The host's external interface and packet counters: what every deployment test watches, since none of its
traffic may leave this machine."""
import re
import socket
import subprocess
import threading


def external_interface():
    """The interface of the host's default route, or None when there is none."""
    out = subprocess.run(["ip", "route", "show", "default"], capture_output=True, text=True).stdout
    m = re.search(r"\bdev (\S+)", out)
    return m.group(1) if m else None


def packets(interface, netns=None):
    """(rx, tx) packets of an interface, in the host's or a named network namespace; (0, 0) for None."""
    if interface is None:
        return 0, 0
    prefix = ["ip", "netns", "exec", netns] if netns else []
    values = []
    for what in ("rx", "tx"):
        path = f"/sys/class/net/{interface}/statistics/{what}_packets"
        out = subprocess.run(prefix + ["cat", path], capture_output=True, text=True, check=True).stdout
        values.append(int(out))
    return tuple(values)


class ExternalWatch:
    """Watches the host's external interface during a case (a raw packet socket, as root; nothing is
    changed on the machine): how many packets crossed it, and how many of them were this stack's (RTPS, or to
    or from the test's own networks). The packet counters alone cannot tell a parallel download (apt, npm)
    from a DDS leak; this can."""

    ETH_P_ALL = 0x0003
    PACKET_OUTGOING = 4

    def __init__(self, interface, own_prefixes=("10.231.", "10.88.", "10.89.")):
        self.interface = interface
        self.own = tuple(own_prefixes)
        self.sent = self.received = self.ours = 0
        self.examples = []
        self._stop = threading.Event()
        self._thread = None
        self._sock = None

    def __enter__(self):
        if self.interface is None:
            return self
        self._sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(self.ETH_P_ALL))
        self._sock.bind((self.interface, 0))
        self._sock.settimeout(0.2)
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self.stop()
        return False

    def stop(self):
        if self._thread is not None:
            self._stop.set()
            self._thread.join(timeout=2.0)
            self._thread = None
            self._sock.close()

    def _run(self):
        while not self._stop.is_set():
            try:
                data, addr = self._sock.recvfrom(65535)
            except socket.timeout:
                continue
            except OSError:
                return
            if addr[2] == self.PACKET_OUTGOING:
                self.sent += 1
            else:
                self.received += 1
            why = self._ours(data)
            if why:
                self.ours += 1
                if len(self.examples) < 5:
                    self.examples.append(why)

    def _ours(self, frame):
        """Why the frame is this stack's traffic, or None."""
        if len(frame) < 34 or frame[12:14] != b"\x08\x00":
            return None
        ihl = (frame[14] & 0x0F) * 4
        src = ".".join(str(b) for b in frame[26:30])
        dst = ".".join(str(b) for b in frame[30:34])
        if src.startswith(self.own) or dst.startswith(self.own):
            return f"{src} -> {dst}"
        if frame[23] == 17:  # UDP
            payload = frame[14 + ihl + 8:14 + ihl + 12]
            if payload == b"RTPS":
                return f"RTPS {src} -> {dst}"
        return None

    def report(self):
        return (f"watched {self.interface}: {self.sent} sent, {self.received} received, {self.ours} of them this "
                f"stack's" + (f" ({'; '.join(self.examples)})" if self.examples else ""))
