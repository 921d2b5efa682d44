"""The timeline hook of timed tasks (tasks/play.py, ``advance``): the teammate's events that fell
due are applied, in time order and at their own times, on whichever request of the session comes
next, and kept even when that request is refused.

A fake timed task: the navigation adapter with a timeline of three robot events at 1, 2 and 5 s
after the trial's start, the last of which ends the trial.
"""

from __future__ import annotations

import pytest
from sqlalchemy import select

from teamstudy.core.clock import VirtualClock, use_clock
from teamstudy.db.engine import session_factory
from teamstudy.db.models import Step, Trial
from teamstudy.tasks.play import StepRecord
from tests.utils import SIM, to_trials

DUE = (1000, 2000, 5000)


class Timed:
    """The navigation adapter, with a timeline."""

    def __init__(self, inner):
        self.inner = inner

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def advance(self, play):
        state = dict(play.state or {})
        done = int(state.get("timeline", 0))
        now = play.now_ms() - play.started_ms
        while done < len(DUE) and DUE[done] <= now:
            play.steps.append(StepRecord(play.next_step, "robot", {}, f"tick{done}", {}, 0.0, t_ms=DUE[done]))
            play.next_step += 1
            done += 1
        play.state = {**state, "timeline": done, "terminated": done == len(DUE)}
        return done == len(DUE)

    def measures(self, play):
        return {**self.inner.measures(play), "ended_ms": play.started_ms + DUE[-1]}


@pytest.fixture
def clock(client, catalog):
    runtime = catalog.runtime_for_loaded("tasc-nav1")
    original, runtime.adapter = runtime.adapter, Timed(runtime.adapter)
    try:
        with use_clock(VirtualClock()) as virtual:
            yield virtual
    finally:
        runtime.adapter = original


def _start(client) -> str:
    created = client.post("/api/studies/tasc-nav1/sessions", json={"simulated": True, "seed": 1}, headers=SIM).json()
    sid = to_trials(client, created)["session_id"]
    assert client.post(f"/api/sessions/{sid}/trials/0/start").status_code == 200
    return sid


def _ticks(db_url: str, sid: str) -> list[tuple[str, int]]:
    with session_factory(db_url)() as db:
        return [(s.action, s.t_ms) for s in db.scalars(
            select(Step).where(Step.session_id == sid, Step.action.like("tick%")).order_by(Step.id))]


def test_what_fell_due_is_applied_at_its_own_time_and_the_trial_ends_when_it_did(client, db_url, clock) -> None:
    sid = _start(client)
    clock.advance(1500)
    client.get(f"/api/sessions/{sid}")  # a page's poll
    assert _ticks(db_url, sid) == [("tick0", 1000)]
    clock.advance(7000)  # the last event fell due at 5 s; the next poll comes at 8.5 s
    view = client.get(f"/api/sessions/{sid}").json()
    assert _ticks(db_url, sid) == [("tick0", 1000), ("tick1", 2000), ("tick2", 5000)]
    assert view["previous_trial"]["index"] == 0 and view["previous_trial"]["status"] in ("succeeded", "failed")
    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        assert trial.task_time_ms == 5000  # when it ended on its timeline, not when it was polled


def test_a_refused_event_keeps_what_fell_due_and_shows_what_is_stored(client, db_url, clock) -> None:
    sid = _start(client)
    clock.advance(1500)
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 999, "action": "N"})
    assert r.status_code == 409
    assert _ticks(db_url, sid) == [("tick0", 1000)]
    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        assert r.json()["state"]["trial"]["step_index"] == trial.next_step
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 0, "action": "jump"})
    assert r.status_code in (409, 422) and _ticks(db_url, sid) == [("tick0", 1000)]
