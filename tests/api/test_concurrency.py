"""100 participants arriving at once leave cell counts differing by at most 1: real concurrent
HTTP requests against several uvicorn worker processes on PostgreSQL, and one process on SQLite."""

from __future__ import annotations

import sys
import threading
from collections import Counter

import httpx
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import StudySession
from tests.conftest import free_port, start_server, stop_server

ARRIVALS = 100


def arrive_at_once(base: str, study: str) -> list[int]:
    barrier = threading.Barrier(ARRIVALS)
    codes: list[int] = []
    lock = threading.Lock()

    def arrive(i: int) -> None:
        with httpx.Client(base_url=base, timeout=120) as client:
            barrier.wait()
            r = client.post(f"/api/studies/{study}/sessions", json={"worker_id": f"CONC{i:04d}"})
        with lock:
            codes.append(r.status_code)

    threads = [threading.Thread(target=arrive, args=(i,)) for i in range(ARRIVALS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return codes


def test_simultaneous_arrivals_stay_balanced(db_url, cache_dir) -> None:
    port = free_port()
    env = {"DATABASE_URL": db_url, "CACHE_DIR": str(cache_dir)}
    if db_url.startswith("postgresql"):
        args = [sys.executable, "-m", "uvicorn", "teamstudy.main:create_app", "--factory",
                "--host", "127.0.0.1", "--port", str(port), "--workers", "3", "--log-level", "warning"]
    else:
        args = [sys.executable, "-m", "uvicorn", "teamstudy.main:create_app", "--factory",
                "--host", "127.0.0.1", "--port", str(port), "--log-level", "warning"]
    proc = start_server(args, env, port)
    try:
        codes = arrive_at_once(f"http://127.0.0.1:{port}", "tasc-nav1")
    finally:
        output = stop_server(proc)
    assert codes == [201] * ARRIVALS, output[-3000:]
    with session_factory(db_url)() as db:
        cells = Counter(s.cell for s in db.scalars(select(StudySession)))
    assert sum(cells.values()) == ARRIVALS
    assert set(cells) == {"value", "equal", "legibility"}
    assert max(cells.values()) - min(cells.values()) <= 1, cells
