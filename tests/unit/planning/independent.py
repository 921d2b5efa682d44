"""Independent checks of plan executions: they read only the plan's JSON and the events.

Nothing here imports teamstudy. ``violations`` lists every constraint a complete execution breaks;
``completion_exists`` asks CP-SAT whether a partial execution can still be completed; ``apsp`` is
a plain triple-loop Floyd-Warshall.
"""

from __future__ import annotations

import math

INF = math.inf


def _hi(x):
    return INF if x is None else float(x)


def apsp(w):
    """Floyd-Warshall, three plain loops (lists of lists); None on a negative cycle."""
    n = len(w)
    d = [row[:] for row in w]
    for k in range(n):
        for i in range(n):
            dik = d[i][k]
            if dik == INF:
                continue
            for j in range(n):
                if dik + d[k][j] < d[i][j]:
                    d[i][j] = dik + d[k][j]
    if any(d[i][i] < -1e-9 for i in range(n)):
        return None
    return d


def intervals(events):
    """activity -> (agent, begin, end or None)."""
    out = {}
    for ev in events:
        if ev["kind"] == "begin":
            out[ev["activity"]] = [ev["agent"], ev["t"], None]
        else:
            out[ev["activity"]][2] = ev["t"]
    return out


def violations(plan, events, *, eps=1e-6):
    """Every constraint of ``plan`` (JSON) that the complete execution ``events`` breaks."""
    bad = []
    iv = intervals(events)
    acts = {a["name"]: a for a in plan["activities"]}
    for name, act in acts.items():
        if name not in iv or iv[name][2] is None:
            bad.append(f"{name} not done")
            continue
        agent, b, e = iv[name]
        bounds = {d["agent"]: (d["lo"], _hi(d["hi"])) for d in act["durations"]}
        if agent not in bounds:
            bad.append(f"{name} by {agent}, who may not do it")
            continue
        lo, hi = bounds[agent]
        if not lo - eps <= e - b <= hi + eps:
            bad.append(f"{name} took {e - b}, outside [{lo}, {hi}]")
        if b < -eps:
            bad.append(f"{name} begins before the plan")
    if bad:
        return bad
    for o in plan["orderings"]:
        gap = iv[o["after"]][1] - iv[o["before"]][2]
        if not o["min_gap"] - eps <= gap <= _hi(o["max_gap"]) + eps:
            bad.append(f"ordering {o}: gap {gap}")
    for dl in plan["deadlines"]:
        _, b, e = iv[dl["activity"]]
        if e > _hi(dl["latest_end"]) + eps or b < dl["earliest_begin"] - eps:
            bad.append(f"deadline {dl}: [{b}, {e}]")
    if plan["horizon"] is not None and max(e for _, _, e in iv.values()) > plan["horizon"] + eps:
        bad.append("horizon")
    by_agent = {}
    for name, (agent, b, e) in iv.items():
        by_agent.setdefault(agent, []).append((b, e, name))
    groups = list(by_agent.values()) + [[(iv[n][1], iv[n][2], n) for n in occ] for occ in plan["occupancy"]]
    for group in groups:
        group = sorted(group)
        for (b1, e1, n1), (b2, e2, n2) in zip(group, group[1:]):
            if b2 < e1 - eps:
                bad.append(f"{n1} and {n2} overlap")
    for rule in plan["at_most"]:
        seq = sorted((b, n) for (b, e, n) in by_agent.get(rule["agent"], []))
        count = 0
        for _, n in seq:
            if n in rule["boundaries"]:
                count = 0
            if n in rule["counted"]:
                count += 1
                if count > rule["k"]:
                    bad.append(f"rule {rule} broken at {n}")
    return bad


