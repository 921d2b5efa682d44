"""Every executed schedule of a small simulation of the Tercio study, checked against eqs. 1-11 by
a checker of its own: it imports nothing of ours and reads only the exported CSV rows.

The simulation (two simulated participants, through the HTTP API on a virtual clock) and the
export are ours; ``check_trial`` is not: it knows the paper's problem (section 4.4) and the
study's time_scale, and nothing else."""

from __future__ import annotations

import csv
from collections import defaultdict

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.services.export import export_all
from teamstudy.sim.runner import simulate

# --- the independent checker: the paper's problem, the study's scale --------------------------
SCALE = 0.15                                       # studies/tercio-authority.yaml time_scale
KITS = [f"k{i}" for i in range(1, 9)]               # 8 tasks of a fetch and a build (eqs. 1-5)
STATION = {k: "inspect_1" if int(k[1:]) <= 4 else "inspect_2" for k in KITS}  # kits 1-4 / 5-8 (eq. 10)
D = 600 * SCALE                                     # eq. 9: 10 minutes from a fetch's start to its build's end
CAN = {"subject": {"fetch", "build"}, "co-leader": {"fetch"}, "assistant": {"fetch", "build"}}
# The simulated teammates' bounds (plan s x time_scale): co-leader fetch 110-135, assistant
# fetch 54-66 and build 76.5-93.5 (the paper instance's).
BOUNDS = {("co-leader", "fetch"): (110 * SCALE, 135 * SCALE), ("assistant", "fetch"): (54 * SCALE, 66 * SCALE),
          ("assistant", "build"): (76.5 * SCALE, 93.5 * SCALE)}
EPS = 0.0015                                        # times are exported to the ms


def _overlaps(spans: list[tuple[float, float]]) -> bool:
    spans = sorted(spans)
    return any(b[0] < a[1] - EPS for a, b in zip(spans, spans[1:]))


def check_trial(rows: list[dict], training: bool) -> dict[str, int]:
    """Raise AssertionError where the trial's rows break eqs. 1-11; returns counts."""
    by = {r["subtask"]: r for r in rows}
    assert sorted(by) == sorted(f"{k}.{kind}" for k in KITS for kind in ("fetch", "build")), sorted(by)
    span = {s: (float(r["begin_s"]), float(r["end_s"])) for s, r in by.items()}
    for s, r in by.items():
        assert span[s][0] <= span[s][1] + EPS, r
        assert r["kind"] in CAN[r["agent"]], r                                       # capabilities
        assert not training or r["agent"] == "subject", r
        bounds = BOUNDS.get((r["agent"], r["kind"]))
        if bounds is not None:
            took = span[s][1] - span[s][0]
            assert bounds[0] - EPS <= took <= bounds[1] + EPS, (r, took)
    for agent in CAN:                                                                # eqs. 6-7
        assert not _overlaps([span[s] for s, r in by.items() if r["agent"] == agent]), agent
    for station in ("inspect_1", "inspect_2"):                                       # eq. 10
        fetches = [s for s in by if s.endswith(".fetch") and STATION[s.split(".")[0]] == station]
        assert all(by[s]["station"] == station for s in fetches)
        assert not _overlaps([span[s] for s in fetches]), station
    dropped = 0
    for k in KITS:
        fetch, build = span[f"{k}.fetch"], span[f"{k}.build"]
        assert build[0] >= fetch[1] - EPS, k                                          # eq. 8
        if by[f"{k}.build"]["deadline_s"] == "":
            dropped += 1                          # a re-sequence dropped it: the kit may be late
        else:
            assert abs(float(by[f"{k}.build"]["deadline_s"]) - D) < 1e-9
            assert build[1] - fetch[0] <= D + EPS, k                                   # eq. 9
    assert span["k4.fetch"][0] >= span["k3.build"][1] - EPS                           # eq. 11
    return {"dropped_deadlines": dropped}


# --- the test -------------------------------------------------------------------------------------

def test_every_simulated_schedule_meets_eqs_1_to_11(tmp_path) -> None:
    db = f"sqlite:///{tmp_path / 'tercio.db'}"
    summary = simulate(REPO_ROOT / "studies" / "tercio-authority.yaml", participants=2, seed=11,
                       database_url=db)
    assert len(summary.sessions) == 2
    with session_factory(db)() as s:
        export_all(s, tmp_path / "out")
    trials = {(r["session_id"], r["trial_index"]): r for r in csv.DictReader(open(tmp_path / "out" / "trials.csv"))}
    rows: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in csv.DictReader(open(tmp_path / "out" / "subtasks.csv")):
        rows[(r["session_id"], r["trial_index"])].append(r)
    assert set(rows) == set(trials) and len(rows) == 2 * 4
    dropped = 0
    for key, mine in rows.items():
        t = trials[key]
        assert t["status"] == "succeeded"
        dropped += check_trial(mine, training=t["goal"] == "training")["dropped_deadlines"]
        ends = [float(r["end_s"]) for r in mine]
        begins = [float(r["begin_s"]) for r in mine]
        assert abs(float(t["assembly_s"]) - (max(ends) - min(begins))) < EPS
    # Deadlines are dropped only by re-sequences; the simulated participants act within their
    # bounds, so most kits keep theirs.
    assert dropped <= len(rows) * 8 // 4
