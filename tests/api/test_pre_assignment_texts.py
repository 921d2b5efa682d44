"""Issue 13: no ``{placeholder}`` reaches anyone before a participant has a level.

A study with a between-subjects factor fills its texts' placeholders with the participant's level
(study/wording.py); a level is assigned when the participant presses Start. Everything shown
before that reads the factor's neutral wording (``between_factor.neutral``, see
schema.BetweenFactor), which names no level. The class test below loads every shipped study and
renders every page and output shown without a level, in each state a study can be in (open,
paused, full for now, full): the study list, the landing page, the MTurk preview, the "full" and
"paused" pages (and the refusal the API and the start form give), the "please use a computer"
page, the researcher's dashboard (page, fragment and API), the MTurk HIT's listing and the links
``teamstudy serve`` prints. No ``{name}`` survives in any of them, and the Tercio study reads
"co-leader" there, never one level's "robot co-leader" or "human co-leader" (only the
researcher's per-cell rows, whose level is known, name the title that level's participants read).
"""

from __future__ import annotations

import html
import json
import re
from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient

from teamstudy.cli import _links
from teamstudy.core.settings import REPO_ROOT, Settings
from teamstudy.main import create_app
from teamstudy.recruitment.mturk import HitRequest, hit_parameters
from teamstudy.services.catalog import StudyCatalog
from teamstudy.study.assignment import design_cells
from teamstudy.study.loader import load_studies
from tests.utils import SIM_KEY

#: A placeholder as study/wording.py reads one: ``{name}``.
PLACEHOLDER = re.compile(r"\{[A-Za-z_][A-Za-z0-9_]*\}")
SHIPPED = load_studies(REPO_ROOT / "studies")
TOKEN = "s3cret"
BEARER = {"Authorization": f"Bearer {TOKEN}"}
PREVIEW = "?assignmentId=ASSIGNMENT_ID_NOT_AVAILABLE&hitId=H"
PHONE_UA = ("Mozilla/5.0 (Linux; Android 14; Pixel 8) AppleWebKit/537.36 (KHTML, like Gecko) "
            "Chrome/126.0 Mobile Safari/537.36")
#: Each shipped study's title as it is shown before assignment (written out by hand).
NEUTRAL_TITLES = {
    "tasc-nav1": SHIPPED["tasc-nav1"].title, "tasc-nav2": SHIPPED["tasc-nav2"].title,
    "tasc-tower": SHIPPED["tasc-tower"].title, "chaski-teaming": SHIPPED["chaski-teaming"].title,
    "tercio-authority": "Build the part kits with your co-leader",
}
#: Words of one level that must not be shown to anyone before assignment (the researcher's
#: per-cell rows name their level: they are not for participants).
LEVEL_WORDS = ("robot co-leader", "human co-leader", "Robot co-leader", "Human co-leader")
RESEARCHER_PAGES = ("dashboard", "dashboard fragment", "dashboard API")


def test_only_the_tercio_study_has_placeholders_before_assignment() -> None:
    # The hand-written titles above are the shipped ones, except Tercio's, whose {co_leader} is
    # the defect this issue fixes: a new shipped study is added here on purpose.
    assert set(NEUTRAL_TITLES) == set(SHIPPED)
    assert [sid for sid, s in SHIPPED.items() if PLACEHOLDER.search(s.title)] == ["tercio-authority"]
    assert SHIPPED["tercio-authority"].between_factor.neutral == {"co_leader": "co-leader",  # type: ignore[union-attr]
                                                                  "Co_leader": "Co-leader"}


@pytest.fixture(scope="module")
def one_per_cell(cache_dir) -> StudyCatalog:  # type: ignore[no-untyped-def]
    """The shipped studies with a target of one participant per cell (so that a few arrivals
    fill them) and for desktops only (so that a phone gets the "please use a computer" page)."""
    studies = {sid: s.model_copy(update={
        "assignment": s.assignment.model_copy(update={"per_cell": 1}), "devices": ["desktop"]})
        for sid, s in SHIPPED.items()}
    return StudyCatalog(studies, cache_dir)


