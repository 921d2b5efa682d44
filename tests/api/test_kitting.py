"""The Tercio study over the participant API, on a virtual clock (sqlite and postgresql): hostile
inputs are refused with a 4xx and change nothing; a whole session (training, manual, semi,
autonomous) plays to the completion code; its export agrees with what was played."""

from __future__ import annotations

import csv
from pathlib import Path
from unittest import mock

import numpy as np

from teamstudy.services.session_view import merge_reply
from teamstudy.agents.tercio.co_leader import TercioCoLeader
from teamstudy.core.clock import VirtualClock, use_clock
from teamstudy.db.engine import session_factory
from teamstudy.planning.tercio import NoSchedulableAllocation
from teamstudy.services.export import export_all
from teamstudy.sim.form_answers import answer_form
from teamstudy.tasks.kitting.participant import KittingParticipant
from tests.utils import SIM

STUDY = "tercio-authority"
KITS = [f"k{i}" for i in range(1, 9)]
SUBTASKS = [f"{k}.{kind}" for k in KITS for kind in ("fetch", "build")]


def _stable(view: dict) -> dict:
    """What a refused event must not change: the trial without its clock."""
    return {k: v for k, v in view["trial"].items() if k not in ("now_ms", "next_due_ms", "message")}


class Session:
    def __init__(self, client, clock: VirtualClock, condition: str, seed: int) -> None:
        self.client, self.clock = client, clock
        self.view = client.post(f"/api/studies/{STUDY}/sessions",
                                json={"condition": condition, "simulated": True, "seed": seed}, headers=SIM).json()
        self.sid = self.view["session_id"]
        self.rng = np.random.default_rng(seed)

    def event(self, **body):  # type: ignore[no-untyped-def]
        return self.client.post(f"/api/sessions/{self.sid}/events", json=body)

    def reload(self) -> dict:
        self.view = self.client.get(f"/api/sessions/{self.sid}").json()
        return self.view

    def forms_until_a_trial(self) -> dict:
        while self.view["status"] == "page":
            url = f"/api/sessions/{self.sid}/pages/{self.view['page']['index']}"
            self.view = self.client.post(url, json={"answers": answer_form(self.view["form"], self.rng, None)}).json()
        if self.view["status"] == "ready":
            self.view = self.client.post(f"/api/sessions/{self.sid}/trials/{self.view['trial']['index']}/start").json()
        return self.view

    def refused(self, status: int, **body) -> str:  # type: ignore[no-untyped-def]
        before = _stable(self.reload())
        r = self.event(**body)
        assert r.status_code == status, (body, r.status_code, r.text)
        assert _stable(self.reload()) == before, body
        return str(r.json()["detail"])


