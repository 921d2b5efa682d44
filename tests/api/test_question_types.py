"""Issue 11 §3: typed questions (free text with a length limit, single and multiple choice,
numbers) and the comprehension quiz, through the HTTP API and the form pages, on the example
study tests/unit/study/examples/question-types.yaml. Every bad answer is a 422 that stores
nothing; a wrong quiz attempt is recorded whole; the last one screens the session out; the
export carries the answers (survey.csv) and every attempt (quiz.csv)."""

from __future__ import annotations

import csv
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import QuizAttempt, Response, StudySession
from teamstudy.services.catalog import StudyCatalog
from teamstudy.services.export import export_all
from teamstudy.services.quiz import QUIZ_COLUMNS
from tests.api.test_mixed_design import _play_to_page
from tests.utils import example_catalog, pilot_client

STUDY = "question-types"
RIGHT = {"quiz_goal": "1", "quiz_moves": "1,2", "quiz_cost": "1"}
#: Two of three wrong: the goal (the robot) and the moves (only the participant).
WRONG = {"quiz_goal": "2", "quiz_moves": "1", "quiz_cost": "1"}
QUESTIONNAIRE = {"fluent": "4", "helped": "2", "noticed": "3,1", "rounds": "12", "minutes": "2.50",
                 "one_word": "Helpful"}


@pytest.fixture(scope="module")
def types_catalog(cache_dir: Path) -> StudyCatalog:
    return example_catalog(cache_dir, STUDY)


@pytest.fixture
def client(db_url: str, cache_dir: Path, types_catalog: StudyCatalog) -> Iterator[httpx.Client]:
    with pilot_client(db_url, cache_dir, types_catalog) as c:
        yield c


def _post(client: httpx.Client, sid: str, index: int, answers: dict[str, str]) -> httpx.Response:
    return client.post(f"/api/sessions/{sid}/pages/{index}", json={"answers": answers})


def _to_quiz(client: httpx.Client, **body: object) -> dict:
    view = client.post(f"/api/studies/{STUDY}/sessions", json=body).json()
    for answers in ({}, ) if view["page"]["kind"] == "instructions" else ({"agree": "yes"}, {}):
        view = _post(client, view["session_id"], view["page"]["index"], answers).json()
    assert view["page"]["kind"] == "quiz", view["page"]
    return view


def _attempts(db_url: str, sid: str) -> list[QuizAttempt]:
    with session_factory(db_url)() as db:
        return list(db.scalars(select(QuizAttempt).where(QuizAttempt.session_id == sid)
                               .order_by(QuizAttempt.attempt)))


def _responses(db_url: str, sid: str) -> dict[str, tuple[int | None, str | None]]:
    with session_factory(db_url)() as db:
        return {r.item_id: (r.value, r.text)
                for r in db.scalars(select(Response).where(Response.session_id == sid))}


def _status(db_url: str, sid: str) -> str:
    with session_factory(db_url)() as db:
        return db.get(StudySession, sid).status


def _play_to_questionnaire(client: httpx.Client, view: dict) -> dict:
    """Play the one trial (the participant stays put; the robot reaches the goal)."""
    view = _play_to_page(client, view)
    assert view["page"]["kind"] == "questionnaire", view["page"]
    return view


def test_the_quiz_view_shows_the_questions_but_never_the_answers(client) -> None:
    view = _to_quiz(client)
    form = view["form"]
    assert [q["id"] for q in form["questions"]] == ["quiz_goal", "quiz_moves", "quiz_cost"]
    assert form["questions"][0] == {
        "type": "single_choice", "id": "quiz_goal", "text": "Where must the car go?", "required": True,
        "options": [{"value": 1, "label": "To the green square"}, {"value": 2, "label": "To the robot"},
                    {"value": 3, "label": "Anywhere"}]}
    assert form["questions"][2] | {} == {
        "type": "number", "id": "quiz_cost", "text": "How many points does one move cost?", "min": 0.0,
        "max": 100.0, "integer": True, "required": True}
    assert "correct" not in str(form)
    assert (form["max_attempts"], form["attempts"], form["attempts_left"], form["wrong_last"]) == (2, 0, 2, 0)
    assert form["instructions"][1] == "The car must reach the green square; each move costs one point."


