"""``assignment.per_cell`` is a target of included participants: the study closes when every cell
has it, a paused or full study turns new arrivals away with a page that explains itself (a 410 or
503 from the API), simulated sessions are never counted nor refused, and two arrivals racing for
the last place never overfill it (SQLite and PostgreSQL)."""

from __future__ import annotations

import threading
from collections import Counter
from datetime import timedelta

import numpy as np
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import select

from teamstudy.core.clock import utcnow
from teamstudy.core.settings import REPO_ROOT, Settings
from teamstudy.db.engine import session_factory
from teamstudy.db.models import EntryLog, StudySession
from teamstudy.main import create_app
from teamstudy.services import sessions
from teamstudy.services.availability import availability, set_paused
from teamstudy.services.catalog import StudyCatalog
from teamstudy.services.errors import StudyUnavailable
from teamstudy.sim.runner import play_session
from teamstudy.study.loader import load_study
from tests.utils import SIM, SIM_KEY

STUDY = "tasc-nav1"  # between subjects: three cells, value, equal and legibility


def small_catalog(cache_dir, per_cell: int) -> StudyCatalog:  # type: ignore[no-untyped-def]
    """Nav 1 with a target of ``per_cell`` included participants per cell."""
    study = load_study(REPO_ROOT / "studies" / f"{STUDY}.yaml")
    study = study.model_copy(update={"assignment": study.assignment.model_copy(update={"per_cell": per_cell})})
    return StudyCatalog({STUDY: study}, cache_dir)


@pytest.fixture
def small(db_url, cache_dir):  # type: ignore[no-untyped-def]
    catalog = small_catalog(cache_dir, 2)
    settings = Settings(database_url=db_url, studies_dir=REPO_ROOT / "studies", cache_dir=cache_dir,
                        simulation_key=SIM_KEY)
    with TestClient(create_app(settings, catalog)) as c:
        yield c, catalog


def arrive(client: TestClient, worker: str):  # type: ignore[no-untyped-def]
    return client.post(f"/api/studies/{STUDY}/sessions", json={"worker_id": worker})


def cells_of(db_url: str, ids: list[str]) -> Counter[str]:
    with session_factory(db_url)() as db:
        return Counter(db.get(StudySession, i).cell for i in ids)  # type: ignore[union-attr]


def set_rows(db_url: str, ids: list[str], **values) -> None:  # type: ignore[no-untyped-def]
    with session_factory(db_url)() as db:
        for i in ids:
            row = db.get(StudySession, i)
            for k, v in values.items():
                setattr(row, k, v)
        db.commit()


def test_the_target_counts_included_participants_and_the_study_closes(small, db_url) -> None:
    client, catalog = small
    first = [arrive(client, f"W{i}").json()["session_id"] for i in range(6)]
    assert cells_of(db_url, first) == {"value": 2, "equal": 2, "legibility": 2}
    # Six leases hold every place: the seventh waits (503, try later), and nothing is stored for it.
    r = arrive(client, "W6")
    assert r.status_code == 503 and r.headers["retry-after"] == "1800"
    assert "taken by a participant who is taking part right now" in r.json()["detail"]

    by_cell: dict[str, list[str]] = {}
    for sid in first:
        by_cell.setdefault(cells_of(db_url, [sid]).most_common(1)[0][0], []).append(sid)
    set_rows(db_url, by_cell["value"], status="completed", included=True, exclusion_reasons=[])
    set_rows(db_url, by_cell["equal"][:1], status="completed", included=True, exclusion_reasons=[])
    set_rows(db_url, by_cell["equal"][1:], status="completed", included=False,
             exclusion_reasons=["failed_attention_check"])
    set_rows(db_url, by_cell["legibility"], last_seen_at=utcnow() - timedelta(minutes=31))  # lapsed
    # Room: value 0, equal 1 (its excluded completion frees a place), legibility 2 (lapsed leases).
    more = [arrive(client, f"X{i}").json()["session_id"] for i in range(3)]
    assert cells_of(db_url, more) == {"legibility": 2, "equal": 1}
    assert arrive(client, "X3").status_code == 503  # the three new ones hold the places

    set_rows(db_url, more, status="completed", included=True, exclusion_reasons=[])
    r = arrive(client, "X4")
    assert r.status_code == 410 and "has all the participants it needs" in r.json()["detail"]
    # A browser gets a page that explains itself and links on; an MTurk preview says so too.
    page = client.get(f"/s/{STUDY}")
    assert page.status_code == 410 and "This study is full" in page.text
    assert page.headers["cache-control"] == "no-store"  # it may reopen
    assert 'href="/"' in page.text and "{" not in page.text.split("<body>")[1]
    preview = client.get(f"/s/{STUDY}?assignmentId=ASSIGNMENT_ID_NOT_AVAILABLE&hitId=H")
    assert preview.status_code == 200 and "This study is full" in preview.text
    started = client.post(f"/s/{STUDY}/start", data={"workerId": "AX5", "assignmentId": "A5", "hitId": "H"},
                          follow_redirects=False)
    assert started.status_code == 410 and "This study is full" in started.text
    # Simulated sessions neither fill the target nor are turned away.
    sim = client.post(f"/api/studies/{STUDY}/sessions", json={"simulated": True}, headers=SIM)
    assert sim.status_code == 201
    with session_factory(db_url)() as db:
        outcomes = Counter(e.outcome for e in db.scalars(select(EntryLog)))
        assert outcomes == {"study_held": 2, "study_full": 2}
        real = db.scalars(select(StudySession).where(StudySession.simulated.is_(False))).all()
        assert len(real) == 9
        assert availability(db, catalog.studies[STUDY]).state == "full"


