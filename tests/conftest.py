"""Shared fixtures: migrated databases, the app, a live server, and Debian's Chromium."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import uuid
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from pathlib import Path

import httpx
import pytest

from teamstudy.core.settings import REPO_ROOT, Settings
from teamstudy.db.migrate import upgrade
from tests.utils import SIM_KEY

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]
STUDIES = REPO_ROOT / "studies"


# Under pytest-xdist (`make test`: --dist loadfile) a worker takes the next file when it finishes
# one, in collection order: the folders whose files run longest (browsers, simulated cohorts) go
# first, so that the many short unit files even out the two workers at the end.
LONGEST_FIRST = ("e2e", "sim", "api")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Under pytest-xdist, order the tests by folder, longest-running first (a stable sort:
    within a folder the collection order is kept; every worker computes the same order)."""
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        return
    tests = Path(__file__).parent

    def rank(item: pytest.Item) -> int:
        parts = item.path.relative_to(tests).parts if item.path.is_relative_to(tests) else ("",)
        return LONGEST_FIRST.index(parts[0]) if parts[0] in LONGEST_FIRST else len(LONGEST_FIRST)

    items.sort(key=rank)


PG_BIN = Path("/usr/lib/postgresql/15/bin")


def _as_postgres(args: list[str]) -> list[str]:
    """initdb refuses to run as root: run the server tools as the postgres user when we are root."""
    if os.geteuid() == 0:
        return ["su", "postgres", "-c", " ".join(f"'{a}'" for a in args)]
    return args


@pytest.fixture(scope="session")
def postgres_server() -> Iterator[str]:
    """A throwaway PostgreSQL 15 cluster on a free loopback port; yields its base URL."""
    if not (PG_BIN / "initdb").exists():
        pytest.fail(f"{PG_BIN}/initdb is missing: the database tests need PostgreSQL 15 "
                    "(`make test` installs it as root; otherwise `apt-get install -y postgresql`)")
    root = Path(tempfile.mkdtemp(prefix="teamstudy-pg-"))
    root.chmod(0o755)
    if os.geteuid() == 0:
        shutil.chown(root, "postgres", "postgres")
    port = free_port()
    data, log = root / "data", root / "log"
    subprocess.run(_as_postgres([str(PG_BIN / "initdb"), "-D", str(data), "-U", "postgres",
                                 "--auth=trust", "-E", "UTF8"]), check=True, capture_output=True)
    options = f"-c listen_addresses=127.0.0.1 -p {port} -k {root} -c fsync=off -c max_connections=400"
    subprocess.run(_as_postgres([str(PG_BIN / "pg_ctl"), "-D", str(data), "-l", str(log), "-w",
                                 "-o", options, "start"]), check=True, capture_output=True)
    try:
        yield f"postgresql+psycopg://postgres@127.0.0.1:{port}"
    finally:
        subprocess.run(_as_postgres([str(PG_BIN / "pg_ctl"), "-D", str(data), "-w", "-m", "fast", "stop"]),
                       capture_output=True)
        shutil.rmtree(root, ignore_errors=True)


def _admin(base: str, sql: str) -> None:
    from sqlalchemy import create_engine, text

    engine = create_engine(f"{base}/postgres", isolation_level="AUTOCOMMIT")
    with engine.connect() as conn:
        conn.execute(text(sql))
    engine.dispose()


