"""The researcher side is closed without the token, and shows progress and data with it."""

from __future__ import annotations

import io
import json
import zipfile

import pytest
from fastapi.testclient import TestClient

from teamstudy.main import create_app
from tests.utils import to_trials


@pytest.fixture
def open_client(settings, catalog):
    app = create_app(settings.model_copy(update={"researcher_token": "s3cret", "pseudonym_key": "k"}), catalog)
    with TestClient(app) as c:
        yield c


def test_closed_without_a_configured_token(client) -> None:
    assert client.get("/researcher/").status_code == 403
    r = client.get("/api/researcher/studies")
    assert r.status_code == 403 and "RESEARCHER_TOKEN" in r.json()["detail"]
    assert client.get("/api/researcher/export.zip").status_code == 403


def test_nothing_is_reachable_without_logging_in(open_client) -> None:
    assert open_client.get("/api/researcher/studies").status_code == 401
    assert open_client.get("/api/researcher/export.zip").status_code == 401
    r = open_client.get("/researcher/", follow_redirects=False)
    assert r.status_code == 303 and r.headers["location"] == "/researcher/login"
    assert open_client.get("/researcher/export.zip", follow_redirects=False).status_code == 303
    assert open_client.post("/researcher/login", data={"token": "wrong"}).status_code == 401
    bad = open_client.get("/api/researcher/studies", headers={"Authorization": "Bearer wrong"})
    assert bad.status_code == 401


def test_progress_and_download(open_client) -> None:
    created = {}
    for _ in range(2):  # the second entry resumes the first with its resume token
        created = open_client.post("/api/studies/tasc-nav1/sessions", json={
            "worker_id": "W-A1", "resume_token": created.get("resume_token")}).json()
    view = to_trials(open_client, created)
    assert view["status"] == "ready"
    text = json.dumps(view)
    for secret in ("condition", "legibility", "equal", "weights", "W-A1"):
        assert secret not in text  # participants see neither conditions nor other participants
    api = open_client.get("/api/researcher/studies", headers={"Authorization": "Bearer s3cret"}).json()
    nav1 = next(s for s in api if s["id"] == "tasc-nav1")
    assert nav1["sessions"] == 1  # the second entry resumed the first session
    assert sum(c["active"] for c in nav1["cells"]) == 1 and nav1["cells"][0]["target"] == 51
    assert open_client.post("/researcher/login", data={"token": "s3cret"}, follow_redirects=False).status_code == 303
    page = open_client.get("/researcher/")
    assert page.status_code == 200 and "Drive the car together" in page.text and "active sessions" in page.text
    z = open_client.get("/researcher/export.zip?study=tasc-nav1")
    assert z.headers["content-type"] == "application/zip"
    names = set(zipfile.ZipFile(io.BytesIO(z.content)).namelist())
    assert {"participants.csv", "trials.csv", "steps.csv", "predictions.csv", "survey.csv"} <= names
    assert any(n.startswith("configs/") for n in names)
    participants = zipfile.ZipFile(io.BytesIO(z.content)).read("participants.csv").decode()
    assert "W-A1" not in participants  # pseudonymized
