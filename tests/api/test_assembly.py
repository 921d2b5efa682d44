"""The assembly study over the participant API, on a virtual clock: whole sessions of simulated
participants in each condition, then the export, checked by a checker of its own that imports
nothing of ours (only the CSV files and the snapshot's compiled plan)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from teamstudy.services.session_view import merge_reply
from teamstudy.core.clock import VirtualClock, use_clock
from teamstudy.db.engine import session_factory
from teamstudy.services.export import export_all
from teamstudy.sim.form_answers import answer_form
from teamstudy.tasks.assembly.participant import AssemblyHuman
from tests.utils import SIM

STUDY = "chaski-teaming"


def play(client, clock: VirtualClock, condition: str, seed: int) -> dict:
    """One participant from consent to the completion code; the clock moves by the simulated
    participant's ``wait_ms`` (how a driver on a virtual clock lets time pass)."""
    view = client.post(f"/api/studies/{STUDY}/sessions",
                       json={"condition": condition, "simulated": True, "seed": seed}, headers=SIM).json()
    sid = view["session_id"]
    human = AssemblyHuman(np.random.default_rng(seed))
    rng = np.random.default_rng(seed)

    def send(event: dict) -> dict:
        r = client.post(f"/api/sessions/{sid}/events", json=event)
        return r.json()["state"] if r.status_code == 409 else merge_reply(view, r.raise_for_status().json())

    def reload() -> dict:
        return client.get(f"/api/sessions/{sid}").json()

    for _ in range(5000):
        if view["status"] == "completed":
            return view
        if view["status"] == "page":
            url = f"/api/sessions/{sid}/pages/{view['page']['index']}"
            view = client.post(url, json={"answers": answer_form(view["form"], rng, None)}).json()
        elif view["status"] == "ready":
            human.new_trial()
            view = client.post(f"/api/sessions/{sid}/trials/{view['trial']['index']}/start").json()
        else:
            view, _ = human.play_step(view, send, reload, False)
            if human.wait_ms:
                clock.advance(human.wait_ms)
                view = reload()
    raise AssertionError("the session did not finish")


def test_a_refused_end_and_a_command_over_the_api(client) -> None:
    with use_clock(VirtualClock()) as clock:
        created = client.post(f"/api/studies/{STUDY}/sessions",
                              json={"condition": "explicit", "simulated": True, "seed": 1}, headers=SIM).json()
        sid = created["session_id"]
        view = created
        while view["status"] == "page":
            view = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}",
                               json={"answers": answer_form(view["form"], np.random.default_rng(0), None)}).json()
        view = client.post(f"/api/sessions/{sid}/trials/0/start").json()
        trial = view["trial"]
        assert trial["practice"] and trial["structures_to_build"] == ["S2"] and trial["takes_commands"]
        assert trial["may_begin"] == ["build:S2:base", "fetch:pink_squares"]
        event = lambda **body: client.post(f"/api/sessions/{sid}/events", json=body)  # noqa: E731
        assert event(type="begin", step_index=0, activity="build:S2:base").status_code == 200
        r = event(type="command", step_index=1, bag="pink_squares")
        robot = r.json()["trial"]["robot"]
        assert robot["activity"] == "fetch:pink_squares" and robot["begin_ms"] == 0
        clock.advance(17_999)  # S2 base: 45 s x 0.4 = 18 s at least
        early = event(type="end", step_index=2, activity="build:S2:base")
        assert early.status_code == 409 and "takes at least 18.0 s: 18.0 s so far" in early.json()["detail"]
        clock.advance(1)
        assert event(type="end", step_index=2, activity="build:S2:base").status_code == 200
        clock.advance(robot["due_ms"])  # past the robot's end: a poll applies it
        polled = client.get(f"/api/sessions/{sid}").json()["trial"]
        assert polled["robot"] is None and polled["robot_last"]["end_ms"] == robot["due_ms"]
        assert polled["may_begin"] == ["build:S2:top"]


