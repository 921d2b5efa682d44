"""The access log holds pseudonyms, never recruitment ids or session ids in clear."""

from __future__ import annotations

import hashlib
import hmac
import logging
import sys
import uuid

import httpx
import pytest

from teamstudy.api.access_log import AccessLogScrubber, scrub_target
from teamstudy.main import create_app
from tests.conftest import free_port, start_server, stop_server

KEY = b"log-test-key"


def alias(value: str, key: bytes = KEY) -> str:
    """The expected pseudonym, computed here independently: p: + 16 hex of HMAC-SHA256."""
    return "p:" + hmac.new(key, value.encode(), hashlib.sha256).hexdigest()[:16]


SID = "0b4f6c1e-8d2a-4c3b-9e7f-5a6b7c8d9e0f"


@pytest.mark.parametrize(("target", "expected"), [
    ("/s/tasc-nav1?workerId=A1B2C3&assignmentId=ASG9&hitId=HIT4&turkSubmitTo=https%3A%2F%2Fwww.mturk.com",
     (f"/s/tasc-nav1?workerId={alias('mturk:A1B2C3')}&assignmentId={alias('ASG9')}&hitId={alias('HIT4')}"
      f"&turkSubmitTo={alias('https://www.mturk.com')}")),
    ("/s/tasc-nav2?PROLIFIC_PID=5f1e&STUDY_ID=st&SESSION_ID=se&condition=value",
     f"/s/tasc-nav2?PROLIFIC_PID={alias('prolific:5f1e')}&STUDY_ID={alias('st')}&SESSION_ID={alias('se')}&condition=value"),
    (f"/play/{SID}", f"/play/{alias(SID)}"),
    (f"/api/sessions/{SID.upper()}/events", f"/api/sessions/{alias(SID)}/events"),
    (f"/play/{SID}/pages/3", f"/play/{alias(SID)}/pages/3"),
    # Encoded however the client likes, an id is hashed as the app reads it.
    ("/s/x?worker%49d=A%31B+C", f"/s/x?worker%49d={alias('A1B C')}"),  # not an MTurk id: as read
    ("/s/x?workerId=a1b2c3", f"/s/x?workerId={alias('mturk:A1B2C3')}"),  # in MTurk's one spelling
    (f"/play/%3{SID[0]}{SID[1:]}", f"/play/{alias(SID)}"),
    (f"/s/x?next=/play/{SID}&workerid=W", f"/s/x?next=/play/{alias(SID)}&workerid={alias('mturk:W')}"),
    ("/static/js/api.js", "/static/js/api.js"),
    ("/s/x?workerId", "/s/x?workerId"),
    ("/s/x?", "/s/x?"),
])
def test_scrub_target(target: str, expected: str) -> None:
    assert scrub_target(target, KEY) == expected


def test_log_pseudonyms_of_worker_ids_are_the_export_participant_ids(client, db_url, tmp_path) -> None:
    import csv

    from teamstudy.db.engine import session_factory
    from teamstudy.services.export import export_all

    for entry in ({"workerId": "a1b2c3", "assignmentId": "as1", "hitId": "h1"},
                  {"PROLIFIC_PID": "5F1E", "STUDY_ID": "st", "SESSION_ID": "se"}):
        assert client.post("/s/tasc-nav1/start", data=entry, follow_redirects=False).status_code == 303
    with session_factory(db_url)() as db:
        export_all(db, tmp_path, key=KEY)
    with open(tmp_path / "participants.csv", newline="") as fh:
        exported = {"p:" + row["participant_id"] for row in csv.DictReader(fh)}
    logged = {scrub_target("/s/tasc-nav1?workerId=a1b2c3", KEY).split("=")[1],
              scrub_target("/s/tasc-nav1?PROLIFIC_PID=5F1E", KEY).split("=")[1]}
    assert logged == exported == {alias("mturk:A1B2C3"), alias("prolific:5f1e")}


def test_the_filter_keeps_uvicorns_record_shape() -> None:
    record = logging.LogRecord("uvicorn.access", logging.INFO, __file__, 1, '%s - "%s %s HTTP/%s" %d',
                               ("127.0.0.1:5000", "GET", f"/play/{SID}?workerId=W9", "1.1", 200), None)
    assert AccessLogScrubber(KEY).filter(record) is True
    assert record.getMessage() == f'127.0.0.1:5000 - "GET /play/{alias(SID)}?workerId={alias("mturk:W9")} HTTP/1.1" 200'


def test_building_the_app_again_does_not_stack_filters(settings, catalog) -> None:
    logger = logging.getLogger("uvicorn.access")
    for _ in range(3):
        create_app(settings.model_copy(update={"pseudonym_key": "k"}), catalog)
    assert sum(isinstance(f, AccessLogScrubber) for f in logger.filters) == 1


def test_the_served_access_log_holds_pseudonyms_only(tmp_path, cache_dir) -> None:
    port = free_port()
    env = {"DATABASE_URL": f"sqlite:///{tmp_path / 'log.db'}", "PORT": str(port), "CACHE_DIR": str(cache_dir),
           "PSEUDONYM_KEY": KEY.decode(), "RESEARCHER_TOKEN": "log-token"}
    proc = start_server([sys.executable, "-m", "teamstudy.cli", "serve", "--log-level", "info"], env, port)
    raw = {"worker": "RAWWORKER81", "assignment": "RAWASSIGN82", "hit": "RAWHIT83",
           "pid": "RAWPROLIFIC84", "study": "RAWSTUDY85", "session": "RAWSESSION86"}
    try:
        base = f"http://127.0.0.1:{port}"
        with httpx.Client(base_url=base) as c:
            link = (f"/s/tasc-nav1?workerId={raw['worker']}&assignmentId={raw['assignment']}&hitId={raw['hit']}"
                    "&turkSubmitTo=https%3A%2F%2Fworkersandbox.mturk.com")
            assert c.get(link).status_code == 200
            started = c.post("/s/tasc-nav1/start", data={"workerId": raw["worker"], "assignmentId": raw["assignment"]})
            sid = started.headers["location"].removeprefix("/play/")
            uuid.UUID(sid)
            assert c.get(f"/play/{sid}").status_code == 200
            prolific = f"/s/tasc-nav2?PROLIFIC_PID={raw['pid']}&STUDY_ID={raw['study']}&SESSION_ID={raw['session']}"
            assert c.get(prolific).status_code == 200
            api = c.post("/api/studies/tasc-tower/sessions", json={"worker_id": "RAWAPIWORKER87"}).json()["session_id"]
            assert c.get(f"/api/sessions/{api}").status_code == 200
            c.post(f"/api/sessions/{api}/pages/0", json={"answers": {"agree": "yes"}})
            c.get("/api/researcher/studies", headers={"Authorization": "Bearer log-token"})
    finally:
        out = stop_server(proc)
    assert f"/play/{alias(sid)}" in out and f"workerId={alias('mturk:' + raw['worker'])}" in out, out
    assert f"/api/sessions/{alias(api)}/pages/0" in out, out
    assert f"PROLIFIC_PID={alias('prolific:' + raw['pid'].lower())}" in out, out
    assert '"GET /api/researcher/studies HTTP/1.1" 200' in out, out
    for value in [*raw.values(), sid, api, "RAWAPIWORKER87", "workersandbox", "log-token"]:
        assert value not in out, f"{value} is in the log:\n{out}"
