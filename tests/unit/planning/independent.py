"""Independent checks of plan executions: they read only the plan's JSON and the events.

Nothing here imports teamstudy. ``violations`` lists every constraint a complete execution breaks;
``completion_exists`` asks CP-SAT whether a partial execution can still be completed; ``apsp`` is
a plain triple-loop Floyd-Warshall.
"""

from __future__ import annotations

import itertools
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
                d[i][j] = min(d[i][j], dik + d[k][j])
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
    groups = list(by_agent.values()) + [
        [(iv[n][1], iv[n][2], n) for n in occ] for occ in plan["occupancy"]
    ]
    for group in groups:
        group = sorted(group)
        for (b1, e1, n1), (b2, e2, n2) in itertools.pairwise(group):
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


def completion_exists(plan, events, now, *, horizon=None, not_before=None, end_at_least=None):
    """CP-SAT: can the partial execution ``events`` (integer times) be completed from ``now``?

    ``not_before``: agent -> time before which it begins nothing more; ``end_at_least``:
    activity -> time before which it does not end. Returns True, False, or None if the solver
    gave no answer.
    """
    from ortools.sat.python import cp_model

    iv = intervals(events)
    acts = plan["activities"]
    agents = [a["name"] for a in plan["agents"]]
    big = int(
        sum(max(_hi(d["hi"]) if d["hi"] is not None else 0 for d in a["durations"]) for a in acts)
    )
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
    for g, t in (not_before or {}).items():
        for a in acts:
            if a["name"] not in iv and (a["name"], g) in pres:
                m.Add(s[a["name"]] >= math.ceil(t)).OnlyEnforceIf(pres[a["name"], g])
    for n, t in (end_at_least or {}).items():
        m.Add(e[n] >= math.ceil(t))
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
        for end in e.values():
            m.Add(end <= int(plan["horizon"]))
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


# --- The state's network and the idle-time bound, recomputed from their definitions -------------


def _np_apsp(w):
    import numpy as np

    d = np.array(w, dtype=float)
    for k in range(len(d)):
        d = np.minimum(d, d[:, k, None] + d[None, k, :])
    if (np.diag(d) < -1e-9).any():
        return None
    return d


def _points(plan):
    names = ["start"]
    for a in plan["activities"]:
        names += [a["name"] + ".begin", a["name"] + ".end"]
    return {n: i for i, n in enumerate(names + ["finish"])}


def state_graph(plan, events, now, assigned=None):
    """Distance graph of the plan with the events' facts and ``>= now`` (no overruns).

    ``assigned`` maps more activities to agents (their durations replace the hull).
    """
    pts = _points(plan)
    n = len(pts)
    w = [[0.0 if i == j else INF for j in range(n)] for i in range(n)]

    def edge(u, v, x):  # X_v - X_u <= x
        w[pts[u]][pts[v]] = min(w[pts[u]][pts[v]], x)

    iv = intervals(events)
    assigned = dict(assigned or {})
    for a in plan["activities"]:
        name = a["name"]
        b, e = name + ".begin", name + ".end"
        edge(b, "start", 0.0)
        edge("finish", e, 0.0)
        who = iv[name][0] if name in iv else assigned.get(name)
        durs = [d for d in a["durations"] if who is None or d["agent"] == who]
        edge(b, e, max(_hi(d["hi"]) for d in durs))
        edge(e, b, -min(d["lo"] for d in durs))
        if name in iv:
            _, tb, te = iv[name]
            edge("start", b, tb)
            edge(b, "start", -tb)
            if te is not None:
                edge("start", e, te)
                edge(e, "start", -te)
            else:
                edge(e, "start", -now)
        else:
            edge(b, "start", -now)
            edge(e, "start", -now)
    for o in plan["orderings"]:
        edge(o["after"] + ".begin", o["before"] + ".end", -o["min_gap"])
        edge(o["before"] + ".end", o["after"] + ".begin", _hi(o["max_gap"]))
    for dl in plan["deadlines"]:
        edge("start", dl["activity"] + ".end", _hi(dl["latest_end"]))
        edge(dl["activity"] + ".begin", "start", -dl["earliest_begin"])
    if plan["horizon"] is not None:
        edge("start", "finish", plan["horizon"])
    return w, pts


