"""A mixed design through the HTTP API: 12 cells (2 levels x 6 orders) filled in balance, each
level's wording and items on its pages (JSON and HTML), a level-only item and question, and the
export's ``level`` column (only when a study in the export has the factor)."""

from __future__ import annotations

import csv
import itertools
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.services.catalog import StudyCatalog
from teamstudy.services.export import PARTICIPANT_COLUMNS, export_all
from tests.utils import example_catalog, pilot_client, to_trials

EXAMPLES = REPO_ROOT / "tests" / "unit" / "study" / "examples"
ORDERS = [",".join(p) for p in itertools.permutations(["manual", "semi", "autonomous"])]


@pytest.fixture(scope="module")
def mixed_catalog(cache_dir: Path) -> StudyCatalog:
    return example_catalog(cache_dir, "mixed-design")


@pytest.fixture
def mixed(db_url: str, cache_dir: Path, mixed_catalog: StudyCatalog) -> Iterator[httpx.Client]:
    with pilot_client(db_url, cache_dir, mixed_catalog) as c:
        yield c


def _new(client: httpx.Client, **body: str) -> dict:
    r = client.post("/api/studies/mixed-design/sessions", json=body)
    assert r.status_code == 201, r.text
    return r.json()


def _cells(db_url: str) -> dict[str, str]:
    from teamstudy.db.models import StudySession

    with session_factory(db_url)() as db:
        return {s.id: s.cell for s in db.query(StudySession)}


def test_twenty_four_participants_fill_the_twelve_cells_twice(mixed, db_url) -> None:
    ids = [_new(mixed)["session_id"] for _ in range(24)]
    cells = _cells(db_url)
    counts = Counter(cells[i] for i in ids)
    assert counts == {f"{level}:{order}": 2 for level in ("robot", "human") for order in ORDERS}
    # After the first 12 (one each), each level had 6, one per order.
    first = Counter(cells[i].split(":")[0] for i in ids[:12])
    assert first == {"robot": 6, "human": 6}


def test_a_pilot_condition_still_balances_the_level(mixed, db_url) -> None:
    ids = [_new(mixed, condition="semi")["session_id"] for _ in range(4)]
    cells = _cells(db_url)
    assert Counter(cells[i] for i in ids) == {"robot:semi,autonomous,manual": 2, "human:semi,autonomous,manual": 2}


def _level_session(client: httpx.Client, db_url: str, level: str) -> dict:
    """A new session of ``level`` (the 12 cells are filled in turn: a fresh database gives the
    first arrival a random cell, so arrivals are made until one has the level)."""
    while True:
        view = _new(client)
        if _cells(db_url)[view["session_id"]].startswith(level + ":"):
            return view


def _play_to_page(client: httpx.Client, view: dict) -> dict:
    """Play the trials (the participant stays put; the robot reaches the goal) up to the next page."""
    sid = view["session_id"]
    while view["status"] in ("ready", "playing"):
        if view["status"] == "ready":
            view = client.post(f"/api/sessions/{sid}/trials/{view['trial']['index']}/start").json()
            continue
        view = client.post(f"/api/sessions/{sid}/events", json={
            "type": "move", "step_index": view["trial"]["step_index"], "action": "idle"}).json()
    return view


def _finish(client: httpx.Client, view: dict, answers: dict[str, dict[str, str]]) -> list[dict]:
    """Walk a session to its completion page; returns the forms it was shown."""
    sid, forms = view["session_id"], []
    view = to_trials(client, view)
    while view["status"] != "completed":
        view = _play_to_page(client, view)
        if view["status"] == "completed":
            break
        forms.append(view["form"])
        r = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}",
                        json={"answers": answers.get(view["page"]["kind"], {})})
        assert r.status_code == 200, r.text
        view = r.json()
    return forms


