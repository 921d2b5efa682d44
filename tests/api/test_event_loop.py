"""No blocking database work on the event loop (issue 7, point 11): while a form request waits on
SQLite's write lock, other requests are answered."""

from __future__ import annotations

import sqlite3
import threading
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from teamstudy.core.settings import Settings
from teamstudy.db.migrate import upgrade
from teamstudy.services import sessions
from tests.conftest import STUDIES, free_port


@pytest.fixture
def server(tmp_path: Path, cache_dir: Path, catalog) -> Iterator[tuple[str, Path]]:  # type: ignore[no-untyped-def]
    import uvicorn

    from teamstudy.main import create_app

    db = tmp_path / "loop.db"
    upgrade(f"sqlite:///{db}")
    settings = Settings(database_url=f"sqlite:///{db}", studies_dir=STUDIES, cache_dir=cache_dir)
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(create_app(settings, catalog), host="127.0.0.1", port=port,
                                           log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    started = threading.Event()
    while not started.is_set():  # wait on the server's own flag, checked as it boots
        started.wait(0.02)
        if server.started:
            started.set()
        assert thread.is_alive(), "the server did not start"
    yield f"http://127.0.0.1:{port}", db
    server.should_exit = True
    thread.join(timeout=30)


def _entered(monkeypatch: pytest.MonkeyPatch, name: str) -> threading.Event:
    """An event set when the service function ``name`` is entered (then it runs as usual)."""
    entered = threading.Event()
    real = getattr(sessions, name)

    def wrapper(*args, **kwargs):  # type: ignore[no-untyped-def]
        entered.set()
        return real(*args, **kwargs)

    monkeypatch.setattr(sessions, name, wrapper)
    return entered


@pytest.mark.parametrize("route", ["start", "page"])
def test_a_held_write_lock_does_not_delay_other_requests(server, monkeypatch, route) -> None:
    base, db = server
    sid = ""
    if route == "page":
        created = httpx.post(f"{base}/s/tasc-nav1/start", data={})
        sid = created.headers["location"].removeprefix("/play/")
    entered = _entered(monkeypatch, "create_session" if route == "start" else "submit_page")
    lock = sqlite3.connect(db, isolation_level=None, timeout=60)
    lock.execute("BEGIN IMMEDIATE")  # the write lock, as a long transaction elsewhere would hold it
    result: dict[str, httpx.Response] = {}

    def blocked_request() -> None:
        url = f"{base}/s/tasc-nav1/start" if route == "start" else f"{base}/play/{sid}/pages/0"
        data = {} if route == "start" else {"agree": "yes"}
        result["r"] = httpx.post(url, data=data, follow_redirects=False, timeout=60)

    worker = threading.Thread(target=blocked_request)
    worker.start()
    try:
        assert entered.wait(60), "the request never reached the service"
        health = httpx.get(f"{base}/healthz", timeout=15)  # on the old code: stuck behind the lock
        assert health.status_code == 200
        assert worker.is_alive()  # the form request is still waiting for the lock
    finally:
        lock.execute("ROLLBACK")
        lock.close()
        worker.join(timeout=60)
    assert result["r"].status_code == 303


def test_a_lock_not_granted_in_time_is_a_503_that_stores_nothing(client, monkeypatch) -> None:
    """SQLite's busy timeout (or a database gone away) is the server being busy: 503 with
    Retry-After, and a page that says to try again, never a 500."""
    from sqlalchemy.exc import OperationalError

    def locked(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise OperationalError("BEGIN IMMEDIATE", {}, Exception("database is locked"))

    monkeypatch.setattr(sessions, "create_session", locked)
    api = client.post("/api/studies/tasc-nav1/sessions", json={})
    assert api.status_code == 503 and api.headers["retry-after"] == "5" and "try again" in api.json()["detail"]
    page = client.post("/s/tasc-nav1/start", data={})
    assert page.status_code == 503 and "try again in a moment" in page.text
