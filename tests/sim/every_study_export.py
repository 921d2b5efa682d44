"""An export that holds a simulated participant of every shipped study (nav 1, nav 2, the tower,
Chaski and Tercio), played through the real API on a virtual clock, for the tests that check
the export's files against docs/data-dictionary.md.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from teamstudy.core.clock import VirtualClock, use_clock
from teamstudy.core.settings import REPO_ROOT, Settings

#: The shipped studies, by file: every one is in the export.
SHIPPED = tuple(sorted(p.stem for p in (REPO_ROOT / "studies").glob("*.yaml")))
#: Every request moves the server's clock on by this much, before it is served.
REQUEST_MS = 350
KEY = b"every-study-export"


def export_every_study(out: Path, cache_dir: Path, *, participants: int = 1) -> None:
    """Play ``participants`` simulated participants of every shipped study on a fresh SQLite
    database and export them all to ``out``."""
    from fastapi.testclient import TestClient

    from teamstudy.db.engine import session_factory
    from teamstudy.db.migrate import upgrade
    from teamstudy.main import create_app
    from teamstudy.services.catalog import StudyCatalog
    from teamstudy.services.export import export_all
    from teamstudy.sim.runner import play_session

    studies = REPO_ROOT / "studies"
    with tempfile.TemporaryDirectory() as tmp, use_clock(VirtualClock(1_797_000_000_000)) as clock:
        url = f"sqlite:///{tmp}/every.db"
        upgrade(url)
        settings = Settings(database_url=url, studies_dir=studies, cache_dir=cache_dir,
                            simulation_key="every-key")
        catalog = StudyCatalog.from_directory(studies, cache_dir)
        with TestClient(create_app(settings, catalog), headers={"X-Simulation-Key": "every-key"}) as client:
            client.event_hooks = {"request": [lambda request: clock.advance(REQUEST_MS)]}
            for k, study in enumerate(SHIPPED):
                for i in range(participants):
                    play_session(client, study, np.random.default_rng([2026, 12, k, i]), 0.1,
                                 worker_id=f"EVERY{k}{i}", pass_time=clock.advance)
        with session_factory(url)() as db:
            export_all(db, out, key=KEY)


if __name__ == "__main__":
    import sys
    import time

    start = time.monotonic()
    with tempfile.TemporaryDirectory() as cache:
        export_every_study(Path(sys.argv[1]), Path(cache))
    print(f"{time.monotonic() - start:.1f} s")
