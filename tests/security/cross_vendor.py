"""Measures how often a secure Fast DDS <-> Cyclone DDS pair gets through the DDS Security handshake, per
direction: which side starts it, the participant with the smaller GUID. Not a test; it prints a table, and
SECURITY.md records the figures. Loopback only, domain 147 by default.

  python3 tests/security/cross_vendor.py [--runs 50] [--fixed-runs 20] [--domain 147] [--bin-dir build/bin]

Each run starts two `secure_rogue ping` processes, one per vendor, which exchange samples until each has heard
the other (or 15 s pass); a run works when both heard. With security on, both vendors derive a GUID's first 6
bytes from the certificate's subject (DDS Security 9.3.3) and the rest from a hash of a per-participant GUID, so:
  - same identity on both sides (tester): the first 6 bytes tie, and the side that starts changes from run to
    run (--runs);
  - two identities (tester, tester2): the subjects decide, and the same side always starts; both vendor
    assignments are run (--fixed-runs each).
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
MAKE_PKI = os.path.join(HERE, "..", "..", "scripts", "make_pki.sh")


def run_pair(bin_dir, pki, domain, identities, fast_first, timeout_s=15):
    def start(vendor):
        return subprocess.Popen([os.path.join(bin_dir, "secure_rogue"), "ping", "--for-s", str(timeout_s), "--dds",
                                 vendor, "--domain", str(domain), "--namespace", "pairs", "--secure", pki,
                                 "--secure-identity", identities[vendor]], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, start_new_session=True)

    procs = {}
    for vendor in (["fastdds", "cyclonedds"] if fast_first else ["cyclonedds", "fastdds"]):
        procs[vendor] = start(vendor)
        time.sleep(0.2)
    out = {}
    for vendor, p in procs.items():
        try:
            out[vendor] = p.communicate(timeout=timeout_s + 40)[0]
        except subprocess.TimeoutExpired:
            p.kill()
            out[vendor] = p.communicate()[0] + "\nFAIL killed"
    guid = {v: (re.search(r"^GUID ([0-9a-f]+)", o, re.M) or [None, "?"])[1] for v, o in out.items()}
    heard = {v: re.search(r"^HEARD", o, re.M) is not None for v, o in out.items()}
    starter = "fastdds" if guid["fastdds"] < guid["cyclonedds"] else "cyclonedds"
    # The first error line of each kind, without the timestamps and OpenSSL's per-process prefix.
    errors = set()
    for o in out.values():
        for line in re.findall(r"[^\n]*(?:failed|Failed)[^\n]*", o):
            errors.add(re.sub(r"^[0-9.]+ \[[0-9]+\]\s+", "", re.sub(r"[0-9A-F]{16}:error", "error", line))[:160])
    return starter, heard, guid, errors


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=50, help="runs with one identity on both sides")
    ap.add_argument("--fixed-runs", type=int, default=20, help="runs of each vendor assignment of two identities")
    ap.add_argument("--domain", type=int, default=147)
    ap.add_argument("--bin-dir", default=os.environ.get("DTRRT_BIN_DIR", os.path.join(HERE, "..", "..", "build",
                                                                                         "bin")))
    args = ap.parse_args()
    pki = os.path.join(tempfile.mkdtemp(prefix="dtrrt-pairs-"), "pki")
    subprocess.run(["bash", MAKE_PKI, pki], check=True, capture_output=True)
    plans = [("same identity", {"fastdds": "tester", "cyclonedds": "tester"}, k % 2 == 0) for k in range(args.runs)]
    for fast_id, cyclone_id in (("tester", "tester2"), ("tester2", "tester")):
        plans += [(f"fast={fast_id} cyclone={cyclone_id}", {"fastdds": fast_id, "cyclonedds": cyclone_id}, k % 2 == 0)
                  for k in range(args.fixed_runs)]
    tally = collections.defaultdict(collections.Counter)
    errors_by_starter = collections.defaultdict(collections.Counter)
    for k, (label, identities, fast_first) in enumerate(plans):
        starter, heard, guid, errors = run_pair(args.bin_dir, pki, args.domain, identities, fast_first)
        outcome = "works" if all(heard.values()) else ("one way" if any(heard.values()) else "fails")
        tally[(label, starter)][outcome] += 1
        tally[("all", starter)][outcome] += 1
        for e in errors:
            errors_by_starter[starter][e] += 1
        print(f"run {k + 1:3d} {label:28s} fast {guid['fastdds'][:16]} cyclone {guid['cyclonedds'][:16]} "
              f"{starter:10s} starts, {'fast' if fast_first else 'cyclone'} up first: {outcome}", flush=True)
    print("\n| pairing | handshake started by | runs | works | one way | fails |")
    print("| --- | --- | --- | --- | --- | --- |")
    for (label, starter), t in sorted(tally.items(), key=lambda kv: (kv[0][0] == "all", kv[0])):
        print(f"| {label} | {starter} | {sum(t.values())} | {t['works']} | {t['one way']} | {t['fails']} |")
    for starter, errors in errors_by_starter.items():
        for e, n in errors.most_common(3):
            print(f"{starter} starts, in {n} runs: {e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
