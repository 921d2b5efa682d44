"""The post-test questionnaires (Tercio, Tables 2 and 3) through the HTTP API and the form pages:
asked once after the last questionnaire, Table 3 to the human co-leader level only, in each
level's wording; hostile submissions (unknown ids, off-scale points, oversized or control text,
a replayed or skipped page) refused with a 4xx that changes nothing; a reload or the back button
shows the session's own page; and the export's ``section`` column (only when a study in the export
has post-test sections)."""

from __future__ import annotations

import csv
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from sqlalchemy import func, select

from teamstudy.core.settings import REPO_ROOT
from teamstudy.core.text_fields import FREE_TEXT_MAX
from teamstudy.db.engine import session_factory
from teamstudy.db.models import Response, StudySession
from teamstudy.services.catalog import StudyCatalog
from teamstudy.services.export import DECODED_COLUMNS, SURVEY_COLUMNS, export_all
from tests.api.test_mixed_design import _play_to_page
from tests.unit.study.test_post_test import TABLE_2_HUMAN, TABLE_2_OPEN, TABLE_2_ROBOT, TABLE_3_FIRST_LAST
from tests.utils import example_catalog, pilot_client, to_trials

EXAMPLES = REPO_ROOT / "tests" / "unit" / "study" / "examples"
STUDY = "post-test"
CAREFUL = {"questionnaire": {"q14": "4"}, "demographics": {}}
TABLE_2_ANSWERS = {"q22": "5", "q23": "4", "q24": "2", "q25": "Autonomous.\nIt was fastest.",
                   "q26": "=the robot"}
TABLE_3_ANSWERS = {f"q{n}": str(v) for n, v in zip(range(27, 35), (5, 4, 3, 2, 1, 2, 3, 4))}


@pytest.fixture(scope="module")
def post_test_catalog(cache_dir: Path) -> StudyCatalog:
    return example_catalog(cache_dir, "post-test")


@pytest.fixture
def client(db_url: str, cache_dir: Path, post_test_catalog: StudyCatalog) -> Iterator[httpx.Client]:
    with pilot_client(db_url, cache_dir, post_test_catalog) as c:
        yield c


def _session(client: httpx.Client, db_url: str, level: str) -> dict:
    """A new session of ``level`` (arrivals fill the cells in turn, the first at random)."""
    while True:
        r = client.post(f"/api/studies/{STUDY}/sessions", json={})
        assert r.status_code == 201, r.text
        with session_factory(db_url)() as db:
            if db.get(StudySession, r.json()["session_id"]).cell.startswith(level + ":"):
                return r.json()


def _to_post_test(client: httpx.Client, view: dict) -> dict:
    """Play every condition and answer its questionnaire, up to the first post-test page."""
    sid = view["session_id"]
    view = to_trials(client, view)
    while True:
        view = _play_to_page(client, view)
        kind = view["page"]["kind"]
        if kind == "post_test":
            return view
        r = client.post(f"/api/sessions/{sid}/pages/{view['page']['index']}",
                        json={"answers": CAREFUL.get(kind, {})})
        assert r.status_code == 200, r.text
        view = r.json()


def _stored(db_url: str, sid: str) -> tuple[int, int]:
    """(the session's page index, how many answers it has stored)."""
    with session_factory(db_url)() as db:
        index = db.get(StudySession, sid).page_index
        count = db.scalar(select(func.count()).select_from(Response).where(Response.session_id == sid))
    return index, count


def _refused(client: httpx.Client, db_url: str, sid: str, index: int, answers: dict, status: int) -> str:
    before = _stored(db_url, sid)
    r = client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": answers})
    assert r.status_code == status, r.text
    assert _stored(db_url, sid) == before  # nothing stored, nothing moved
    return r.json()["detail"]


