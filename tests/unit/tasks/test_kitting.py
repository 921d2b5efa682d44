"""The kitting task's pieces, on hand-computed cases: the manipulation rules, the problem built
from the training round, the simulated participant's planning-fallacy allocation, and the
co-leader re-sequencing for a participant who runs late (the adapter alone, on a fake clock)."""

from __future__ import annotations

from pathlib import Path

import pytest

from teamstudy.study.loader import load_study
from teamstudy.study.runtime import StudyRuntime
from teamstudy.tasks.kitting.participant import greedy_allocation
from teamstudy.tasks.kitting.problem import kitting_problem, training_durations
from teamstudy.tasks.kitting.rules import can_do, manipulation_refusal, manipulations, manipulations_done
from teamstudy.tasks.kitting.task import KittingTask
from teamstudy.tasks.play import EventConflict, TrialPlay
from teamstudy.tasks.kitting.events import BeginSubtaskEvent, EndSubtaskEvent, ManipulateEvent

STUDY = Path(__file__).parents[3] / "studies" / "tercio-authority.yaml"
FETCH = manipulations("fetch", ["p1", "p2"], ["a"])


@pytest.mark.parametrize("done, what, refused, invalid", [
    ([], "walk", None, False),
    ([], "check:p1", "walk to the station first", False),
    (["walk"], "carry", "check every part", False),
    (["walk", "check:p2"], "check:p1", None, False),            # checks in any order
    (["walk", "check:p2", "check:p1"], "carry", None, False),
    (["walk"], "walk", "already done", False),                  # idempotent by content: a repeat is a conflict
    (["walk"], "check:p3", "is not a manipulation", True),      # not this kit's part: invalid
    (["walk"], "place:a", "is not a manipulation", True),
])
def test_fetch_manipulations(done, what, refused, invalid) -> None:
    assert FETCH == ("walk", "check:p1", "check:p2", "carry")
    r = manipulation_refusal(FETCH, done, what)
    if refused is None:
        assert r is None
    else:
        assert r is not None and refused in str(r) and r.invalid is invalid


def test_build_manipulations_in_any_order_and_capabilities() -> None:
    build = manipulations("build", ["p1"], ["a", "b", "c"])
    assert build == ("place:a", "place:b", "place:c")
    assert manipulation_refusal(build, ["place:c"], "place:a") is None
    assert not manipulations_done(build, ["place:c", "place:a"])
    assert manipulations_done(build, ["place:c", "place:a", "place:b"])
    assert can_do("co-leader", "k1.fetch") and not can_do("co-leader", "k1.build")
    assert can_do("subject", "k1.build") and can_do("assistant", "k1.build") and not can_do("robot", "k1.fetch")


def test_the_problem_from_the_training_round() -> None:
    task = KittingTask.from_params({"time_scale": 0.15})
    earlier = [{"goal": "assembly", "state": {"done": True, "runs": {}}},
               {"goal": "training", "state": {"done": True, "runs": {
                   "k1.fetch": {"agent": "subject", "begin_ms": 1000, "end_ms": 11000},
                   "k1.build": {"agent": "subject", "begin_ms": 12000, "end_ms": 28000}}}}]
    measured = training_durations(earlier)
    assert measured == {"k1.fetch": 10.0, "k1.build": 16.0}
    p = kitting_problem(task, measured)
    a, j = p.agent_index, p.subtask_index
    assert (p.expected[a["subject"], j["k1.fetch"]], p.lower[a["subject"], j["k1.fetch"]],
            p.upper[a["subject"], j["k1.fetch"]]) == (10.0, 7.5, 15.0)           # 25% faster; x 1.5
    assert p.expected[a["subject"], j["k1.build"]] == 16.0
    # Not measured: the default x time_scale (70 s x 0.15).
    assert p.expected[a["subject"], j["k2.fetch"]] == pytest.approx(10.5)
    assert p.expected[a["co-leader"], j["k1.fetch"]] == pytest.approx(18.0)      # the paper's 120 s x 0.15
    assert (p.lower[a["co-leader"], j["k1.fetch"]], p.upper[a["co-leader"], j["k1.fetch"]]) == \
        pytest.approx((16.5, 20.25))
    assert not p.capable[a["co-leader"], j["k1.build"]]
    assert p.expected[a["assistant"], j["k1.build"]] == pytest.approx(12.75)
    assert list(p.deadline) == pytest.approx([90.0] * 8)                        # D = 600 s x 0.15
    assert [(x.before, x.after) for x in p.precedences] == [("k3.build", "k4.fetch")]
    assert [s.kits for s in p.stations] == [("k1", "k2", "k3", "k4"), ("k5", "k6", "k7", "k8")]
    assert training_durations(earlier[:1]) is None


