"""The tower API: presses begin time steps, drops end them; the server owns the meter."""

from __future__ import annotations

import pytest
from sqlalchemy import select
from sqlalchemy.orm.attributes import flag_modified

from teamstudy.core.clock import VirtualClock, use_clock
from teamstudy.db.engine import session_factory
from teamstudy.db.models import Trial
from tests.utils import SIM, steps_of, to_trials

RATE = 8.2  # studies/tasc-tower.yaml


def start(client, simulated=True, condition="value"):
    created = client.post("/api/studies/tasc-tower/sessions",
                          json={"condition": condition, "simulated": simulated, "seed": 1}, headers=SIM).json()
    sid = to_trials(client, created)["session_id"]
    view = client.post(f"/api/sessions/{sid}/trials/0/start").json()
    assert view["trial"]["practice"] is True and view["trial"]["state"]["storage"] == list(range(7))
    return sid, view


def edit_trial(db_url, sid, **changes):
    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        data = dict(trial.task_state)
        pending = changes.pop("pending_chosen", None)
        data.update(changes)
        if pending:
            data["pending"] = {**data["pending"], "decision": {**data["pending"]["decision"], "chosen": pending}}
        trial.task_state = data
        flag_modified(trial, "task_state")
        db.commit()


def test_a_time_step_is_two_rows_and_the_meter_adds_rate_times_drag(client, db_url) -> None:
    sid, view = start(client)
    pressed = client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 5}).json()
    robot = pressed["robot"]
    assert robot["block"] != 5 and robot["from"] == "storage" and robot["to"] == "prep"
    again = client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 5}).json()
    assert again["robot"] == robot  # a retried press returns the same plan
    other = client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 4})
    assert other.status_code == 409
    dropped = client.post(f"/api/sessions/{sid}/events",
                          json={"type": "drop", "step_index": 0, "block": 5, "to": "prep", "drag_ms": 1500}, headers=SIM).json()
    assert dropped["trial"]["exhaustion"] == pytest.approx(RATE * 1.5)
    assert sorted(dropped["trial"]["state"]["prep"]) == sorted([5, robot["block"]])
    rows = steps_of(db_url, sid)
    assert [(r.step_index, r.actor) for r in rows] == [(0, "human"), (0, "robot")]
    human, bot = rows
    assert human.action == "place_prep:5" and human.reward == -8
    assert human.details["pressed_block"] == 5 and human.details["sim_ms"] == 1500
    assert human.details["charged_ms"] == 1500 and human.details["page_ms"] is None
    assert human.details["cap_ms"] == 10_000 and human.details["input"] == "pointer"
    assert human.details["exhaustion_after"] == pytest.approx(RATE * 1.5)
    assert bot.action == robot["action"] and bot.details == {"void": False}
    assert bot.state_before == human.state_after
    assert bot.decision["predicted_human_action"] == "place_prep:5"
    assert all(a.split(":")[-1] != "5" for a in bot.decision["candidates"])
    retry = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 5, "to": "prep"})
    assert retry.status_code == 409 and len(steps_of(db_url, sid)) == 2


@pytest.fixture
def clock():
    """The server's clock, moved by hand (``clock.advance(ms)``)."""
    with use_clock(VirtualClock()) as virtual:
        yield virtual


def drag(client, sid, clock, step, block, to, server_ms, **body):
    """Press, let ``server_ms`` pass on the server's clock, drop; returns the drop's reply."""
    pressed = client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": step, "block": block})
    assert pressed.status_code == 200, pressed.text
    clock.advance(server_ms)
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": step, "block": block, "to": to, **body})
    assert r.status_code == 200, r.text
    return r.json()


@pytest.mark.parametrize(("server_ms", "held_ms", "charged_ms"), [
    (1777, 1200, 1200),     # the case: the page's 1.20 s hold, not the robot's animation
    (6400, 1200, 1200),     # an outage after the release is not the participant's effort
    (900, 1500, 900),       # a page clock that over-reports is held to the server's
    (14_000, 14_000, 10_000),  # a 14 s hold is charged the cap
    (700, None, 700),       # a page that reports nothing: the server's clock
])
def test_a_real_participant_is_charged_the_smallest_of_three_times(
    client, db_url, clock, server_ms, held_ms, charged_ms,
) -> None:
    sid, _ = start(client, simulated=False)
    body = {} if held_ms is None else {"held_ms": held_ms}
    view = drag(client, sid, clock, 0, 0, "prep", server_ms, **body)
    expected = RATE * charged_ms / 1000  # 8.2 %/s: e.g. 8.2 x 1.2 = 9.84
    assert view["trial"]["exhaustion"] == pytest.approx(expected)
    assert view["events"][0]["charged_ms"] == charged_ms
    assert view["events"][0]["exhaustion_added"] == pytest.approx(expected)
    human = steps_of(db_url, sid)[0]
    assert human.details["server_ms"] == server_ms and human.details["page_ms"] == held_ms
    assert human.details["sim_ms"] is None and human.details["keyboard_ms"] is None
    assert human.details["cap_ms"] == 10_000 and human.details["charged_ms"] == charged_ms
    assert human.details["exhaustion_after"] == pytest.approx(expected)


