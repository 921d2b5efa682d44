"""The dashboard: per-cell progress (included, excluded with reasons, active with a live lease,
running but away), the simulated toggle that the downloads follow, the figures' fragment for the
auto-refresh, and pausing and reopening a study (logged in, from this site only)."""

from __future__ import annotations

import csv
import io
import zipfile
from datetime import timedelta

import pytest
from fastapi.testclient import TestClient

from teamstudy.core.clock import utcnow
from teamstudy.db.engine import session_factory
from teamstudy.db.models import StudySession
from teamstudy.main import create_app
from tests.utils import SIM

TOKEN = "s3cret"
BEARER = {"Authorization": f"Bearer {TOKEN}"}
NAV1 = "tasc-nav1"


@pytest.fixture
def dash(settings, catalog):  # type: ignore[no-untyped-def]
    app = create_app(settings.model_copy(update={"researcher_token": TOKEN, "pseudonym_key": "k"}), catalog)
    with TestClient(app) as c:
        yield c


def _log_in(client: TestClient) -> None:
    assert client.post("/researcher/login", data={"token": TOKEN}, follow_redirects=False).status_code == 303


def _new(client: TestClient, condition: str, **extra) -> str:  # type: ignore[no-untyped-def]
    r = client.post(f"/api/studies/{NAV1}/sessions", json={"condition": condition, **extra},
                    headers=SIM if extra.get("simulated") else {})
    assert r.status_code == 201, r.text
    return str(r.json()["session_id"])


def _set(db_url: str, sid: str, **values) -> None:  # type: ignore[no-untyped-def]
    with session_factory(db_url)() as db:
        row = db.get(StudySession, sid)
        for k, v in values.items():
            setattr(row, k, v)
        db.commit()


@pytest.fixture
def four(dash, db_url):  # type: ignore[no-untyped-def]
    """Four real nav 1 participants, one of each kind, and one simulated one under way."""
    a, b, c, d = (_new(dash, cond) for cond in ("value", "value", "equal", "legibility"))
    _set(db_url, a, status="completed", included=True, exclusion_reasons=[])
    _set(db_url, b, status="completed", included=False,
         exclusion_reasons=["straight_lining", "failed_attention_check"])
    _set(db_url, d, last_seen_at=utcnow() - timedelta(minutes=31))  # under way, lease lapsed
    sim = _new(dash, "value", simulated=True)
    return {"included": a, "excluded": b, "active": c, "away": d, "simulated": sim}


def _nav1(client: TestClient, simulated: bool = False) -> dict:
    studies = client.get(f"/api/researcher/studies?simulated={str(simulated).lower()}", headers=BEARER).json()
    return next(s for s in studies if s["id"] == NAV1)


def _cells(study: dict) -> dict[str, dict]:
    return {c["cell"]: c for c in study["cells"]}


def test_progress_per_cell(dash, four) -> None:
    nav1 = _nav1(dash)
    cells = _cells(nav1)
    assert {k: cells["value"][k] for k in ("included", "excluded", "active", "away", "completed")} == \
        {"included": 1, "excluded": 1, "active": 0, "away": 0, "completed": 2}
    assert cells["value"]["excluded_reasons"] == {"failed_attention_check": 1, "straight_lining": 1}
    assert (cells["equal"]["active"], cells["equal"]["away"], cells["equal"]["running"]) == (1, 0, 1)
    assert (cells["legibility"]["active"], cells["legibility"]["away"], cells["legibility"]["running"]) == (0, 1, 1)
    # Participants under way are running, never excluded as "not_completed".
    assert nav1["exclusions"] == {"failed_attention_check": 1, "straight_lining": 1}
    assert (nav1["sessions"], nav1["simulated"], nav1["running"], nav1["state"]) == (4, 0, 2, "open")
    with_sim = _nav1(dash, simulated=True)
    assert (with_sim["sessions"], with_sim["simulated"]) == (5, 1)
    assert _cells(with_sim)["value"]["active"] == 1 and _cells(with_sim)["value"]["included"] == 1
    # Where an active participant is: nav 1 starts on consent, page 1 of its plan.
    (active,) = nav1["active"]
    assert active["session_id"] == four["active"] and active["where"].startswith("consent (page 1 of ")


def _participants(client: TestClient, url: str) -> list[dict[str, str]]:
    z = client.get(url)
    assert z.status_code == 200 and z.headers["content-type"] == "application/zip"
    text = zipfile.ZipFile(io.BytesIO(z.content)).read("participants.csv").decode()
    return list(csv.DictReader(io.StringIO(text)))