def completion_exists(plan, events, now, *, horizon=None):
    """CP-SAT: can the partial execution ``events`` (integer times) be completed from ``now``?

    Returns True, False, or None if the solver gave no answer.
    """
    from ortools.sat.python import cp_model

    iv = intervals(events)
    acts = plan["activities"]
    agents = [a["name"] for a in plan["agents"]]
    big = int(sum(max(_hi(d["hi"]) if d["hi"] is not None else 0 for d in a["durations"]) for a in acts))
    big += int(now) + 1 + int(sum(o["min_gap"] for o in plan["orderings"]))
    for a in acts:
        for d in a["durations"]:
            if d["hi"] is None:
                big += int(d["lo"]) + 1000
    if horizon is None:
        horizon = big
    m = cp_model.CpModel()
    s, e, pres, ivs = {}, {}, {}, {}
    per_agent = {g: [] for g in agents}
    for a in acts:
        n = a["name"]
        s[n] = m.NewIntVar(0, horizon, f"s_{n}")
        e[n] = m.NewIntVar(0, horizon, f"e_{n}")
        opts = []
        for d in a["durations"]:
            g = d["agent"]
            x = m.NewBoolVar(f"x_{n}_{g}")
            pres[n, g] = x
            opts.append(x)
            lo, hi = int(d["lo"]), _hi(d["hi"])
            m.Add(e[n] - s[n] >= lo).OnlyEnforceIf(x)
            if hi < INF:
                m.Add(e[n] - s[n] <= int(hi)).OnlyEnforceIf(x)
            size = m.NewIntVar(0, horizon, f"size_{n}_{g}")
            m.Add(size == e[n] - s[n])
            itv = m.NewOptionalIntervalVar(s[n], size, e[n], x, f"iv_{n}_{g}")
            per_agent[g].append(itv)
        m.AddExactlyOne(opts)
        whole = m.NewIntervalVar(s[n], m.NewIntVar(0, horizon, f"len_{n}"), e[n], f"whole_{n}")
        ivs[n] = whole
        if n in iv:
            agent, b, end = iv[n]
            m.Add(pres[n, agent] == 1)
            m.Add(s[n] == int(b))
            if end is not None:
                m.Add(e[n] == int(end))
            else:
                m.Add(e[n] >= int(now))
        else:
            m.Add(s[n] >= int(now))
    for g, group in per_agent.items():
        m.AddNoOverlap(group)
    for occ in plan["occupancy"]:
        m.AddNoOverlap([ivs[n] for n in occ])
    for o in plan["orderings"]:
        m.Add(s[o["after"]] - e[o["before"]] >= int(o["min_gap"]))
        if o["max_gap"] is not None:
            m.Add(s[o["after"]] - e[o["before"]] <= int(o["max_gap"]))
    for dl in plan["deadlines"]:
        if dl["latest_end"] is not None:
            m.Add(e[dl["activity"]] <= int(dl["latest_end"]))
        m.Add(s[dl["activity"]] >= int(dl["earliest_begin"]))
    if plan["horizon"] is not None:
        for n in e:
            m.Add(e[n] <= int(plan["horizon"]))
    for r, rule in enumerate(plan["at_most"]):
        h = rule["agent"]
        zs_of = {}
        counted = [n for n in rule["counted"] if (n, h) in pres]
        bounds_ = [n for n in rule["boundaries"] if (n, h) in pres]
        for c in counted:
            terms = []
            for b in bounds_:
                if b == c:
                    continue
                y = m.NewBoolVar(f"y_{r}_{b}_{c}")
                m.AddImplication(y, pres[b, h])
                m.AddImplication(y, pres[c, h])
                m.Add(e[b] <= s[c]).OnlyEnforceIf(y)
                # Both by h and b not before c: then c is before b.
                m.Add(e[c] <= s[b]).OnlyEnforceIf([pres[b, h], pres[c, h], y.Not()])
                terms.append(y)
            if c in bounds_:
                terms.append(pres[c, h])
            seg = m.NewIntVar(0, len(bounds_) + 1, f"seg_{r}_{c}")
            m.Add(seg == sum(terms))
            zs = []
            for v in range(len(bounds_) + 2):
                z = m.NewBoolVar(f"z_{r}_{c}_{v}")
                m.Add(seg == v).OnlyEnforceIf(z)
                m.AddImplication(z, pres[c, h])
                zs.append(z)
            m.Add(sum(zs) == pres[c, h])
            zs_of[c] = zs
        if counted:
            for v in range(len(bounds_) + 2):
                m.Add(sum(zs_of[c][v] for c in counted) <= rule["k"])
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    solver.parameters.max_time_in_seconds = 20.0
    status = solver.Solve(m)
    if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return True
    if status == cp_model.INFEASIBLE:
        return False
    return None
