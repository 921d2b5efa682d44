"""Helpers that walk a session through its form pages, as a participant's browser would."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Step

# The simulation key of the test servers, and the header that carries it: only such a client may
# set the fields that belong to the server (simulated, seed, participant_id, drag_ms).
SIM_KEY = "test-simulation-key"
SIM = {"X-Simulation-Key": SIM_KEY}

FORM_ANSWERS = {"consent": {"agree": "yes"}, "instructions": {}}


def to_trials(client, view: dict) -> dict:
    """Submit consent and instructions until the session shows its next trial."""
    sid = view["session_id"]
    while view["status"] == "page" and view["page"]["kind"] in FORM_ANSWERS:
        r = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}",
                        json={"answers": FORM_ANSWERS[view["page"]["kind"]]})
        assert r.status_code == 200, r.text
        view = r.json()
    return view


def steps_of(db_url: str, sid: str, actor: str | None = None) -> list[Step]:
    """The stored steps of a session (only ``actor``'s when given), in the order they were made:
    by trial, step and row."""
    query = select(Step).where(Step.session_id == sid)
    if actor is not None:
        query = query.where(Step.actor == actor)
    with session_factory(db_url)() as db:
        return list(db.scalars(query.order_by(Step.trial_index, Step.step_index, Step.id)))


#: The example studies of the unit tests (tests/unit/study/examples).
EXAMPLES = Path(__file__).parent / "unit" / "study" / "examples"


def example_catalog(cache_dir: Path, example: str):  # type: ignore[no-untyped-def]
    """A catalog of one example study (``<example>.yaml`` in EXAMPLES) beside the shipped nav 1,
    so that an export holds a study with the example's feature and one without."""
    from teamstudy.core.settings import REPO_ROOT
    from teamstudy.services.catalog import StudyCatalog
    from teamstudy.study.loader import load_study

    studies = {example: load_study(EXAMPLES / f"{example}.yaml"),
               "tasc-nav1": load_study(REPO_ROOT / "studies" / "tasc-nav1.yaml")}
    return StudyCatalog(studies, cache_dir)


@contextmanager
def pilot_client(db_url: str, cache_dir: Path, catalog) -> Iterator:  # type: ignore[no-untyped-def]
    """A test client of the app on ``catalog``: a pilot server that knows the simulation key."""
    from fastapi.testclient import TestClient

    from teamstudy.core.settings import Settings
    from teamstudy.main import create_app

    settings = Settings(database_url=db_url, studies_dir=EXAMPLES, cache_dir=cache_dir,
                        allow_condition_override=True, simulation_key=SIM_KEY)
    with TestClient(create_app(settings, catalog)) as c:
        yield c
