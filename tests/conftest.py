"""Shared fixtures: migrated databases, the app, a live server, and Debian's Chromium."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from teamstudy.core.settings import REPO_ROOT, Settings
from teamstudy.db.migrate import upgrade

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
STUDIES = REPO_ROOT / "studies"


@pytest.fixture
def db_url(tmp_path: Path) -> str:
    """A fresh SQLite database built by the Alembic migrations (never create_all)."""
    url = f"sqlite:///{tmp_path / 'test.db'}"
    upgrade(url)
    return url


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One solution cache for the whole run: each configuration is solved once."""
    return tmp_path_factory.mktemp("cache")


@pytest.fixture(scope="session")
def catalog(cache_dir: Path):  # type: ignore[no-untyped-def]
    """The shipped studies, loaded and solved once per run (a catalog holds no database state)."""
    from teamstudy.services.catalog import StudyCatalog

    return StudyCatalog.from_directory(STUDIES, cache_dir)


@pytest.fixture
def settings(db_url: str, cache_dir: Path) -> Settings:
    return Settings(database_url=db_url, studies_dir=STUDIES, cache_dir=cache_dir)


@pytest.fixture
def client(settings: Settings, catalog) -> Iterator[httpx.Client]:  # type: ignore[no-untyped-def]
    from fastapi.testclient import TestClient

    from teamstudy.main import create_app

    with TestClient(create_app(settings, catalog)) as c:
        yield c


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="session")
def live_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, str]]:
    """`teamstudy serve` in a subprocess on a free port; yields (base URL, database URL)."""
    db = tmp_path_factory.mktemp("live") / "live.db"
    url = f"sqlite:///{db}"
    port = free_port()
    env = {**os.environ, "DATABASE_URL": url, "PORT": str(port)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "teamstudy.cli", "serve", "--log-level", "warning"],
        env=env, cwd=REPO_ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 60
    while True:
        try:
            if httpx.get(f"{base}/healthz", timeout=1).status_code == 200:
                break
        except httpx.HTTPError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            out = proc.stdout.read() if proc.stdout else ""
            proc.kill()
            pytest.fail(f"teamstudy serve did not start:\n{out}")
        time.sleep(0.1)
    yield base, url
    proc.terminate()
    proc.wait(timeout=10)


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args: dict) -> dict:
    if not Path(CHROMIUM).exists():
        pytest.fail(
            f"{CHROMIUM} is missing: the browser tests need Debian's chromium "
            "(`make test` installs it as root; otherwise `apt-get install -y chromium`)"
        )
    return {**browser_type_launch_args, "executable_path": CHROMIUM, "args": CHROMIUM_ARGS}
