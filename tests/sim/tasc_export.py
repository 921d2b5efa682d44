"""A fixed export of simulated TASC participants (nav 1, nav 2, tower), made on a virtual clock with
seeded ids, so that two runs of the same code give the same bytes.

``tests/sim/test_tasc_export_unchanged.py`` compares a fresh export with the one committed in
``tests/sim/tasc_export/``. That fixture was made on the commit that closed issue 8 (c4c9580, plus
only the injectable clock and id source), before the task plug-in seam: issue 9 asked for an export
made on 1e79bd3, but issue 8 then changed the tower's export on purpose (``drag_ms`` and
``measured_ms`` became ``input``, ``server_ms``, ``page_ms``, ..., ``charged_ms``) and the page
sequence (practice-over and new-teammate pages), so no export of today's code can equal 1e79bd3's.

To make it again (only when an export is meant to change; say why in the commit):
``.venv/bin/python -m tests.sim.tasc_export tests/sim/tasc_export``
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

from teamstudy.core.clock import VirtualClock, use_clock
from teamstudy.core.ids import SeededIds, use_ids
from teamstudy.core.settings import REPO_ROOT, Settings

#: (study, participants, behaviour of each): every TASC study, an honest participant and the
#: misbehaviours that reach other code paths (a refresh mid-trial, failed attention checks).
PLAYS = (
    ("tasc-nav1", (None, "refresh", "fail_attention")),
    ("tasc-nav2", (None, "refresh")),
    ("tasc-tower", (None, "refresh")),
)
#: Every request moves the server's clock on by this much, before it is served.
REQUEST_MS = 350
KEY = b"tasc-export-fixture"


def make_export(out: Path, cache_dir: Path) -> None:
    """Play PLAYS through the real API on a fresh SQLite database and export it to ``out``."""
    from fastapi.testclient import TestClient

    from teamstudy.db.engine import session_factory
    from teamstudy.db.migrate import upgrade
    from teamstudy.main import create_app
    from teamstudy.services.catalog import StudyCatalog
    from teamstudy.services.export import export_all
    from teamstudy.sim.runner import play_session

    studies = REPO_ROOT / "studies"
    with tempfile.TemporaryDirectory() as tmp, use_clock(VirtualClock()) as clock, use_ids(SeededIds(9)):
        url = f"sqlite:///{tmp}/fixture.db"
        upgrade(url)
        settings = Settings(database_url=url, studies_dir=studies, cache_dir=cache_dir,
                            allow_condition_override=True, simulation_key="fixture-key")
        catalog = StudyCatalog.from_directory(studies, cache_dir)
        with TestClient(create_app(settings, catalog), headers={"X-Simulation-Key": "fixture-key"}) as client:
            client.event_hooks = {"request": [lambda request: clock.advance(REQUEST_MS)]}
            for k, (study, behaviours) in enumerate(PLAYS):
                for i, behaviour in enumerate(behaviours):
                    rng = np.random.default_rng([2026, k, i])
                    play_session(client, study, rng, 0.2, behaviour=behaviour,
                                 worker_id=f"FIXTURE{k}{i}")
        with session_factory(url)() as db:
            export_all(db, out, key=KEY)


def files_of(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


if __name__ == "__main__":
    target = Path(sys.argv[1])
    with tempfile.TemporaryDirectory() as cache:
        shutil.rmtree(target, ignore_errors=True)
        make_export(target, Path(cache))
    print("\n".join(f"{name}: {len(data)} bytes" for name, data in files_of(target).items()))
