#!/usr/bin/env python3
"""Fleet benchmark: 1, 2, 4 and 8 robots in one world (deploy/fleet.yaml), one run each by default.

    DTRRT_BIN_DIR=build/bin python3 bench/fleet/fleet_bench.py [--counts 1,2,4,8] [--runs R] [--dds fastdds]

Per robot count it prints the figures the nodes report on exit:
  - arrived / collisions: missions that reached their goal, contacts counted by the simulators;
  - travel ratio: travel time / the mission's lower bound (median and max over the robots);
  - control rate: the simulators' 100 Hz loop as held (ticks / loop time; the lowest robot) and the p99 of
    how late a tick woke (median over the robots);
  - planner CPU: each planner's CPU over its run, % of one core (median), and the highest one-second share
    its status reported (max);
  - discovery: mission ready -> its goal sent, which waits for the planner's goal reader to match (median, max).
Domains from --domain-base (default 160), one per run.
"""
import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "fleet"))
import fleet_run  # noqa: E402


def med(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--counts", default="1,2,4,8")
    ap.add_argument("--runs", type=int, default=1)
    ap.add_argument("--dds", default="fastdds", choices=["fastdds", "cyclonedds"])
    ap.add_argument("--domain-base", type=int, default=160)
    a = ap.parse_args()
    domain = a.domain_base
    header = (f"{'robots':>6} {'arrived':>8} {'contacts':>8} {'ratio p50':>9} {'ratio max':>9} {'rate min Hz':>11} "
              f"{'late p99 ms':>11} {'CPU % p50':>9} {'CPU % max':>9} {'disc p50 s':>10} {'disc max s':>10}")
    rows = []
    for n in [int(c) for c in a.counts.split(",")]:
        for _ in range(a.runs):
            res = fleet_run.run_fleet(n, domain, a.dds)
            domain += 1
            rs = res["robots"]
            missions = [r["mission"] for r in rs if r["mission"]]
            sims = [r["sim"] for r in rs if r["sim"]]
            planners = [r["planner"] for r in rs if r["planner"]]
            ratios = [m["ratio"] for m in missions if m["arrived"]]
            rows.append(
                f"{n:>6} {sum(m['arrived'] for m in missions):>5}/{n:<2} {sum(s['collisions'] for s in sims):>8} "
                f"{med(ratios):>9.2f} {max(ratios, default=float('nan')):>9.2f} "
                f"{min((s.get('loop_rate_hz', 0.0) for s in sims), default=float('nan')):>11.1f} "
                f"{med([s['jitter_p99_us'] / 1000 for s in sims]):>11.2f} "
                f"{med([p['cpu_percent'] for p in planners]):>9.1f} "
                f"{max((m['planner_cpu_percent_max'] for m in missions), default=float('nan')):>9.1f} "
                f"{med([r['discovery_s'] for r in rs]):>10.2f} "
                f"{max((r['discovery_s'] for r in rs if r['discovery_s'] is not None), default=float('nan')):>10.2f}")
            print(header if len(rows) == 1 else "", rows[-1], sep="\n" if len(rows) == 1 else "", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
