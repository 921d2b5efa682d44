"""The participant API: server-authoritative moves, retries, clear refusals."""

from __future__ import annotations

from sqlalchemy import func, select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import ConfigSnapshot, Step, StudySession, Trial
from teamstudy.tasks.gridworld.rules import apply_move
from tests.utils import SIM, to_trials


def new_session(client, study="tasc-nav1", **body):
    r = client.post(f"/api/studies/{study}/sessions", json=body, headers=SIM)
    assert r.status_code == 201, r.text
    return to_trials(client, r.json())


def count_steps(db_url: str) -> int:
    with session_factory(db_url)() as db:
        return db.scalar(select(func.count()).select_from(Step))


def test_a_trial_starts_with_the_robot_and_every_move_is_stored(client, db_url) -> None:
    view = new_session(client, condition="value", seed=7)
    assert view["status"] == "ready" and view["trial_count"] == 5  # a practice trial, four goals
    assert "condition" not in view and "weights" not in str(view)  # participants are blind
    sid = view["session_id"]
    started = client.post(f"/api/sessions/{sid}/trials/0/start").json()
    assert [e["actor"] for e in started["events"]] == ["robot"]
    trial = started["trial"]
    assert trial["next_actor"] == "human" and trial["step_index"] == 1
    assert started["events"][0]["from"] == {"x": 4, "y": 1}  # the study's start cell
    move = next(m for m in trial["legal_moves"] if m["action"] != "idle")
    reply = client.post(f"/api/sessions/{sid}/events",
                        json={"type": "move", "step_index": 1, "action": move["action"]}).json()
    assert [e["actor"] for e in reply["events"]] == ["human", "robot"]
    assert reply["events"][0]["to"] == {"x": move["x"], "y": move["y"]}
    assert reply["trial"]["step_index"] == 3
    with session_factory(db_url)() as db:  # committed before the answer
        steps = db.scalars(select(Step).where(Step.session_id == sid).order_by(Step.step_index)).all()
        assert [(s.step_index, s.actor) for s in steps] == [(0, "robot"), (1, "human"), (2, "robot")]
        assert steps[1].action == move["action"] and steps[1].decision is None
        robot = steps[2].decision
        assert robot["chosen"] == steps[2].action
        assert set(robot) == {"belief", "robot_goal", "predicted_human_action", "candidates", "chosen"}
        assert robot["predicted_human_action"] == "idle"
        assert abs(sum(robot["belief"].values()) - 1) < 1e-12
        session = db.get(StudySession, sid)
        assert db.get(ConfigSnapshot, session.config_hash).config["id"] == "tasc-nav1"


def test_a_retried_or_stale_request_gets_409_and_changes_nothing(client, db_url) -> None:
    sid = new_session(client)["session_id"]
    trial = client.post(f"/api/sessions/{sid}/trials/0/start").json()["trial"]
    body = {"type": "move", "step_index": trial["step_index"], "action": "idle"}
    assert client.post(f"/api/sessions/{sid}/events", json=body).status_code == 200
    before = count_steps(db_url)
    again = client.post(f"/api/sessions/{sid}/events", json=body)
    assert again.status_code == 409
    assert "expected step 3, got 1" in again.json()["detail"]
    assert again.json()["state"]["trial"]["step_index"] == 3
    assert count_steps(db_url) == before


def test_illegal_and_unknown_actions_get_422_and_change_nothing(client, db_url) -> None:
    sid = new_session(client)["session_id"]
    trial = client.post(f"/api/sessions/{sid}/trials/0/start").json()["trial"]
    legal = {m["action"] for m in trial["legal_moves"]}
    before = count_steps(db_url)
    # Off the grid: find a direction that is not legal from here, or walk to the edge first.
    pos = (trial["position"]["x"], trial["position"]["y"])
    illegal = [a for a in ("N", "NE", "E", "SE", "S", "SW", "W", "NW") if a not in legal]
    if illegal:
        r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 1, "action": illegal[0]})
        assert r.status_code == 422
        assert str(apply_move(pos, illegal[0])) not in r.json()["detail"]
        assert "leaves the grid or enters an obstacle" in r.json()["detail"]
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 1, "action": "jump"})
    assert r.status_code == 422
    assert r.json()["detail"] == "unknown action 'jump'; this task's actions are idle, N, NE, E, SE, S, SW, W, NW"
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": -1, "action": "idle"})
    assert r.status_code == 422
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 1})
    assert r.status_code == 422 and "action" in r.json()["detail"]
    assert count_steps(db_url) == before