def test_the_human_level_answers_table_2_then_table_3_in_its_wording(client, db_url) -> None:
    view = _to_post_test(client, _session(client, db_url, "human"))
    sid, index = view["session_id"], view["page"]["index"]
    form = view["form"]
    assert (form["kind"], form["section"], form["title"]) == ("post_test", "overall_preference",
                                                             "Your overall preference")
    assert "teammate" not in form and form["points"] == 5
    assert [i["text"] for i in form["items"]] == TABLE_2_HUMAN
    assert [(o["id"], o["text"], o["required"]) for o in form["open_questions"]] == [
        ("q25", TABLE_2_OPEN[0], False), ("q26", TABLE_2_OPEN[1], False)]
    # The last questionnaire came just before (its index), and no robot is named on this page.
    assert index == view["page"]["count"] - 4  # then Table 3, demographics, completion
    html = client.get(f"/play/{sid}").text
    assert "<h1>Your overall preference</h1>" in html
    assert "work with the human co-leader again" in html and "PR2" not in html
    assert "the robot you just worked with" not in html
    r = client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": TABLE_2_ANSWERS})
    assert r.status_code == 200, r.text
    form = r.json()["form"]
    assert (form["section"], len(form["items"]), form["open_questions"]) == ("allocation_strategy", 8, [])
    assert (form["items"][0]["text"], form["items"][-1]["text"]) == TABLE_3_FIRST_LAST
    r = client.post(f"/api/sessions/{sid}/pages/{index + 1}", json={"answers": TABLE_3_ANSWERS})
    assert r.status_code == 200 and r.json()["page"]["kind"] == "demographics"
    with session_factory(db_url)() as db:
        rows = db.scalars(select(Response).where(Response.session_id == sid, Response.page == "post_test")
                          .order_by(Response.page_index, Response.id)).all()
    got = [(r.page_index, r.item_id, r.value, r.text, r.condition) for r in rows]
    assert got == [
        (index, "q22", 5, None, None), (index, "q23", 4, None, None), (index, "q24", 2, None, None),
        (index, "q25", None, "Autonomous.\nIt was fastest.", None), (index, "q26", None, "=the robot", None),
    ] + [(index + 1, f"q{n}", v, None, None) for n, v in zip(range(27, 35), (5, 4, 3, 2, 1, 2, 3, 4))]


def test_hostile_submissions_are_refused_and_change_nothing(client, db_url) -> None:
    view = _to_post_test(client, _session(client, db_url, "human"))
    sid, index = view["session_id"], view["page"]["index"]
    ok = {"q22": "5", "q23": "4", "q24": "2"}
    assert _refused(client, db_url, sid, index, {**ok, "q99": "3"}, 422) == (
        "This page has no statements or questions called q99.")
    # Table 3's items are on their own page, not this one.
    assert "called q27" in _refused(client, db_url, sid, index, {**ok, "q27": "3"}, 422)
    for off in ("0", "6", "-1", "3.5", "abc", "٣", "1e0", "9" * 12):
        detail = _refused(client, db_url, sid, index, {**ok, "q22": off}, 422)
        assert detail.startswith("Please choose one of the 5 points of the scale for “If it was the human co-leader's job")
    long = _refused(client, db_url, sid, index, {**ok, "q25": "x" * (FREE_TEXT_MAX + 1)}, 422)
    # The API's body is checked first (the form page's own message is in the form test below).
    assert long == f"answers.q25: the value is {FREE_TEXT_MAX + 1:,} characters long; the most allowed is {FREE_TEXT_MAX:,}"
    assert "control character" in _refused(client, db_url, sid, index, {**ok, "q26": "a\x00b"}, 422)
    assert _refused(client, db_url, sid, index, {"q22": "5", "q25": "Manual."}, 422) == (
        "Please answer every statement before you continue. Not answered yet (2): "
        f"“{TABLE_2_HUMAN[1]}”, “{TABLE_2_HUMAN[2]}”")
    # A skipped page (Table 3's index, or demographics') and a replayed one (the last questionnaire).
    assert _refused(client, db_url, sid, index + 1, {"q27": "1"}, 409) == f"this is page {index}, not page {index + 1}"
    assert _refused(client, db_url, sid, index + 2, {}, 409) == f"this is page {index}, not page {index + 2}"
    assert _refused(client, db_url, sid, index - 1, {"q14": "4"}, 409) == f"this is page {index}, not page {index - 1}"
    r = client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": ok})
    assert r.status_code == 200
    assert _stored(db_url, sid)[0] == index + 1
    # The same submission again (a double click, a replay): refused, nothing stored twice.
    assert _refused(client, db_url, sid, index, ok, 409) == f"this is page {index + 1}, not page {index}"