def test_the_planning_fallacy_takes_the_kit_a_fair_estimate_leaves() -> None:
    expected = {"k1.fetch": {"subject": 10.0, "co-leader": 18.0, "assistant": 9.0},
                "k1.build": {"subject": 14.0, "assistant": 12.75}}
    stations = {"k1.fetch": "inspect_1"}
    # Believing they take 0.6 x: fetch 6 s (the assistant's 9), then the build 6 + 8.4 = 14.4 s,
    # before the assistant's 6 + 12.75 = 18.75.
    assert greedy_allocation(expected, stations, 0.6) == {"k1.fetch": "subject", "k1.build": "subject"}
    # A fair estimate: the assistant's 9 s fetch, then its build ends at 21.75 s, the
    # participant's at 9 + 14 = 23.
    assert greedy_allocation(expected, stations, 1.0) == {"k1.fetch": "assistant", "k1.build": "assistant"}


def _play(runtime: StudyRuntime, clock: list[int]) -> TrialPlay:
    return TrialPlay(goal="training", condition="manual", practice=True, simulated=True, state=None,
                     next_step=0, belief=None, started_ms=0, now_ms=lambda: clock[0], history=lambda: [])


def test_a_late_participant_makes_the_co_leader_resequence() -> None:
    runtime = StudyRuntime(load_study(STUDY), None)
    adapter, clock = runtime.adapter, [0]
    play = _play(runtime, clock)
    adapter.begin(play)
    view = adapter.trial_view(play, active=True)
    assert view["phase"] == "dispatch" and view["mine"]["next"] == "k1.fetch" and view["mine"]["next_due_ms"] == 0
    adapter.apply(play, BeginSubtaskEvent(type="begin_subtask", step_index=0, subtask="k1.fetch"))
    for what in ("walk", "check:p1", "check:p2", "check:p3", "carry"):
        adapter.apply(play, ManipulateEvent(type="manipulate", step_index=1, subtask="k1.fetch", what=what))
    # The default fetch is 70 s x 0.15 = 10.5 s expected, 105 x 0.15 = 15.75 s at most: its end's
    # window closes at 15 750 ms; a poll at 15 751 ms finds it closed, and the co-leader
    # re-sequences with k1.fetch running past its upper bound.
    clock[0] = 15_750
    assert not adapter.advance(play) and play.state["resequences"] == 0
    clock[0] = 15_751
    adapter.advance(play)
    rows = [r for r in play.steps if r.action == "resequence"]
    assert len(rows) == 1 and rows[0].t_ms == 15_751 and rows[0].actor == "co-leader"
    plan = rows[0].decision["plan"]
    assert plan["open_upper"] == ["k1.fetch"] and plan["fixed"] == {"k1.fetch:start": 0.0}
    assert plan["not_before"] == pytest.approx(15.751)
    assert plan["agent_orders"]["subject"][:2] == ["k1.fetch", "k1.build"]
    # It ends at 40 s: k1.build is due at once, expected 95 x 0.15 = 14.25 s, within kit 1's
    # D = 90 s of its fetch's start (no deadline dropped).
    clock[0] = 40_000
    adapter.apply(play, EndSubtaskEvent(type="end_subtask", step_index=1, subtask="k1.fetch"))
    view = adapter.trial_view(play, active=True)
    row = next(r for r in view["subtasks"] if r["subtask"] == "k1.build")
    assert row["status"] == "due" and view["message"].startswith("Please build Kit 1")
    assert play.state["plan"]["dropped_deadlines"] == []
    with pytest.raises(EventConflict):
        adapter.apply(play, BeginSubtaskEvent(type="begin_subtask", step_index=2, subtask="k2.fetch"))
    m = adapter.measures(play)
    assert m["resequences"] == 1 and m["status"] == "failed"