def test_a_keyboard_move_is_charged_the_drag_at_the_speed_cap(client, db_url, clock) -> None:
    sid, _ = start(client, simulated=False)
    # Block 5 is large (3 units): storage to prep is 2 units x 140 px at 600/3 px/s = 1.4 s, however
    # long the participant took to choose the area.
    view = drag(client, sid, clock, 0, 5, "prep", 5000, input="keyboard")
    assert view["trial"]["exhaustion"] == pytest.approx(RATE * 1.4)
    # Block 3 is small (1 unit): storage to prep is 2 x 140 px at 600 px/s = 0.4667 s -> 467 ms,
    # but the step took 300 ms by the server's clock: a keyboard move costs no more than that.
    view = drag(client, sid, clock, 1, 3, "prep", 300, input="keyboard")
    assert view["trial"]["exhaustion"] == pytest.approx(RATE * (1.4 + 0.3))
    # Escape puts the block back: no carry, no charge.
    view = drag(client, sid, clock, 2, 3, None, 2000, input="keyboard")
    assert view["trial"]["exhaustion"] == pytest.approx(RATE * (1.4 + 0.3))
    human = [r for r in steps_of(db_url, sid) if r.actor == "human"]
    assert [h.details["keyboard_ms"] for h in human] == [1400, 467, 0]
    assert [h.details["charged_ms"] for h in human] == [1400, 300, 0]
    assert [h.details["server_ms"] for h in human] == [5000, 300, 2000]
    assert [h.details["input"] for h in human] == ["keyboard"] * 3


def test_a_lost_step_and_the_idle_timeout_charge_nothing(client, db_url, clock) -> None:
    sid, _ = start(client, simulated=False)
    # A reload while block 0 was held: the page ends the step it lost, an hour later.
    view = drag(client, sid, clock, 0, 0, None, 3_600_000, input="resume")
    assert view["trial"]["exhaustion"] == 0
    view = drag(client, sid, clock, 1, None, None, 3000)  # the idle timeout began the step
    assert view["trial"]["exhaustion"] == 0
    human = [r for r in steps_of(db_url, sid) if r.actor == "human"]
    assert [(h.details["input"], h.details["server_ms"], h.details["charged_ms"]) for h in human] == [
        ("resume", 3_600_000, 0), ("pointer", 3000, 0)]


def test_a_lost_step_moves_nothing(client, db_url, clock) -> None:
    # "resume" charges nothing, so it may not carry a move: a free move otherwise.
    sid, _ = start(client, simulated=False)
    assert client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 2}).status_code == 200
    clock.advance(9000)
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 2, "to": "prep", "input": "resume"})
    assert r.status_code == 422 and "'to' must be null" in r.json()["detail"]
    assert steps_of(db_url, sid) == []
    view = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 2, "to": "prep"}).json()
    assert view["trial"]["exhaustion"] == pytest.approx(RATE * 9.0)  # the honest drop, by the clock


def test_a_simulation_client_gives_the_drag_time_and_the_cap_still_holds(client, db_url, clock) -> None:
    sid, _ = start(client)
    client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 0})
    clock.advance(5)
    view = client.post(f"/api/sessions/{sid}/events", headers=SIM,
                       json={"type": "drop", "step_index": 0, "block": 0, "to": "prep", "drag_ms": 12_000}).json()
    assert view["trial"]["exhaustion"] == pytest.approx(RATE * 10)
    details = steps_of(db_url, sid)[0].details
    assert (details["server_ms"], details["sim_ms"], details["charged_ms"]) == (5, 12_000, 10_000)


def test_page_times_that_do_not_belong_to_the_drop_are_refused(client, db_url) -> None:
    sid, _ = start(client, simulated=False)
    client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": None})
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": None, "to": None, "held_ms": 10})
    assert r.status_code == 422 and "held_ms" in r.json()["detail"]
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": None, "to": None, "input": "keyboard"})
    assert r.status_code == 422 and "keyboard" in r.json()["detail"]
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": None, "to": None, "held_ms": -1})
    assert r.status_code == 422
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": None, "to": None, "input": "mouse"})
    assert r.status_code == 422
    assert steps_of(db_url, sid) == []  # nothing was applied: the step is still under way
    assert client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": None, "to": None}).status_code == 200