def test_the_robot_level_gets_table_2_only_in_the_papers_wording(client, db_url) -> None:
    view = _to_post_test(client, _session(client, db_url, "robot"))
    sid, index = view["session_id"], view["page"]["index"]
    assert view["form"]["section"] == "overall_preference"
    assert [i["text"] for i in view["form"]["items"]] == TABLE_2_ROBOT
    assert "called q27" in _refused(client, db_url, sid, index, {"q22": "1", "q23": "1", "q24": "1", "q27": "3"}, 422)
    r = client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": {"q22": "1", "q23": "2", "q24": "3"}})
    assert r.json()["page"]["kind"] == "demographics"


def test_the_form_page_keeps_answers_after_a_refusal_and_a_reload_shows_the_sessions_page(client, db_url) -> None:
    view = _to_post_test(client, _session(client, db_url, "human"))
    sid, index = view["session_id"], view["page"]["index"]
    r = client.post(f"/play/{sid}/pages/{index}", data={**TABLE_2_ANSWERS, "q26": "y" * (FREE_TEXT_MAX + 1)},
                    follow_redirects=False)
    assert r.status_code == 422
    assert f"Your answer to “{TABLE_2_OPEN[1]}” is {FREE_TEXT_MAX + 1:,} characters long" in r.text
    r = client.post(f"/play/{sid}/pages/{index}", data={"q22": "4", "q25": "Kept <b>as typed</b>"},
                    follow_redirects=False)
    assert r.status_code == 422
    html = r.text
    assert 'id="item-q23"' in html and 'class="item missing"' in html and "Please answer this statement." in html
    assert 'name="q22" value="4" checked' in html
    assert "Kept &lt;b&gt;as typed&lt;/b&gt;</textarea>" in html
    assert _stored(db_url, sid) == (index, _stored(db_url, sid)[1])
    # A reload of the form's address, or the back button to it, is the session's own page.
    r = client.get(f"/play/{sid}/pages/{index}", follow_redirects=False)
    assert (r.status_code, r.headers["location"]) == (303, f"/play/{sid}")
    r = client.post(f"/play/{sid}/pages/{index}", data={"q22": "4", "q23": "4", "q24": "4"},
                    follow_redirects=False)
    assert (r.status_code, r.headers["location"]) == (303, f"/play/{sid}")
    # The form sent again (the back button, then Continue): the page the session is on, unchanged.
    before = _stored(db_url, sid)
    r = client.post(f"/play/{sid}/pages/{index}", data={"q22": "1", "q23": "1", "q24": "1"})
    assert r.status_code == 200 and "<h1>How you allocated the work</h1>" in r.text
    assert _stored(db_url, sid) == before == (index + 1, before[1])