def human_idle(d, anchor, offset, items, finish):
    """The DP of the definition: best sum of s(i, j) over disjoint intervals [p_i, q_j]."""
    m = len(items)
    p = [anchor] + [e for _, e, _ in items]
    q = [b for b, _, _ in items] + [finish]
    his = [h for _, _, h in items]
    best = [0.0] * (m + 2)
    for j in range(1, m + 2):
        best[j] = best[j - 1]
        for i in range(j):
            sep = -d[q[j - 1]][p[i]] - (offset if i == 0 else 0.0)
            s = max(0.0, sep - sum(his[i : j - 1]))
            best[j] = max(best[j], best[i] + s)
    return best[m + 1]


def brute_force_bound(plan, events, now, *, robot, action, activity=None, wake=None):
    """min over every completion order sigma of the idle-time bound, by enumeration.

    ``action``: "begin" (robot begins ``activity`` now), "end" (robot ends ``activity`` now),
    "wait" (the robot begins nothing, or ends nothing, before ``wake``). Returns inf if no sigma.
    """
    import itertools

    iv = intervals(events)
    acts = {a["name"]: a for a in plan["activities"]}
    unbegun = [n for n in acts if n not in iv]
    humans = [a["name"] for a in plan["agents"] if a["human"]]
    seq_so_far = {}
    for name, (agent, b, _) in sorted(iv.items(), key=lambda kv: kv[1][1]):
        seq_so_far.setdefault(agent, []).append(name)
    best = INF
    for perm in itertools.permutations(unbegun):
        choices = [[d["agent"] for d in acts[n]["durations"]] for n in perm]
        for who in itertools.product(*choices):
            if action == "begin" and (not perm or perm[0] != activity or who[0] != robot):
                continue
            seqs = {g: list(s) for g, s in seq_so_far.items()}
            for n, g in zip(perm, who):
                seqs.setdefault(g, []).append(n)
            if not _rules_hold(plan, seqs):
                continue
            w, pts = state_graph(plan, events, now, dict(zip(perm, who)))

            def edge(u, v, x, w=w, pts=pts):
                w[pts[u]][pts[v]] = min(w[pts[u]][pts[v]], x)

            for g, seq in seqs.items():
                for x, y in itertools.pairwise(seq):
                    edge(y + ".begin", x + ".end", 0.0)
            for occ in plan["occupancy"]:
                order = sorted((n for n in occ if n in iv), key=lambda n: iv[n][1]) + [
                    n for n in perm if n in occ
                ]
                for x, y in itertools.pairwise(order):
                    edge(y + ".begin", x + ".end", 0.0)
            for x, y in itertools.pairwise(perm):
                edge(y + ".begin", x + ".begin", 0.0)
            if action == "begin":
                edge("start", activity + ".begin", now)
                edge(activity + ".begin", "start", -now)
            elif action == "end":
                edge("start", activity + ".end", now)
                edge(activity + ".end", "start", -now)
            elif activity is not None:  # busy robot waits
                edge(activity + ".end", "start", -wake)
            else:
                mine = [n for n, g in zip(perm, who) if g == robot]
                if mine:
                    edge(mine[0] + ".begin", "start", -wake)
            d = _np_apsp(w)
            if d is None:
                continue
            total = 0.0
            for h in humans:
                current = [n for n in seqs.get(h, []) if n in iv and iv[n][2] is None]
                anchor, offset = (pts[current[0] + ".end"], 0.0) if current else (pts["start"], now)
                items = []
                for n, g in zip(perm, who):
                    if g == h:
                        hi = next(_hi(x["hi"]) for x in acts[n]["durations"] if x["agent"] == h)
                        items.append((pts[n + ".begin"], pts[n + ".end"], hi))
                total += human_idle(d, anchor, offset, items, pts["finish"])
            best = min(best, total)
    return best


def _rules_hold(plan, seqs):
    for rule in plan["at_most"]:
        count = 0
        for n in seqs.get(rule["agent"], []):
            if n in rule["boundaries"]:
                count = 0
            if n in rule["counted"]:
                count += 1
                if count > rule["k"]:
                    return False
    return True