@pytest.fixture
def site(db_url, cache_dir, one_per_cell) -> Iterator[TestClient]:  # type: ignore[no-untyped-def]
    settings = Settings(database_url=db_url, studies_dir=REPO_ROOT / "studies", cache_dir=cache_dir,
                        simulation_key=SIM_KEY, researcher_token=TOKEN, pseudonym_key="k")
    with TestClient(create_app(settings, one_per_cell)) as c:
        yield c


def _placeholders(text: str) -> list[str]:
    """The placeholders left in a page or an output (HTML entities read as characters)."""
    return PLACEHOLDER.findall(html.unescape(text))


def _shown_before_assignment(client: TestClient, study_id: str, state: str) -> dict[str, tuple[int, str]]:
    """Every page and answer shown before a participant has a level, by name: (status, text)."""
    start = {"workerId": f"A{state.upper()}", "assignmentId": f"AS-{state}", "hitId": "H"}
    pages = {
        "study list": client.get("/"),
        "landing": client.get(f"/s/{study_id}"),
        "MTurk preview": client.get(f"/s/{study_id}{PREVIEW}"),
        "phone: landing": client.get(f"/s/{study_id}", headers={"User-Agent": PHONE_UA}),
        "phone: start refused": client.post(f"/s/{study_id}/start", data=start,
                                            headers={"User-Agent": PHONE_UA}, follow_redirects=False),
        "dashboard": client.get("/researcher/"),
        "dashboard fragment": client.get("/researcher/progress"),
        "dashboard API": client.get("/api/researcher/studies", headers=BEARER),
    }
    if state != "open":  # a refusal: the API's and the start form's (the page it renders)
        pages["API: new session refused"] = client.post(f"/api/studies/{study_id}/sessions",
                                                        json={"worker_id": f"W{state}"})
    return {name: (r.status_code, r.text) for name, r in pages.items()}


def _arrive_in_every_cell(client: TestClient, study_id: str) -> list[str]:
    """One real participant per cell (the target of one_per_cell): every place is then held."""
    ids = []
    for k, _ in enumerate(design_cells(SHIPPED[study_id])):
        r = client.post(f"/api/studies/{study_id}/sessions", json={"worker_id": f"WORKER{k}"})
        assert r.status_code == 201, r.text
        ids.append(r.json()["session_id"])
    return ids