def test_the_toggle_shows_simulated_participants_and_the_zip_follows_it(dash, four) -> None:
    _log_in(dash)
    hidden = dash.get("/researcher/")
    assert hidden.status_code == 200 and "Simulated participants: <strong>hidden</strong>" in hidden.text
    assert 'href="/researcher/export.zip?study=tasc-nav1"' in hidden.text
    assert 'aria-checked="false"' in hidden.text and 'href="/researcher/?simulated=1"' in hidden.text
    shown = dash.get("/researcher/?simulated=1")
    assert "Simulated participants: <strong>shown</strong>" in shown.text and "(1 simulated)" in shown.text
    assert 'href="/researcher/export.zip?study=tasc-nav1&amp;simulated=1"' in shown.text
    real = _participants(dash, "/researcher/export.zip?study=tasc-nav1")
    both = _participants(dash, "/researcher/export.zip?study=tasc-nav1&simulated=1")
    assert (len(real), len(both)) == (4, 5)
    assert {r["simulated"] for r in real} == {"0"} and sorted(r["simulated"] for r in both) == ["0"] * 4 + ["1"]
    assert len(_participants(dash, "/researcher/export.zip?study=tasc-nav1&simulated=1")) == 5


def test_the_figures_fragment_for_the_auto_refresh(dash, four) -> None:
    assert dash.get("/researcher/progress", follow_redirects=False).headers["location"] == "/researcher/login"
    _log_in(dash)
    r = dash.get("/researcher/progress")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert "<html" not in r.text and 'id="study-tasc-nav1"' in r.text
    assert r.headers["cache-control"] == "no-store"
    assert "straight lining 1" in r.text and "not completed" not in r.text
    page = dash.get("/researcher/")
    assert 'data-url="/researcher/progress"' in page.text and "/static/js/researcher/dashboard.js" in page.text
    assert 'data-url="/researcher/progress?simulated=1"' in dash.get("/researcher/?simulated=1").text


def test_pause_and_reopen(dash, db_url) -> None:
    url = f"/researcher/studies/{NAV1}/pause"
    # Not logged in: the login form, and nothing changes.
    assert dash.post(url, follow_redirects=False).headers["location"] == "/researcher/login"
    assert _nav1(dash)["state"] == "open"
    _log_in(dash)
    # Another site's page cannot pause it with the researcher's cookie.
    assert dash.post(url, headers={"Origin": "https://evil.example"}, follow_redirects=False).status_code == 403
    assert _nav1(dash)["state"] == "open"
    r = dash.post(url, data={"simulated": "1"}, follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == f"/researcher/?simulated=1#study-{NAV1}"
    assert (_nav1(dash)["state"], _nav1(dash)["paused"]) == ("paused", True)
    page = dash.get("/researcher/")
    assert f'id="reopen-{NAV1}"' in page.text and "Paused: new arrivals" in page.text
    # New arrivals are asked to come back; the other studies are untouched.
    landing = dash.get(f"/s/{NAV1}")
    assert landing.status_code == 503 and "This study is paused" in landing.text
    assert dash.post(f"/api/studies/{NAV1}/sessions", json={}).status_code == 503
    assert dash.post("/api/studies/tasc-tower/sessions", json={}).status_code == 201
    # Simulated sessions are never turned away.
    assert dash.post(f"/api/studies/{NAV1}/sessions", json={"simulated": True}, headers=SIM).status_code == 201
    assert dash.post(f"/researcher/studies/{NAV1}/reopen", follow_redirects=False).status_code == 303
    assert _nav1(dash)["state"] == "open"
    assert dash.post(f"/api/studies/{NAV1}/sessions", json={}).status_code == 201
    # Unknown study or action: a page that says so.
    missing = dash.post("/researcher/studies/nope/pause", headers={"Accept": "text/html"})
    assert missing.status_code == 404 and "There is no study called" in missing.text and "<html" in missing.text
    assert dash.post(f"/researcher/studies/{NAV1}/delete").status_code in (404, 422)
    # The API does the same with the bearer token (or the login cookie, as every researcher route).
    dash.cookies.clear()
    assert dash.post(f"/api/researcher/studies/{NAV1}/pause").status_code == 401
    api = dash.post(f"/api/researcher/studies/{NAV1}/pause", headers=BEARER)
    assert api.json() == {"id": NAV1, "state": "paused", "paused": True}
    api = dash.post(f"/api/researcher/studies/{NAV1}/reopen", headers=BEARER)
    assert api.json() == {"id": NAV1, "state": "open", "paused": False}