def test_illegal_drops_and_releases_are_idle(client, db_url) -> None:
    sid, _ = start(client)
    client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 3})
    client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 3, "to": "table", "drag_ms": 400}, headers=SIM)
    client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 1, "block": 3})
    client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 1, "block": 3, "to": None, "drag_ms": 200}, headers=SIM)
    human = [r for r in steps_of(db_url, sid) if r.actor == "human"]
    assert [h.action for h in human] == ["idle", "idle"]  # storage -> table is not a move
    assert [h.details["drop"] for h in human] == ["table", None]


def test_errors_are_clear_and_change_nothing(client, db_url) -> None:
    sid, _ = start(client)
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 1, "to": "prep"})
    assert r.status_code == 409 and "press a block first" in r.json()["detail"]
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 9})
    assert r.status_code == 422 and r.json()["detail"] == "unknown block 9; blocks are 0 to 6"
    client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 1})
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 2, "to": "prep"})
    assert r.status_code == 422 and "the press was block 1" in r.json()["detail"]
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 1, "to": "roof"})
    assert r.status_code == 422
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 0, "action": "idle"})
    assert r.status_code == 409 and r.json()["detail"] == "this task has no 'move' events; its events are press, drop"
    assert steps_of(db_url, sid) == []


def test_a_robot_move_made_illegal_by_the_participant_is_void(client, db_url) -> None:
    sid, _ = start(client)
    edit_trial(db_url, sid, table=[5], prep=[2])
    client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 2})
    # Make the robot's plan take block 5 off the table; the participant then stacks 2 on it.
    edit_trial(db_url, sid, pending_chosen="removeblock_table:5")
    view = client.post(f"/api/sessions/{sid}/events",
                       json={"type": "drop", "step_index": 0, "block": 2, "to": "table", "drag_ms": 500}, headers=SIM).json()
    human, bot = steps_of(db_url, sid)
    assert human.action == "place_table:2" and bot.action == "removeblock_table:5"
    assert bot.details == {"void": True} and bot.state_after == bot.state_before
    assert view["trial"]["state"]["table"] == [5, 2]
    assert view["events"][1]["void"] is True


def test_at_the_limit_the_tower_starts_over(client, db_url) -> None:
    sid, _ = start(client)
    edit_trial(db_url, sid, table=[5, 2], exhaustion=99.0)
    client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 1})
    view = client.post(f"/api/sessions/{sid}/events",
                       json={"type": "drop", "step_index": 0, "block": 1, "to": "prep", "drag_ms": 1000}, headers=SIM).json()
    assert view["trial"]["state"] == {"storage": list(range(7)), "prep": [], "table": []}
    assert view["trial"]["exhaustion"] == 0 and view["trial"]["restarts"] == 1
    assert any(e["action"] == "restart" for e in view["events"])
    human = steps_of(db_url, sid)[0]
    assert human.details["restart"] is True and human.details["exhaustion_after"] == pytest.approx(99 + RATE)


def test_a_built_tower_records_its_measures(client, db_url) -> None:
    sid, view = start(client, condition="effort")
    target = view["trial"]["target"]
    drags = 0
    while view["status"] == "playing":
        t = view["trial"]
        state = t["state"]
        run = 0
        while run < len(state["table"]) and state["table"][run] == target[run]:
            run += 1
        if run < len(state["table"]):
            block, to = state["table"][-1], "prep"
        else:
            block = target[run]
            to = "table" if block in state["prep"] else "prep"
        client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": t["step_index"], "block": block})
        view = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", 
            "step_index": t["step_index"], "block": block, "to": to, "drag_ms": 700}, headers=SIM).json()
        drags += 1
    assert view["previous_trial"]["status"] == "succeeded"
    rows = steps_of(db_url, sid)
    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
    assert trial.practice and trial.status == "succeeded"
    assert trial.human_moves == sum(r.action != "idle" for r in rows if r.actor == "human")
    assert trial.robot_moves == sum(r.action != "idle" and not r.details["void"] for r in rows if r.actor == "robot")
    assert trial.human_moves + trial.robot_moves >= 14 and trial.human_moves < 14  # the robot helped
    assert trial.reward == pytest.approx(sum(r.reward for r in rows))
    assert rows[-1].reward == 100 and rows[-1].state_after["table"] == target
    assert trial.exhaustion == pytest.approx(RATE * 0.7 * drags)
    assert trial.restarts == 0 and trial.path_length == drags