def test_each_level_sees_its_wording_and_its_items_then_exports_its_level(mixed, db_url, tmp_path) -> None:
    human = _level_session(mixed, db_url, "human")
    robot = _level_session(mixed, db_url, "robot")
    # The HTML pages read the level's wording.
    consent = mixed.get(f"/play/{human['session_id']}").text
    assert "You will play a short game with a human co-leader" in consent and "{teammate}" not in consent
    assert "short game with a robot," in mixed.get(f"/play/{robot['session_id']}").text
    # A human-level participant is asked q3 and the open question; must answer q3.
    view = _play_to_page(mixed, to_trials(mixed, human))
    form = view["form"]
    assert form["kind"] == "questionnaire"
    assert [(i["id"], i["text"]) for i in form["items"]] == [
        ("q1", "The human co-leader and I worked fluently together."),
        ("q2", "The human co-leader slowed the human co-leader down. Braces stay: {not a placeholder}."),
        ("q3", "I would rather have worked with a robot.")]
    assert [o["id"] for o in form["open_questions"]] == ["roles"]
    page = mixed.get(f"/play/{human['session_id']}").text
    assert "About the human co-leader" in page and "I would rather have worked with a robot." in page
    r = mixed.post(f"/api/sessions/{human['session_id']}/pages/{view['page']['index']}",
                   json={"answers": {"q1": "4", "q2": "2"}})
    assert r.status_code == 422
    assert r.json()["detail"] == ("Please answer this statement before you continue: "
                                  "“I would rather have worked with a robot.”")
    # A robot-level participant is not: q3 is refused as a statement the page does not have.
    view = _play_to_page(mixed, to_trials(mixed, robot))
    assert [i["id"] for i in view["form"]["items"]] == ["q1", "q2"] and view["form"]["open_questions"] == []
    assert view["form"]["items"][1]["text"] == "The robot slowed the human worker down. Braces stay: {not a placeholder}."
    page = mixed.get(f"/play/{robot['session_id']}").text
    assert "About the robot" in page and "rather have worked" not in page
    r = mixed.post(f"/api/sessions/{robot['session_id']}/pages/{view['page']['index']}",
                   json={"answers": {"q1": "4", "q2": "2", "q3": "5"}})
    assert r.status_code == 422 and "q3" in r.json()["detail"]
    # Both to the end: only the robot level has the post-study question.
    human_forms = _finish(mixed, mixed.get(f"/api/sessions/{human['session_id']}").json(), {
        "questionnaire": {"q1": "4", "q2": "2", "q3": "1", "roles": "I fetched."}})
    robot_forms = _finish(mixed, mixed.get(f"/api/sessions/{robot['session_id']}").json(), {
        "questionnaire": {"q1": "4", "q2": "2"}, "post_study": {"choice": "3"}})
    assert [f["kind"] for f in human_forms] == ["questionnaire", "new_teammate"] * 2 + ["questionnaire"]
    assert [f["kind"] for f in robot_forms] == ["questionnaire", "new_teammate"] * 2 + ["questionnaire", "post_study"]
    assert robot_forms[-1]["question"] == "Which way of sharing the work with the robot did you prefer?"
    done = mixed.get(f"/play/{human['session_id']}").text
    assert "The human co-leader was a computer program in both groups." in done
    nav1 = mixed.post("/api/studies/tasc-nav1/sessions", json={}).json()["session_id"]
    with session_factory(db_url)() as db:
        export_all(db, tmp_path / "all", key=b"k")
        export_all(db, tmp_path / "nav1", study_id="tasc-nav1", key=b"k")
    with open(tmp_path / "all" / "participants.csv", newline="", encoding="utf-8") as fh:
        rows = {r["session_id"]: r for r in csv.DictReader(fh)}
    with open(tmp_path / "all" / "participants.csv", newline="", encoding="utf-8") as fh:
        assert next(csv.reader(fh)) == [*PARTICIPANT_COLUMNS, "level"]
    assert rows[human["session_id"]]["level"] == "human" and rows[robot["session_id"]]["level"] == "robot"
    assert rows[human["session_id"]]["cell"].startswith("human:")
    assert rows[human["session_id"]]["excluded"] == rows[robot["session_id"]]["excluded"] == "0"
    assert rows[nav1]["level"] == ""
    # An export without a study that has the factor keeps its columns.
    with open(tmp_path / "nav1" / "participants.csv", newline="", encoding="utf-8") as fh:
        assert next(csv.reader(fh)) == PARTICIPANT_COLUMNS
    with open(tmp_path / "all" / "survey.csv", newline="", encoding="utf-8") as fh:
        survey = [r for r in csv.DictReader(fh) if r["row_type"] == "item"]

    def asked(sid: str, page: str) -> list[str]:
        return sorted({r["item_id"] for r in survey if r["session_id"] == sid and r["page"] == page})

    assert asked(human["session_id"], "questionnaire") == ["q1", "q2", "q3", "roles"]
    assert asked(robot["session_id"], "questionnaire") == ["q1", "q2"]
    assert asked(human["session_id"], "post_study") == [] and asked(robot["session_id"], "post_study") == ["choice"]