@pytest.mark.parametrize("study_id", sorted(SHIPPED))
def test_no_placeholder_is_shown_before_a_participant_has_a_level(site, db_url, study_id) -> None:  # type: ignore[no-untyped-def]
    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import StudySession

    assert site.post("/researcher/login", data={"token": TOKEN}, follow_redirects=False).status_code == 303
    title = NEUTRAL_TITLES[study_id]
    shown: dict[str, dict[str, tuple[int, str]]] = {"open": _shown_before_assignment(site, study_id, "open")}
    assert site.post(f"/api/researcher/studies/{study_id}/pause", headers=BEARER).status_code == 200
    shown["paused"] = _shown_before_assignment(site, study_id, "paused")
    assert site.post(f"/api/researcher/studies/{study_id}/reopen", headers=BEARER).status_code == 200
    ids = _arrive_in_every_cell(site, study_id)
    shown["held"] = _shown_before_assignment(site, study_id, "held")
    with session_factory(db_url)() as db:
        for sid in ids:
            row = db.get(StudySession, sid)
            row.status, row.included, row.exclusion_reasons = "completed", True, []  # type: ignore[union-attr]
        db.commit()
    shown["full"] = _shown_before_assignment(site, study_id, "full")

    # The pages are the ones meant (their status), and they carry the neutral title.
    statuses = {state: {name: status for name, (status, _) in pages.items()} for state, pages in shown.items()}
    # A phone's landing page: "please use a computer" while the study is open, else the page that
    # says it is closed (the study's state comes first); its start form: "please use a computer".
    common = {"study list": 200, "MTurk preview": 200, "phone: start refused": 403, "dashboard": 200,
              "dashboard fragment": 200, "dashboard API": 200}
    assert statuses == {
        "open": {**common, "landing": 200, "phone: landing": 200},
        "paused": {**common, "landing": 503, "phone: landing": 503, "API: new session refused": 503},
        "held": {**common, "landing": 503, "phone: landing": 503, "API: new session refused": 503},
        "full": {**common, "landing": 410, "phone: landing": 410, "API: new session refused": 410},
    }
    assert "Please use a computer for this study" in shown["open"]["phone: landing"][1]
    assert "Please use a computer for this study" in shown["full"]["phone: start refused"][1]
    for state, pages in shown.items():
        for name, (_, text) in pages.items():
            assert _placeholders(text) == [], f"{study_id}, {state}, {name}: {_placeholders(text)}"
            if name not in RESEARCHER_PAGES:
                assert not [w for w in LEVEL_WORDS if w in html.unescape(text)], f"{study_id}, {state}, {name}"
    reads = {state: [name for name, (_, text) in pages.items() if title in html.unescape(text)]
             for state, pages in shown.items()}
    assert reads["open"] == ["study list", "landing", "MTurk preview", "phone: landing",
                             "phone: start refused", "dashboard", "dashboard fragment", "dashboard API"]
    for state in ("paused", "held", "full"):  # the refusals name the study too
        assert reads[state] == [*reads["open"], "API: new session refused"], state
    progress = {s["id"]: s for s in json.loads(shown["open"]["dashboard API"][1])}
    assert {sid: s["title"] for sid, s in progress.items()} == NEUTRAL_TITLES
    # A cell's row, whose level is known, names the title its participants read.
    level_titles = {(c["level"], c["level_title"]) for c in progress[study_id]["cells"]}
    if study_id == "tercio-authority":
        assert level_titles == {("robot", "Build the part kits with your robot co-leader"),
                                ("human", "Build the part kits with your human co-leader")}
        fragment = html.unescape(shown["open"]["dashboard fragment"][1])
        assert fragment.count('<span class="level-title">Build the part kits with your human co-leader</span>') == 6
    else:
        assert level_titles == {(None, None)}
    full_page = html.unescape(shown["full"]["landing"][1])
    assert f"“{title}” has all the participants it needs" in full_page
    paused_page = html.unescape(shown["paused"]["landing"][1])
    assert f"The researcher has paused “{title}”" in paused_page


def test_the_tercio_landing_page_reads_the_neutral_instructions(client) -> None:  # type: ignore[no-untyped-def]
    page = html.unescape(client.get("/s/tercio-authority").text)
    assert "<h1>Build the part kits with your co-leader</h1>" in page
    assert ("You work with a co-leader, who only fetches, and an assistant, who fetches and builds. "
            "The co-leader schedules the team") in page
    assert "so that the co-leader learns how long each takes you" in page
    assert "in one round the co-leader decides everything" in page


def test_the_mturk_listing_and_the_printed_links_read_the_neutral_title() -> None:
    listings = {sid: hit_parameters(s, HitRequest(url=f"https://study.example.org/s/{sid}", reward="1.50",
                                                  assignments=10)) for sid, s in SHIPPED.items()}
    for sid, listing in listings.items():
        texts = [listing["Title"], listing["Description"], listing["Keywords"]]
        assert [t for t in texts if PLACEHOLDER.search(t)] == [], sid
        assert listing["Title"] == NEUTRAL_TITLES[sid]
    lines = _links(Settings(studies_dir=REPO_ROOT / "studies"), "127.0.0.1", 8000)
    assert [line for line in lines if PLACEHOLDER.search(line)] == []
    assert "  Build the part kits with your co-leader: http://127.0.0.1:8000/s/tercio-authority" in lines
    assert sorted(lines) == sorted(f"  {NEUTRAL_TITLES[sid]}: http://127.0.0.1:8000/s/{sid}" for sid in SHIPPED)


def test_error_pages_under_a_study_link_name_the_study_neutrally(site) -> None:  # type: ignore[no-untyped-def]
    assert site.post("/api/researcher/studies/tercio-authority/pause", headers=BEARER).status_code == 200
    refused = site.post("/s/tercio-authority/start", data={"workerId": "AW1"}, follow_redirects=False)
    missing = site.get("/s/tercio-authority/no-such-page")
    assert (refused.status_code, missing.status_code) == (503, 404)
    assert _placeholders(refused.text) == [] and _placeholders(missing.text) == []