TINY = """
id: tiny
title: Tiny
design: between
task:
  type: gridworld-v1
  params:
    width: 3
    height: 3
    start: [0, 1]
    goals: [{name: A, cell: [0, 0]}, {name: B, cell: [2, 2]}]
    obstacles: [[1, 1]]
    costs: {idle: -1, cardinal: -1, diagonal: -1}
    first_mover: human
agent:
  effort: {idle: 0.0, cardinal: 0.5, diagonal: 0.9}
conditions:
  - {name: value, weights: {value: 1.0, effort: 0.0, legibility: 0.0}}
trials: {goal_order: yaml}
"""


def test_moves_off_the_grid_or_into_an_obstacle_get_422(tmp_path, db_url) -> None:
    from fastapi.testclient import TestClient

    from teamstudy.core.settings import Settings
    from teamstudy.main import create_app

    (tmp_path / "tiny.yaml").write_text(TINY)
    app = create_app(Settings(database_url=db_url, studies_dir=tmp_path))
    with TestClient(app) as client:
        sid = new_session(client, "tiny")["session_id"]
        view = client.post(f"/api/sessions/{sid}/trials/0/start").json()
        assert view["trial"]["next_actor"] == "human"  # this study lets the human move first
        assert {m["action"] for m in view["trial"]["legal_moves"]} == {"idle", "N", "S", "SE", "NE"}
        for action, where in (("E", "(0, 1)"), ("W", "(0, 1)"), ("NW", "(0, 1)")):
            r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 0, "action": action})
            assert r.status_code == 422
            assert r.json()["detail"] == f"{action} from {where} leaves the grid or enters an obstacle"
        assert count_steps(db_url) == 0
        r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 0, "action": "N"})
        assert r.status_code == 200 and r.json()["previous_trial"]["status"] == "succeeded"
        assert count_steps(db_url) == 1  # the human reached A: no robot reply


def test_moves_before_a_trial_starts_or_after_the_end_are_refused(client) -> None:
    sid = new_session(client)["session_id"]
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "move", "step_index": 0, "action": "idle"})
    assert r.status_code == 409 and "has not started" in r.json()["detail"]
    r = client.post(f"/api/sessions/{sid}/trials/2/start")
    assert r.status_code == 409 and "current trial is 0" in r.json()["detail"]
    fresh = client.post("/api/studies/tasc-nav1/sessions", json={}).json()
    r = client.post(f"/api/sessions/{fresh['session_id']}/trials/0/start")
    assert r.status_code == 409 and "finish the current page first" in r.json()["detail"]
    first = client.post(f"/api/sessions/{sid}/trials/0/start").json()
    again = client.post(f"/api/sessions/{sid}/trials/0/start").json()  # idempotent
    assert again["trial"]["step_index"] == first["trial"]["step_index"] == 1


def test_unknown_things_get_clear_errors(client) -> None:
    assert client.get("/api/sessions/nope").status_code == 404
    assert client.post("/api/sessions/nope/events", json={"type": "move", "step_index": 0, "action": "idle"}).status_code == 404
    r = client.post("/api/studies/nope/sessions", json={})
    assert r.status_code == 404 and "no study 'nope'" in r.json()["detail"]
    r = client.post("/api/studies/tasc-nav1/sessions", json={"condition": "fast"})
    assert r.status_code == 422 and "value, equal, legibility" in r.json()["detail"]