def test_hostile_inputs_are_refused_and_change_nothing(client) -> None:
    with use_clock(VirtualClock()) as clock:
        s = Session(client, clock, "manual", seed=3)
        view = s.forms_until_a_trial()
        trial = view["trial"]
        assert view["task"]["type"] == "kitting-v1"
        assert trial["authority"] == "training" and trial["phase"] == "dispatch" and trial["practice"]
        assert {r["agent"] for r in trial["subtasks"]} == {"subject"}
        assert [r["subtask"] for r in trial["subtasks"] if r["status"] == "due"] == ["k1.fetch"]
        assert view["task"]["agents"][1]["name"] == "co-leader"
        assert view["task"]["agents"][1]["label"] in ("Robot co-leader", "Human co-leader")  # the level's wording
        # Training: nothing to allocate; k2.fetch is not due (kit by kit); k9 does not exist.
        assert "nothing to allocate" in s.refused(409, type="allocate", step_index=0, assignment={})
        assert "not due" in s.refused(409, type="begin_subtask", step_index=0, subtask="k2.fetch")
        s.refused(422, type="begin_subtask", step_index=0, subtask="k9.fetch")
        s.refused(422, type="begin_subtask", step_index=0, subtask="K1.fetch; drop table")
        assert s.event(type="begin_subtask", step_index=0, subtask="k1.fetch").status_code == 200
        # A replayed begin (its step is taken), another begin while one runs.
        assert "expected step 1" in s.refused(409, type="begin_subtask", step_index=0, subtask="k1.fetch")
        s.refused(409, type="begin_subtask", step_index=1, subtask="k1.fetch")
        # The end before its manipulations; manipulations out of order, unknown, repeated.
        assert "walk" in s.refused(409, type="end_subtask", step_index=1, subtask="k1.fetch")
        assert "walk to the station first" in s.refused(409, type="manipulate", step_index=1, subtask="k1.fetch",
                                                         what="check:p1")
        s.refused(422, type="manipulate", step_index=1, subtask="k1.fetch", what="check:p9")
        s.refused(422, type="manipulate", step_index=1, subtask="k1.fetch", what="place:a")
        s.refused(409, type="manipulate", step_index=1, subtask="k2.fetch", what="walk")
        clock.advance(1500)
        assert s.event(type="manipulate", step_index=1, subtask="k1.fetch", what="walk").status_code == 200
        assert "already done" in s.refused(409, type="manipulate", step_index=1, subtask="k1.fetch", what="walk")
        for what in ("check:p1", "check:p2", "check:p3"):
            clock.advance(1500)
            assert s.event(type="manipulate", step_index=1, subtask="k1.fetch", what=what).status_code == 200
        assert s.reload()["trial"]["positions"]["subject"] == "inspect_1"
        assert "check every part" not in s.refused(409, type="end_subtask", step_index=1, subtask="k1.fetch")
        clock.advance(1500)
        assert s.event(type="manipulate", step_index=1, subtask="k1.fetch", what="carry").status_code == 200
        mine = s.reload()["trial"]["mine"]
        assert mine == {"current": "k1.fetch", "done": ["walk", "check:p1", "check:p2", "check:p3", "carry"],
                        "next": "k1.build", "next_due_ms": mine["next_due_ms"]}
        r = s.event(type="end_subtask", step_index=1, subtask="k1.fetch")
        assert r.status_code == 200
        row = next(x for x in r.json()["trial"]["subtasks"] if x["subtask"] == "k1.fetch")
        assert row["status"] == "done" and row["end_ms"] - row["begin_ms"] == 7500
        assert "already" not in s.refused(409, type="end_subtask", step_index=2, subtask="k1.fetch")


def play_session(client, clock: VirtualClock, condition: str, seed: int, hostile: bool = True) -> tuple[str, dict]:
    """One participant from consent to the completion code (the simulated participant's model);
    before the manual allocation, hostile allocations are sent and must change nothing."""
    s = Session(client, clock, condition, seed)
    human = KittingParticipant(np.random.default_rng(seed))
    checked: set[str] = set()

    def send(event: dict) -> dict:
        r = s.event(**event)
        return r.json()["state"] if r.status_code == 409 else merge_reply(s.view, r.raise_for_status().json())

    for _ in range(20000):
        view = s.view
        if view["status"] == "completed":
            return s.sid, view
        if view["status"] in ("page", "ready"):
            human.new_trial()
            s.forms_until_a_trial()
            continue
        trial = view["trial"]
        if hostile and trial["phase"] == "allocate" and trial["authority"] not in checked:
            checked.add(trial["authority"])
            step = trial["step_index"]
            if trial["authority"] == "manual":
                everything = {x: "assistant" for x in SUBTASKS}
                assert "only fetches" in s.refused(422, type="allocate", step_index=step,
                                                   assignment={**everything, "k1.build": "co-leader"})
                assert "left" in s.refused(422, type="allocate", step_index=step, assignment={"k1.fetch": "subject"})
                oversized = {**everything, **{f"z{i}.fetch": "subject" for i in range(20)}}
                s.refused(422, type="allocate", step_index=step, assignment=oversized)
                s.refused(422, type="allocate", step_index=step, assignment={**everything, "k1.fetch": "robot"})
                # Choices Tercio cannot schedule within the deadlines: a choice to make again.
                with mock.patch.object(TercioCoLeader, "allocate", side_effect=NoSchedulableAllocation(1)):
                    assert "cannot schedule these choices" in s.refused(422, type="allocate", step_index=step,
                                                                        assignment=everything)
            else:
                assert "your own" in s.refused(422, type="allocate", step_index=step,
                                               assignment={"k1.fetch": "co-leader"})
            s.refused(409, type="begin_subtask", step_index=step, subtask="k1.fetch")
            s.refused(409, type="allocate", step_index=step + 1, assignment={})
        s.view, _ = human.play_step(view, send, s.reload, False)
        if human.wait_ms:
            clock.advance(human.wait_ms)
            s.reload()
    raise AssertionError("the session did not finish")


