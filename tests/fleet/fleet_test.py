"""fleet.four_robots: four robots on crossing routes in one world, on two cores.

Each robot has its own namespace with simulator, mapping, localization, planner and mission, all on one
domain, launched from deploy/fleet.yaml with a robot count. The simulators share the world, so each robot's
laser sees the others and its planner avoids them through mapping's updates. Every robot must reach its goal,
none may touch a wall or another robot, every planner must stay within its growth budget, and no topic may
cross from one namespace into another: each planner hears one goal, its own, and each simulator follows one
planner and ignores no other's trajectories.
"""
import json
import sys

import fleet_run

GOALS = [(18.0, 10.0), (18.0, 2.0), (2.0, 6.0), (10.0, 10.8)]


def main():
    res = fleet_run.run_fleet(4, domain=156, timeout_s=240)
    failures = []
    for k, r in enumerate(res["robots"]):
        m, s, p, c = r["mission"], r["sim"], r["planner"], r["controller"]
        print(r["name"], json.dumps({"mission": m, "sim": s, "controller": c, "planner": p,
                                     "discovery_s": r["discovery_s"], "map_updates": r["map_updates"]})[:1500])
        if m is None or s is None or p is None or c is None:
            failures.append(f"{r['name']}: a summary is missing")
            continue
        if not m["arrived"]:
            failures.append(f"{r['name']}: did not arrive: {m['outcome']}")
        if m["collisions"] != 0 or s["collisions"] != 0:
            failures.append(f"{r['name']}: {s['collisions']} collisions")
        # Another planner's samples are what the binding ignores. (Refusals are not: a robot held by its
        # collision monitor for another robot falls behind its plan, and refuses the plan's next trajectories
        # as too far from it until the planner plans again from rest; that is the robot keeping safe.)
        if c["ignored_trajectories"] != 0:
            failures.append(f"{r['name']}: trajectories of another planner reached it ({c['ignored_trajectories']} "
                            f"ignored)")
        goals = r["goal_requests"]
        want = "({:.2f}, {:.2f})".format(*GOALS[k])
        if len(goals) != 1 or want not in goals[0]:
            failures.append(f"{r['name']}: its planner heard goals {goals}, not just its own {want}")
        # The growth budget of the node set (plan_fraction 0.15 of a 100 ms cycle), as the status reports it,
        # and the CPU the planner used: all its work per cycle, under half a core at its busiest second.
        if abs(m["planner_growth_budget_s"] - 0.015) > 1e-6:
            failures.append(f"{r['name']}: growth budget {m['planner_growth_budget_s']} s, not 0.015 s")
        if not 0.0 < m["planner_cpu_percent_max"] <= 50.0:
            failures.append(f"{r['name']}: planner CPU {m['planner_cpu_percent_max']} % at most")
        if r["map_updates"] == 0:
            failures.append(f"{r['name']}: its planner never got a map update: it never saw another robot")
    if res["exit_code"] != 0:
        failures.append(f"the launcher exited with {res['exit_code']}")
    if failures:
        sys.stderr.write(res["log"][-30000:] + "\n")
        for f in failures:
            print("FAIL:", f)
        return 1
    print(f"four robots arrived in {res['wall_s']:.1f} s, no contact")
    return 0


if __name__ == "__main__":
    sys.exit(main())