def test_the_export_says_which_section_each_answer_belongs_to(client, db_url, tmp_path) -> None:
    human = _to_post_test(client, _session(client, db_url, "human"))
    sid, index = human["session_id"], human["page"]["index"]
    client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": TABLE_2_ANSWERS})
    client.post(f"/api/sessions/{sid}/pages/{index + 1}", json={"answers": TABLE_3_ANSWERS})
    client.post(f"/api/sessions/{sid}/pages/{index + 2}", json={"answers": {}})
    nav1 = client.post("/api/studies/tasc-nav1/sessions", json={}).json()["session_id"]
    assert nav1
    with session_factory(db_url)() as db:
        export_all(db, tmp_path / "all", key=b"k")
        export_all(db, tmp_path / "nav1", study_id="tasc-nav1", key=b"k")
    with open(tmp_path / "all" / "survey.csv", newline="", encoding="utf-8") as fh:
        assert next(csv.reader(fh)) == [*SURVEY_COLUMNS, "section", *DECODED_COLUMNS]
    with open(tmp_path / "all" / "survey.csv", newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh) if r["session_id"] == sid]
    post = [(r["row_type"], r["item_id"], r["raw"], r["scored"], r["text"], r["section"], r["condition"])
            for r in rows if r["page"] == "post_test"]
    assert post == [
        ("item", "q22", "5", "5", "", "overall_preference", ""),
        ("item", "q23", "4", "4", "", "overall_preference", ""),
        ("item", "q24", "2", "2", "", "overall_preference", ""),
        ("item", "q25", "", "", "Autonomous.\nIt was fastest.", "overall_preference", ""),
        ("item", "q26", "", "", "'=the robot", "overall_preference", ""),  # neutralized
    ] + [("item", f"q{n}", str(v), str(v), "", "allocation_strategy", "")
         for n, v in zip(range(27, 35), (5, 4, 3, 2, 1, 2, 3, 4))] + [
        # Table 2's subscale: (5 + 4 + 2) / 3.
        ("subscale", "overall_preference", "", str(11 / 3), "", "overall_preference", ""),
    ]
    # The post-trial questionnaire's rows keep a blank section; its subscale row is as before.
    q = [(r["row_type"], r["item_id"], r["condition"], r["section"]) for r in rows if r["page"] == "questionnaire"]
    assert sorted(q) == sorted([("item", "q14", c, "") for c in ("manual", "semi", "autonomous")]
                               + [("subscale", "fluency", c, "") for c in ("manual", "semi", "autonomous")])
    # An export without a study that has post-test sections has no section column.
    with open(tmp_path / "nav1" / "survey.csv", newline="", encoding="utf-8") as fh:
        assert next(csv.reader(fh)) == [*SURVEY_COLUMNS, *DECODED_COLUMNS]
    with open(tmp_path / "all" / "participants.csv", newline="", encoding="utf-8") as fh:
        me = next(r for r in csv.DictReader(fh) if r["session_id"] == sid)
    assert (me["status"], me["excluded"], me["level"]) == ("completed", "0", "human")


def test_simulated_participants_answer_the_sections_and_are_excluded_by_them_exactly(db_url, tmp_path) -> None:
    """Simulated participants through the real API on a copy of the example whose Table 2 is
    optional and holds an attention item: a post-test page counts for the questionnaire rules."""
    import yaml

    from teamstudy.sim.runner import simulate

    data = yaml.safe_load((EXAMPLES / "post-test.yaml").read_text(encoding="utf-8"))
    table_2 = data["post_test"][0]
    table_2["required"] = False
    table_2["items"].append({"id": "attention", "text": "Please select Disagree for this statement.",
                             "attention_answer": 2})
    study = tmp_path / "post-test.yaml"
    study.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    summary = simulate(study, participants=18, seed=4, misbehave=0.5, database_url=db_url)
    expected = {
        None: "", "refresh": "", "repeat_worker": "",
        # No statement of the study is reversed, so answering "2" to all is no straight-lining; and
        # "Disagree" is what the attention item asks.
        "straight_line": "",
        "fail_attention": "failed_attention_check",
        # Table 2 is optional: its two blanks are accepted (the required questionnaire and Table 3
        # prompt the participant, who answers).
        "incomplete": "incomplete_questionnaire",
    }
    assert {p.behaviour for p in summary.participants} == set(expected)
    with session_factory(db_url)() as db:
        export_all(db, tmp_path / "out", key=b"k")
    with open(tmp_path / "out" / "participants.csv", newline="", encoding="utf-8") as fh:
        rows = {r["session_id"]: r for r in csv.DictReader(fh)}
    with open(tmp_path / "out" / "survey.csv", newline="", encoding="utf-8") as fh:
        survey = [r for r in csv.DictReader(fh) if r["page"] == "post_test" and r["row_type"] == "item"]
    for p in summary.participants:
        row = rows[p.session_id]
        assert (row["status"], row["exclusion_reasons"]) == ("completed", expected[p.behaviour]), p.behaviour
        mine = {(r["section"], r["item_id"]) for r in survey if r["session_id"] == p.session_id}
        sections = {s for s, _ in mine}
        assert sections == ({"overall_preference", "allocation_strategy"} if row["level"] == "human"
                            else {"overall_preference"})
        if row["level"] == "human":  # Table 3 is required: all eight, whatever the behaviour
            assert {i for s, i in mine if s == "allocation_strategy"} == {f"q{n}" for n in range(27, 35)}
        if p.behaviour == "incomplete":
            assert {i for s, i in mine if s == "overall_preference"} == {"q24", "attention"}