@pytest.fixture(params=["sqlite", "postgresql"])
def db_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    """A fresh database built by the Alembic migrations (never create_all), on SQLite and on
    PostgreSQL in turn."""
    if request.param == "sqlite":
        url = f"sqlite:///{tmp_path / 'test.db'}"
        upgrade(url)
        yield url
        return
    base = request.getfixturevalue("postgres_server")
    name = f"t_{uuid.uuid4().hex[:12]}"
    _admin(base, f"CREATE DATABASE {name}")
    url = f"{base}/{name}"
    upgrade(url)
    yield url
    from teamstudy.db.engine import get_engine

    get_engine(url).dispose()
    _admin(base, f"DROP DATABASE {name} WITH (FORCE)")


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One solution cache for the whole run: each configuration is solved once.

    Under pytest-xdist the workers share it (a folder of the run's temporary root, beside the
    workers' own): a solution is stored by an atomic rename, so a worker either reads a whole
    file or solves the configuration itself.
    """
    if os.environ.get("PYTEST_XDIST_WORKER"):
        shared = tmp_path_factory.getbasetemp().parent / "cache"
        shared.mkdir(exist_ok=True)
        return shared
    return tmp_path_factory.mktemp("cache")


@pytest.fixture(scope="session")
def catalog(cache_dir: Path):  # type: ignore[no-untyped-def]
    """The shipped studies, loaded and solved once per run (a catalog holds no database state)."""
    from teamstudy.services.catalog import StudyCatalog

    return StudyCatalog.from_directory(STUDIES, cache_dir)


@pytest.fixture
def settings(db_url: str, cache_dir: Path) -> Settings:
    # A pilot server (``?condition=`` picks the condition) that knows the tests' simulation key.
    return Settings(database_url=db_url, studies_dir=STUDIES, cache_dir=cache_dir,
                    allow_condition_override=True, simulation_key=SIM_KEY)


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


def start_server(args: list[str], env: dict[str, str], port: int) -> subprocess.Popen:
    """Start a server process and wait until it answers /healthz (fails the test with its output)."""
    proc = subprocess.Popen(args, env={**os.environ, **env}, cwd=REPO_ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 90
    while True:
        try:
            if httpx.get(f"{base}/healthz", timeout=1).status_code == 200:
                return proc
        except httpx.HTTPError:
            pass
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            out = proc.stdout.read() if proc.stdout else ""
            pytest.fail(f"the server did not start:\n{out}")
        time.sleep(0.1)


def stop_server(proc: subprocess.Popen) -> str:
    """Stop a server started by start_server; returns what it printed (for failure messages)."""
    proc.terminate()
    try:
        out, _ = proc.communicate(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
    return out or ""


# app_server(name, **env): a context manager that serves the app; yields (base URL, database URL).
AppServer = Callable[..., AbstractContextManager[tuple[str, str]]]


@pytest.fixture(scope="session")
def app_server(tmp_path_factory: pytest.TempPathFactory, cache_dir: Path) -> AppServer:
    """A factory of `teamstudy serve` subprocesses, for tests that need settings of their own.

    ``with app_server(name, **env) as (base, db_url):`` serves the app on a free loopback port, on
    a fresh SQLite database in a temporary folder named after ``name`` (the server migrates it),
    with the run's solution cache and ``env`` (settings variables, e.g. ``STUDIES_DIR=...``) on
    top; the server stops when the block ends, so each fixture keeps its server as long as its
    own scope.
    """
    @contextmanager
    def serve(name: str, **env: str) -> Iterator[tuple[str, str]]:
        url = f"sqlite:///{tmp_path_factory.mktemp(name) / f'{name}.db'}"
        port = free_port()
        proc = start_server([sys.executable, "-m", "teamstudy.cli", "serve", "--log-level", "warning"],
                            {"DATABASE_URL": url, "PORT": str(port), "CACHE_DIR": str(cache_dir), **env}, port)
        try:
            yield f"http://127.0.0.1:{port}", url
        finally:
            stop_server(proc)

    return serve


@pytest.fixture(scope="session")
def live_server(app_server: AppServer) -> Iterator[tuple[str, str]]:
    """The shared pilot server (``?condition=`` picks the condition) that knows the tests'
    simulation key; yields (base URL, database URL)."""
    with app_server("live", ALLOW_CONDITION_OVERRIDE="true", SIMULATION_KEY=SIM_KEY) as served:
        yield served


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args: dict) -> dict:
    if not Path(CHROMIUM).exists():
        pytest.fail(
            f"{CHROMIUM} is missing: the browser tests need Debian's chromium "
            "(`make test` installs it as root; otherwise `apt-get install -y chromium`)"
        )
    return {**browser_type_launch_args, "executable_path": CHROMIUM, "args": CHROMIUM_ARGS}
