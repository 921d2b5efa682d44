"""Partial executions rebuilt from events: facts, rules, occupancy, overruns."""

import json

import pytest
from teamstudy.planning.compiled_plan import compile_plan
from teamstudy.planning.errors import IllegalUpdate
from teamstudy.planning.execution import Event, rebuild
from teamstudy.planning.paper_plan import paper_plan
from teamstudy.planning.plan import Activity, Agent, Duration, EqualPartnersPlan, Occupancy

H, R = "human", "robot"


def test_event_json_round_trip() -> None:
    ev = Event(12.5, H, "s1_base", "begin")
    assert Event.from_json(json.loads(json.dumps(ev.to_json()))) == ev
    with pytest.raises(IllegalUpdate):
        Event.from_json({"t": 0, "agent": H, "activity": "x", "kind": "pause"})


def test_rebuild_by_hand() -> None:
    c = compile_plan(paper_plan())
    events = [
        Event(0, H, "s1_base", "begin"),
        Event(0, R, "bag_blue_squares", "begin"),
        Event(50, H, "s1_base", "end"),
    ]
    state = rebuild(c, events, 60.0)
    assert state.in_progress(c.agent_index(R)) == c.activity_index("bag_blue_squares")
    assert state.in_progress(c.agent_index(H)) == -1
    # The robot's bag ends in [65, 120]; S1 middle (after it) begins no earlier than 65.
    assert state.window(c.points.index("bag_blue_squares.end")) == (65.0, 120.0)
    assert state.window(c.points.index("s1_middle.begin"))[0] == 65.0
    assert state.window(c.points.index("s1_base.end")) == (50.0, 50.0)
    assert not state.finished and len(state.unbegun) == 12


def test_rule_2_is_enforced_on_updates() -> None:
    c = compile_plan(paper_plan())
    events = [
        Event(0, H, "bag_blue_squares", "begin"),
        Event(15, H, "bag_blue_squares", "end"),
        Event(15, H, "bag_green_rectangles", "begin"),
    ]
    with pytest.raises(IllegalUpdate, match="rule"):
        rebuild(c, events, 15.0)


def test_occupancy_sets_are_enforced_on_updates() -> None:
    plan = EqualPartnersPlan(
        agents=(Agent(H, True), Agent(R)),
        activities=(Activity("A", (Duration(H, 1, 5),)), Activity("B", (Duration(R, 1, 5),))),
        occupancy=(Occupancy(("A", "B")),),
    )
    c = compile_plan(plan)
    with pytest.raises(IllegalUpdate, match="overlaps"):
        rebuild(c, [Event(0, H, "A", "begin"), Event(1, R, "B", "begin")], 1.0)
    state = rebuild(
        c, [Event(0, H, "A", "begin"), Event(2, H, "A", "end"), Event(2, R, "B", "begin")], 2.0
    )
    assert state.window(c.points.index("B.end")) == (3.0, 7.0)


def test_overruns_are_relaxed_and_listed() -> None:
    c = compile_plan(paper_plan())
    with pytest.raises(IllegalUpdate, match="s1_top has not ended"):  # rule 4
        rebuild(c, [Event(0, H, "s3_base", "begin")], 10.0)
    assert rebuild(c, [Event(0, H, "s1_base", "begin")], 70.0).relaxed == ()  # within 45..80
    state = rebuild(c, [Event(0, H, "s1_base", "begin")], 100.0)  # planned 45..80
    assert state.relaxed == (
        {"activity": "s1_base", "bound": "upper", "planned": [45.0, 80.0], "running_for": 100.0},
    )
    assert state.window(c.points.index("s1_base.end"))[0] == 100.0
    state = rebuild(c, [Event(0, H, "s1_base", "begin"), Event(30, H, "s1_base", "end")], 30.0)
    assert state.relaxed[0]["bound"] == "lower" and state.relaxed[0]["realised"] == 30.0