def test_a_participant_under_way_goes_on_when_the_study_fills_or_pauses(small, db_url) -> None:
    client, _ = small
    view = client.post(f"/s/{STUDY}/start", data={}, follow_redirects=False)
    assert view.status_code == 303
    sid = view.headers["location"].rsplit("/", 1)[1]
    with session_factory(db_url)() as db:
        set_paused(db, STUDY, True)
    assert client.get(f"/s/{STUDY}", follow_redirects=False).status_code == 303  # the cookie resumes
    assert client.get(f"/play/{sid}").status_code == 200
    client.cookies.clear()
    paused = client.get(f"/s/{STUDY}")
    assert paused.status_code == 503 and "This study is paused" in paused.text
    assert f'href="/s/{STUDY}"' in paused.text  # "Try again"
    assert arrive(client, "P1").status_code == 503
    # An MTurk worker under way, in another browser (no cookie), resumes with the platform's ids.
    with session_factory(db_url)() as db:
        set_paused(db, STUDY, False)
    ids = {"workerId": "AMT1", "assignmentId": "ASG1", "hitId": "HIT1"}
    first = client.post(f"/s/{STUDY}/start", data=ids, follow_redirects=False).headers["location"]
    with session_factory(db_url)() as db:
        set_paused(db, STUDY, True)
    client.cookies.clear()
    assert client.get(f"/s/{STUDY}", params=ids).status_code == 200  # the landing page, to press Start
    again = client.post(f"/s/{STUDY}/start", data=ids, follow_redirects=False)
    assert again.status_code == 303 and again.headers["location"] == first
    client.cookies.clear()
    assert client.get(f"/s/{STUDY}", params={**ids, "workerId": "AMT2"}).status_code == 503
    with session_factory(db_url)() as db:
        set_paused(db, STUDY, False)
    assert arrive(client, "P1").status_code == 201


def test_completion_stores_the_exclusion_verdict(client, db_url) -> None:
    client.headers.update(SIM)
    rng = np.random.default_rng(3)
    good = play_session(client, STUDY, rng, 0.0, condition="value")
    bad = play_session(client, STUDY, rng, 0.0, condition="value", behaviour="straight_line")
    with session_factory(db_url)() as db:
        g, b = db.get(StudySession, good["session_id"]), db.get(StudySession, bad["session_id"])
        assert (g.status, g.included, g.exclusion_reasons) == ("completed", True, [])
        assert (b.status, b.included, b.exclusion_reasons) == ("completed", False, ["straight_lining"])


def test_two_arrivals_racing_for_the_last_place_do_not_overfill(db_url, cache_dir) -> None:
    catalog = small_catalog(cache_dir, 1)
    factory = session_factory(db_url)
    with factory() as db:
        for i in range(2):
            sessions.create_session(db, catalog, STUDY, worker_id=f"R{i}")
    barrier = threading.Barrier(2)
    outcomes: list[str] = []
    lock = threading.Lock()

    def race(i: int) -> None:
        with factory() as db:
            barrier.wait()
            try:
                sessions.create_session(db, catalog, STUDY, worker_id=f"RACE{i}")
                outcome = "created"
            except StudyUnavailable as exc:
                outcome = exc.reason
        with lock:
            outcomes.append(outcome)

    threads = [threading.Thread(target=race, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(outcomes) == ["created", "held"]
    with factory() as db:
        cells = Counter(s.cell for s in db.scalars(select(StudySession)))
    assert cells == {"value": 1, "equal": 1, "legibility": 1}


def test_a_pilot_link_plays_a_full_study_until_it_is_paused(db_url, cache_dir) -> None:
    """On a pilot server (``?condition=`` allowed), a condition link opens the landing page and
    starts a session even when every place is held; a pause refuses it as it refuses everyone."""
    catalog = small_catalog(cache_dir, 1)
    settings = Settings(database_url=db_url, studies_dir=REPO_ROOT / "studies", cache_dir=cache_dir,
                        simulation_key=SIM_KEY, allow_condition_override=True)
    with TestClient(create_app(settings, catalog)) as client:
        for i in range(3):
            assert arrive(client, f"P{i}").status_code == 201
        assert arrive(client, "P3").status_code == 503  # every place held
        assert client.get(f"/s/{STUDY}").status_code == 503  # a plain link: full for now
        page = client.get(f"/s/{STUDY}?condition=value")
        assert page.status_code == 200 and "full" not in page.text.lower()
        r = client.post(f"/api/studies/{STUDY}/sessions", json={"worker_id": "P4", "condition": "value"})
        assert r.status_code == 201
        with session_factory(db_url)() as db:
            set_paused(db, STUDY, True)
            db.commit()
        paused = client.get(f"/s/{STUDY}?condition=value")
        assert paused.status_code == 503 and "paused" in paused.text.lower()