def _check_export(folder: Path) -> dict[str, list[float]]:
    """An independent check of every activity against the compiled plan of the snapshot: the
    agent may do it within its bounds, orderings hold, no agent overlaps itself; returns idle
    seconds by condition (test trials)."""
    (config,) = [json.loads(p.read_text()) for p in (folder / "configs").glob("*.json")]
    plans = config["config"]["compiled"]["assembly_plans"]
    trials = {(r["session_id"], r["trial_index"]): r for r in csv.DictReader(open(folder / "trials.csv"))}
    by_trial: dict[tuple[str, str], list[dict]] = {}
    for row in csv.DictReader(open(folder / "activities.csv")):
        by_trial.setdefault((row["session_id"], row["trial_index"]), []).append(row)
    idle: dict[str, list[float]] = {}
    for key, rows in by_trial.items():
        plan = plans[trials[key]["goal"]]
        bounds = {a["id"]: a["agents"] for a in plan["activities"]}
        span = {r["activity"]: (int(r["begin_t_ms"]), int(r["end_t_ms"])) for r in rows}
        assert set(span) == set(bounds)
        for r in rows:
            lo, hi = bounds[r["activity"]][r["agent"]]
            assert lo <= int(r["end_t_ms"]) - int(r["begin_t_ms"]) <= hi, r
        for o in plan["orderings"]:
            assert span[o["before"]][1] <= span[o["after"]][0], o
        for agent in ("human", "robot"):
            mine = sorted(span[r["activity"]] for r in rows if r["agent"] == agent)
            assert all(a[1] <= b[0] for a, b in zip(mine, mine[1:])), agent
        # Rule 2: a fetch of the participant's begins while no structure is under way, one per gap.
        structures = [(span[s["parts"][0]][0], span[s["parts"][-1]][1]) for s in plan["structures"]]
        gaps_used = []
        for r in rows:
            if r["agent"] == "human" and r["activity"].startswith("fetch:"):
                t0 = span[r["activity"]][0]
                assert not any(a <= t0 < b for a, b in structures), r
                gaps_used.append(sum(1 for a, b in structures if b <= t0))
        assert len(gaps_used) == len(set(gaps_used))
        human = sorted(span[r["activity"]] for r in rows if r["agent"] == "human")
        end, t, gaps = max(b for a, b in human), 0, 0
        for a, b in human:
            gaps += max(0, a - t)
            t = max(t, b)
        assert float(trials[key]["idle_s"]) == pytest.approx(gaps / 1000)
        if trials[key]["practice"] == "0":
            idle.setdefault(trials[key]["condition"], []).append(gaps / 1000)
        assert float(trials[key]["completion_s"]) == pytest.approx(end / 1000)
    return idle


def test_whole_sessions_export_activities_the_plan_allows(client, db_url, tmp_path) -> None:
    with use_clock(VirtualClock()) as clock:
        for k in range(3):
            for condition in ("explicit", "implicit"):
                assert play(client, clock, condition, seed=k)["completion_code"]
    with session_factory(db_url)() as db:
        export_all(db, tmp_path)
    idle = _check_export(tmp_path)
    assert sorted(idle) == ["explicit", "implicit"] and all(len(v) == 6 for v in idle.values())
    rows = list(csv.DictReader(open(tmp_path / "activities.csv")))
    commanded = [r for r in rows if r["agent"] == "robot" and r["condition"] == "explicit"]
    assert commanded and all(r["commanded_by"] == "participant" for r in commanded)
    gaps = list(csv.DictReader(open(tmp_path / "idle.csv")))
    trials = list(csv.DictReader(open(tmp_path / "trials.csv")))
    for t in trials:
        mine = [g for g in gaps if (g["session_id"], g["trial_index"]) == (t["session_id"], t["trial_index"])]
        assert sum(int(g["idle_ms"]) for g in mine) / 1000 == pytest.approx(float(t["idle_s"]))