@pytest.mark.parametrize("answers, message", [
    ({**RIGHT, "quiz_goal": "9"}, "Please choose one of the answers listed for “Where must the car go?”."),
    ({**RIGHT, "quiz_moves": "1,4"},
     "Please choose one of the answers listed for “Who moves the car? (tick every one that applies)”."),
    ({**RIGHT, "quiz_cost": "one"}, "Please enter a number for “How many points does one move cost?” "
                                    "(digits only, with a point for decimals, such as 2.5)."),
    ({**RIGHT, "quiz_cost": "0.5"}, "Please enter a whole number for “How many points does one move cost?”."),
    ({**RIGHT, "quiz_cost": "101"}, "Please enter a number from 0 to 100 for “How many points does one move cost?”."),
    ({"quiz_goal": "1", "quiz_cost": "1"}, "Please answer every question before you continue. Not answered "
                                           "yet (1): “Who moves the car? (tick every one that applies)”"),
    ({**RIGHT, "extra": "1"}, "This page has no questions called extra."),
])
def test_a_malformed_quiz_answer_is_a_422_and_no_attempt(client, db_url, answers, message) -> None:
    view = _to_quiz(client)
    sid, index = view["session_id"], view["page"]["index"]
    r = _post(client, sid, index, answers)
    assert r.status_code == 422 and r.json()["detail"] == message
    assert _attempts(db_url, sid) == []
    assert client.get(f"/api/sessions/{sid}").json()["form"]["attempts_left"] == 2


def test_a_wrong_attempt_is_recorded_and_a_right_one_goes_on(client, db_url) -> None:
    view = _to_quiz(client)
    sid, index = view["session_id"], view["page"]["index"]
    r = _post(client, sid, index, WRONG)
    assert r.status_code == 200
    again = r.json()
    assert again["page"]["index"] == index  # still the quiz
    assert (again["form"]["attempts"], again["form"]["attempts_left"], again["form"]["wrong_last"]) == (1, 1, 2)
    r = _post(client, sid, index, {**RIGHT, "quiz_moves": "2,1"})  # any order of the ticks
    assert r.status_code == 200 and r.json()["page"]["index"] == index + 1
    attempts = [(a.attempt, a.answers, a.wrong, a.passed) for a in _attempts(db_url, sid)]
    assert attempts == [(1, {"quiz_goal": 2, "quiz_moves": "1", "quiz_cost": 1}, ["quiz_goal", "quiz_moves"], False),
                        (2, {"quiz_goal": 1, "quiz_moves": "1,2", "quiz_cost": 1}, [], True)]
    assert _status(db_url, sid) == "active"
    assert _post(client, sid, index, RIGHT).status_code == 409  # the quiz is behind


def test_the_last_wrong_attempt_screens_the_session_out(client, db_url) -> None:
    view = _to_quiz(client)
    sid, index = view["session_id"], view["page"]["index"]
    assert _post(client, sid, index, WRONG).status_code == 200
    final = _post(client, sid, index, {**RIGHT, "quiz_cost": "2"}).json()
    assert final["status"] == "screened_out" and final["screened_out_code"] == "SCREENED1"
    assert final["message"].startswith("Thank you for your time.")
    assert "completion_code" not in final
    assert _status(db_url, sid) == "screened_out"
    assert [a.wrong for a in _attempts(db_url, sid)] == [["quiz_goal", "quiz_moves"], ["quiz_cost"]]
    assert _post(client, sid, index, RIGHT).status_code == 409  # over: no third attempt
    page = client.get(f"/play/{sid}").text
    assert "Thank you for your time" in page and "SCREENED1" not in page  # a link participant: no code
    assert "completion code" not in page


def test_a_screened_out_prolific_participant_returns_with_the_screen_out_code(client, db_url) -> None:
    view = _to_quiz(client, platform="prolific", worker_id="5f0c1a2b3c4d5e6f7a8b9c0e",
                    prolific_study_id="S1", prolific_session_id="PS1")
    sid, index = view["session_id"], view["page"]["index"]
    _post(client, sid, index, WRONG)
    _post(client, sid, index, WRONG)
    page = client.get(f"/play/{sid}").text
    assert 'id="screened-out-code">SCREENED1<' in page
    assert 'href="https://app.prolific.com/submissions/complete?cc=SCREENED1"' in page


