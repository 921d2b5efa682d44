"""Fields that belong to the server (issue 7, point 3): only a client with the simulation key may
set ``simulated``, ``seed``, ``participant_id`` or a drag's ``drag_ms``; the condition override
is for pilot servers only."""

from __future__ import annotations

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import select

from teamstudy.core.settings import Settings
from teamstudy.db.engine import session_factory
from teamstudy.db.models import StudySession
from teamstudy.main import create_app
from tests.utils import SIM, SIM_KEY, to_trials


@pytest.mark.parametrize("field, value", [("simulated", True), ("seed", 0), ("seed", 123),
                                          ("participant_id", "P-chosen")])
def test_a_participant_cannot_set_server_fields(client, db_url, field, value) -> None:
    for headers in ({}, {"X-Simulation-Key": "guess"}, {"X-Simulation-Key": SIM_KEY + "x"}):
        r = client.post("/api/studies/tasc-nav1/sessions", json={field: value}, headers=headers)
        assert r.status_code == 403, (field, headers)
        assert field in r.json()["detail"] and "simulation key" in r.json()["detail"]
    with session_factory(db_url)() as db:
        assert db.scalars(select(StudySession)).all() == []
    r = client.post("/api/studies/tasc-nav1/sessions", json={field: value}, headers=SIM)
    assert r.status_code == 201
    with session_factory(db_url)() as db:
        stored = db.get(StudySession, r.json()["session_id"])
        assert getattr(stored, field) == value


def test_defaults_need_no_key(client, db_url) -> None:
    r = client.post("/api/studies/tasc-nav1/sessions", json={"simulated": False, "seed": None})
    assert r.status_code == 201
    with session_factory(db_url)() as db:
        s = db.get(StudySession, r.json()["session_id"])
        assert s.simulated is False and s.participant_id.startswith("anon-")


def test_a_real_drag_cannot_claim_its_own_duration(client) -> None:
    created = client.post("/api/studies/tasc-tower/sessions", json={}).json()
    sid = to_trials(client, created)["session_id"]
    client.post(f"/api/sessions/{sid}/trials/0/start")
    client.post(f"/api/sessions/{sid}/events", json={"type": "press", "step_index": 0, "block": 0})
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 0, "to": "prep", "drag_ms": 0})
    assert r.status_code == 403 and "drag_ms" in r.json()["detail"]
    # Nothing was applied: the step is still open, and a drop without drag_ms ends it.
    view = client.get(f"/api/sessions/{sid}").json()
    assert view["trial"]["step_index"] == 0 and view["trial"]["pending"] is not None
    r = client.post(f"/api/sessions/{sid}/events", json={"type": "drop", "step_index": 0, "block": 0, "to": "prep"})
    assert r.status_code == 200 and r.json()["trial"]["step_index"] == 1


def test_the_key_is_kept_under_data_and_shared_with_a_local_simulate(tmp_path) -> None:
    settings = Settings(cache_dir=tmp_path / "data" / "cache")
    key = settings.simulation_key_value()
    assert len(key) == 64 and (tmp_path / "data" / "simulation.key").read_text() == key
    assert (tmp_path / "data" / "simulation.key").stat().st_mode & 0o777 == 0o600
    assert Settings(cache_dir=tmp_path / "data" / "cache").simulation_key_value() == key
    assert Settings(cache_dir=tmp_path / "data" / "cache", simulation_key="set").simulation_key_value() == "set"


def test_the_condition_override_is_off_by_default(settings, catalog) -> None:
    assert Settings().allow_condition_override is False
    app = create_app(settings.model_copy(update={"allow_condition_override": False}), catalog)
    with TestClient(app) as c:
        r = c.post("/api/studies/tasc-nav1/sessions", json={"condition": "value"})
        assert r.status_code == 422 and "pilot" in r.json()["detail"]
        landing = c.get("/s/tasc-nav1?condition=value")
        assert 'name="condition"' not in landing.text


def test_serve_generates_the_key_at_start_up(tmp_path, catalog) -> None:
    settings = Settings(database_url=f"sqlite:///{tmp_path / 'k.db'}", cache_dir=tmp_path / "data" / "cache")
    assert not (tmp_path / "data" / "simulation.key").exists()
    create_app(settings, catalog)
    assert len((tmp_path / "data" / "simulation.key").read_text()) == 64
