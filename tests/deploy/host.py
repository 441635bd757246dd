"""The host's external interface and packet counters: what every deployment test watches, since none of its
traffic may leave this machine."""
import re
import subprocess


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