def test_the_quiz_form_page_says_how_many_were_wrong_and_what_is_left(client, db_url) -> None:
    view = _to_quiz(client)
    sid, index = view["session_id"], view["page"]["index"]
    page = client.get(f"/play/{sid}").text
    assert 'id="quiz-status"' not in page
    assert "The car must reach the green square" in page  # the instructions, again
    r = client.post(f"/play/{sid}/pages/{index}", data={"quiz_goal": "2", "quiz_moves": ["1"], "quiz_cost": "1"},
                    follow_redirects=False)
    assert r.status_code == 303
    page = client.get(f"/play/{sid}").text
    assert "2 of your 3 answers were not right." in page and "You have 1 attempt left." in page
    # Ticked checkboxes arrive as one name sent twice: one answer.
    r = client.post(f"/play/{sid}/pages/{index}", data={"quiz_goal": "1", "quiz_moves": ["2", "1"], "quiz_cost": "1"},
                    follow_redirects=False)
    assert r.status_code == 303
    assert _attempts(db_url, sid)[-1].answers["quiz_moves"] == "1,2"


def test_typed_questions_are_checked_and_stored(client, db_url) -> None:
    view = _play_to_questionnaire(client, _post(client, (v := _to_quiz(client))["session_id"],
                                                v["page"]["index"], RIGHT).json())
    sid, index = view["session_id"], view["page"]["index"]
    form = view["form"]
    assert [(q["id"], q["type"], q["required"]) for q in form["questions"]] == [
        ("helped", "single_choice", True), ("noticed", "multiple_choice", False), ("rounds", "number", True),
        ("minutes", "number", False), ("one_word", "text", True)]
    assert form["questions"][4]["max_length"] == 20
    bad = {**QUESTIONNAIRE, "helped": "7", "one_word": "x" * 21}
    r = _post(client, sid, index, bad)
    assert r.status_code == 422 and r.json()["detail"] == (
        "Please choose one of the answers listed for “How much did the robot help?”. Your answer to "
        "“The robot in one word” is 21 characters long; the most it may be is 20.")
    r = _post(client, sid, index, {k: v for k, v in QUESTIONNAIRE.items() if k not in ("rounds", "one_word")})
    assert r.status_code == 422 and r.json()["detail"] == (
        "Please answer every question before you continue. Not answered yet (2): “How many moves did the "
        "round take?”, “The robot in one word”")
    assert _responses(db_url, sid) == {}
    optional_blank = {k: v for k, v in QUESTIONNAIRE.items() if k not in ("noticed", "minutes")}
    r = _post(client, sid, index, {**optional_blank, "minutes": "  "})
    assert r.status_code == 200, r.text
    assert _responses(db_url, sid) == {"fluent": (4, None), "helped": (2, None), "rounds": (12, None),
                                       "one_word": (None, "Helpful")}


def test_choices_numbers_and_text_round_trip_to_the_export(client, db_url, tmp_path) -> None:
    view = _to_quiz(client)
    sid = view["session_id"]
    _post(client, sid, view["page"]["index"], WRONG)
    view = _play_to_questionnaire(client, _post(client, sid, view["page"]["index"], RIGHT).json())
    assert _post(client, sid, view["page"]["index"], QUESTIONNAIRE).status_code == 200
    with session_factory(db_url)() as db:
        export_all(db, tmp_path, study_id=STUDY, raw_ids=True)
    survey = {r["item_id"]: (r["raw"], r["text"]) for r in csv.DictReader(open(tmp_path / "survey.csv"))
              if r["session_id"] == sid and r["row_type"] == "item"}
    assert survey == {"fluent": ("4", ""), "helped": ("2", ""), "noticed": ("", "1,3"), "rounds": ("12", ""),
                      "minutes": ("", "2.5"), "one_word": ("", "Helpful")}
    with open(tmp_path / "quiz.csv", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == QUIZ_COLUMNS
    mine = [(r["attempt"], r["item_id"], r["answer"], r["correct_answer"], r["correct"], r["attempt_passed"])
            for r in rows if r["session_id"] == sid]
    assert mine == [("1", "quiz_goal", "2", "1", "0", "0"), ("1", "quiz_moves", "1", "1,2", "0", "0"),
                    ("1", "quiz_cost", "1", "1", "1", "0"), ("2", "quiz_goal", "1", "1", "1", "1"),
                    ("2", "quiz_moves", "1,2", "1,2", "1", "1"), ("2", "quiz_cost", "1", "1", "1", "1")]
    assert rows[0]["answered_at"].endswith("+00:00")


def test_an_export_without_a_quiz_has_no_quiz_file(client, db_url, tmp_path) -> None:
    client.post("/api/studies/tasc-nav1/sessions", json={})
    with session_factory(db_url)() as db:
        export_all(db, tmp_path, study_id="tasc-nav1")
    assert not (tmp_path / "quiz.csv").exists()