def _rows(folder: Path, name: str) -> list[dict]:
    return list(csv.DictReader(open(folder / name)))


def test_a_whole_session_plays_and_its_export_agrees(client, db_url, tmp_path) -> None:
    with use_clock(VirtualClock()) as clock:
        sid, final = play_session(client, clock, "manual", seed=5)
    assert final["completion_code"]
    with session_factory(db_url)() as db:
        export_all(db, tmp_path)
    trials = [t for t in _rows(tmp_path, "trials.csv") if t["session_id"] == sid]
    assert [(t["goal"], t["authority"]) for t in trials] == [
        ("training", "training"), ("assembly", "manual"), ("assembly", "semi"), ("assembly", "autonomous")]
    subtasks = [r for r in _rows(tmp_path, "subtasks.csv") if r["session_id"] == sid]
    assert len(subtasks) == 4 * 16
    for t in trials:
        mine = [r for r in subtasks if r["trial_index"] == t["trial_index"]]
        assert sorted(r["subtask"] for r in mine) == sorted(SUBTASKS)
        begins, ends = [float(r["begin_s"]) for r in mine], [float(r["end_s"]) for r in mine]
        assert float(t["assembly_s"]) == round(max(ends) - min(begins), 3) or \
            abs(float(t["assembly_s"]) - (max(ends) - min(begins))) < 1e-6
        share = sum(1 for r in mine if r["agent"] == "subject")
        assert int(t["subject_subtasks"]) == share
        fetched = [r for r in mine if r["agent"] == "co-leader"]
        assert all(r["kind"] == "fetch" for r in fetched)
        builders = {r["kit"]: r["agent"] for r in mine if r["kind"] == "build"}
        assert int(t["co_leader_fetches_subject"]) == sum(1 for r in fetched if builders[r["kit"]] == "subject")
        assert int(t["co_leader_fetches_assistant"]) == sum(1 for r in fetched if builders[r["kit"]] == "assistant")
        chosen = {r["chosen_by"] for r in mine}
        expect = {"training": {"training"}, "manual": {"participant"}, "autonomous": {"co-leader"},
                  "semi": {"participant", "co-leader"}}[t["authority"]]
        assert chosen <= expect and (t["authority"] != "manual" or chosen == expect)
        if t["authority"] in ("manual", "semi"):
            assert float(t["screen_s"]) > 0
            assert float(t["rescheduling_s"]) == float(t["screen_s"]) + float(t["solver_s"])
        else:
            assert t["screen_s"] == "" and float(t["rescheduling_s"]) == float(t["solver_s"])
    # The manual trial's allocation screen: manual 35-55 s in the model (the time to the allocate event).
    manual = next(t for t in trials if t["authority"] == "manual")
    assert 35 <= float(manual["screen_s"]) <= 56
    schedules = [r for r in _rows(tmp_path, "schedules.csv") if r["session_id"] == sid]
    assert [r["kind"] for r in schedules if r["schedule_index"] == "0"] == ["schedule"] * 4
    auto = next(r for r in schedules if r["authority"] == "autonomous")
    assert int(auto["iterations"]) >= 1