def test_least_filled_cells_and_within_subjects_order(client, db_url) -> None:
    ids = [new_session(client)["session_id"] for _ in range(6)]
    with session_factory(db_url)() as db:
        orders = [db.get(StudySession, i).condition_order for i in ids]
    # Each cell fills before any gets a second participant (ties broken at random).
    assert sorted(o[0] for o in orders[:3]) == ["equal", "legibility", "value"]
    assert sorted(o[0] for o in orders[3:]) == ["equal", "legibility", "value"]
    nav2 = new_session(client, "tasc-nav2", condition="legibility")
    assert nav2["trial_count"] == 7
    assert nav2["trial"]["goal"] is None  # nav 2: the participant is not told the goal
    with session_factory(db_url)() as db:
        trials = db.scalars(select(Trial).where(Trial.session_id == nav2["session_id"])
                            .order_by(Trial.trial_index)).all()
    assert [t.condition for t in trials] == ["legibility"] * 4 + ["value"] * 3
    assert [t.practice for t in trials] == [True] + [False] * 6
    assert sorted(t.goal for t in trials[1:4]) == ["A", "B", "C"]


def test_a_finished_trial_records_its_measures(client, db_url) -> None:
    sid = new_session(client, condition="value", seed=3)["session_id"]
    view = client.post(f"/api/sessions/{sid}/trials/0/start").json()
    assert view["trial"]["practice"] is True
    goal = next(g for g in view["task"]["goals"] if g["name"] == view["trial"]["goal"])
    while view["status"] == "playing":
        t = view["trial"]
        # Greedy Chebyshev step toward the goal (nav 1's walls never trap this from the start).
        best = min(t["legal_moves"], key=lambda m: (max(abs(m["x"] - goal["x"]), abs(m["y"] - goal["y"])),
                                                     abs(m["x"] - goal["x"]) + abs(m["y"] - goal["y"])))
        view = client.post(f"/api/sessions/{sid}/events",
                           json={"type": "move", "step_index": t["step_index"], "action": best["action"]}).json()
    # The practice trial is followed by the page that says the real trials begin (issue 8).
    assert view["status"] == "page" and view["page"]["kind"] == "practice_over"
    assert view["previous_trial"]["status"] == "succeeded"
    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        steps = db.scalars(select(Step).where(Step.session_id == sid, Step.trial_index == 0)
                           .order_by(Step.step_index)).all()
    assert trial.status == "succeeded"
    assert trial.path_length == len(steps)
    assert trial.reward == 100 + sum(-1 for _ in steps)  # nav 1: every action costs 1
    assert trial.reward == sum(s.reward for s in steps)
    assert steps[-1].state_after == {"x": goal["x"], "y": goal["y"]}
    assert trial.human_moves + trial.robot_moves == len(steps)
    assert view["previous_trial"]["reward"] == trial.reward


def test_the_lease_lapses_and_a_page_load_renews_it(client, db_url, catalog) -> None:
    from datetime import timedelta

    from teamstudy.core.clock import utcnow
    from teamstudy.services.assignment import cell_counts

    sid = client.post("/api/studies/tasc-nav1/sessions", json={"condition": "equal"}).json()["session_id"]
    study = catalog.studies["tasc-nav1"]
    with session_factory(db_url)() as db:
        assert cell_counts(db, study, simulated=False) == {"equal": 1}
        db.get(StudySession, sid).last_seen_at = utcnow() - timedelta(minutes=31)
        db.commit()
        assert cell_counts(db, study, simulated=False) == {}  # past the 30-minute lease
    client.get(f"/api/sessions/{sid}")
    with session_factory(db_url)() as db:
        assert cell_counts(db, study, simulated=False) == {"equal": 1}
    with session_factory(db_url)() as db:
        db.get(StudySession, sid).last_seen_at = utcnow() - timedelta(minutes=31)
        db.commit()
    client.get(f"/play/{sid}")
    with session_factory(db_url)() as db:
        assert cell_counts(db, study, simulated=False) == {"equal": 1}
