"""Typed questions and the comprehension quiz in Chromium at 1366×768 and 390×844 (issue 11 §3), on
the example study tests/unit/study/examples/question-types.yaml: the quiz failed once (told how
many answers were wrong and that one attempt is left, the instructions above), then passed; the
questionnaire's choice, number and text questions, a refused number named and every answer kept,
then stored as the server read them; a second participant screened out after two wrong attempts.
Every page is checked by axe, for sideways overflow and for text too small (page_audit)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from playwright.sync_api import Page, expect

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.db.models import QuizAttempt, Response, StudySession
from tests.conftest import AppServer
from tests.e2e.page_audit import PageAudit
from tests.utils import SIM_KEY

EXAMPLES = REPO_ROOT / "tests" / "unit" / "study" / "examples"
SIZES = {"laptop": {"width": 1366, "height": 768}, "phone": {"width": 390, "height": 844}}
STUDY = "question-types"


@pytest.fixture(scope="module")
def server(app_server: AppServer) -> Iterator[tuple[str, str]]:
    """`teamstudy serve` with the example studies (question-types.yaml among them)."""
    with app_server("questiontypes", STUDIES_DIR=str(EXAMPLES), SIMULATION_KEY=SIM_KEY) as served:
        yield served


@pytest.fixture
def audit(tmp_path: Path) -> PageAudit:
    return PageAudit(tmp_path)


def at_quiz(base: str) -> str:
    """A new session past its instructions: on the quiz page."""
    view = httpx.post(f"{base}/api/studies/{STUDY}/sessions", json={}).json()
    sid = view["session_id"]
    view = httpx.post(f"{base}/api/sessions/{sid}/pages/{view['page']['index']}", json={"answers": {}}).json()
    assert view["page"]["kind"] == "quiz"
    return sid


def to_questionnaire(db_url: str, sid: str) -> None:
    """Move a session past its one trial (as if played) to the questionnaire."""
    with session_factory(db_url)() as db:
        s = db.get(StudySession, sid)
        s.page_index = next(i for i, p in enumerate(s.pages) if p["kind"] == "questionnaire")
        s.current_trial = 1
        db.commit()


def answer_quiz(page: Page, goal: str, moves: list[str], cost: str) -> None:
    page.get_by_role("group", name="Where must the car go?").get_by_role("radio", name=goal).check()
    who = page.get_by_role("group", name="Who moves the car? (tick every one that applies)")
    for box in ("You", "The robot", "Nobody"):
        who.get_by_role("checkbox", name=box, exact=True).set_checked(box in moves)
    page.get_by_label("How many points does one move cost?").fill(cost)
    page.click("#continue")


def attempts(db_url: str, sid: str) -> list[tuple[int, list[str], bool]]:
    with session_factory(db_url)() as db:
        return [(a.attempt, a.wrong, a.passed) for a in
                db.query(QuizAttempt).filter(QuizAttempt.session_id == sid).order_by(QuizAttempt.attempt)]


def stored(db_url: str, sid: str) -> dict[str, tuple[int | None, str | None]]:
    with session_factory(db_url)() as db:
        return {r.item_id: (r.value, r.text) for r in db.query(Response).filter(Response.session_id == sid)}


@pytest.mark.parametrize("size", SIZES)
def test_a_participant_fails_then_passes_the_quiz_and_answers_every_type(
        page: Page, server, size: str, audit: PageAudit) -> None:
    base, db_url = server
    page.set_viewport_size(SIZES[size])
    sid = at_quiz(base)
    page.goto(f"{base}/play/{sid}")
    expect(page.get_by_role("heading", name="Check your understanding")).to_be_visible()
    expect(page.locator(".quiz-instructions li")).to_have_count(2)
    audit.check(page, STUDY, "quiz")
    answer_quiz(page, "To the robot", ["You"], "1")  # two of three wrong
    status = page.locator("#quiz-status")
    expect(status).to_contain_text("2 of your 3 answers were not right.")
    expect(status).to_contain_text("You have 1 attempt left.")
    audit.check(page, STUDY, "quiz-retry")
    assert attempts(db_url, sid) == [(1, ["quiz_goal", "quiz_moves"], False)]
    answer_quiz(page, "To the green square", ["You", "The robot"], "1")
    expect(page.locator("#quiz-status")).to_have_count(0)  # on to the trials
    assert attempts(db_url, sid)[-1] == (2, [], True)

    to_questionnaire(db_url, sid)
    page.goto(f"{base}/play/{sid}")
    expect(page.get_by_role("heading", name="About this round")).to_be_visible()
    audit.check(page, STUDY, "questionnaire")
    page.get_by_role("group", name="The robot and I worked fluently together.").get_by_role(
        "radio", name="Agree", exact=True).check()
    page.get_by_role("group", name="How much did the robot help?").get_by_role("radio", name="A lot").check()
    noticed = page.get_by_role("group", name="What did you notice about the robot? (optional)")
    noticed.get_by_role("checkbox", name="It waited for me").check()
    noticed.get_by_role("checkbox", name="It took a long way").check()
    page.get_by_label("How many moves did the round take?").fill("80")  # over its max of 50
    page.get_by_label("About how long did the round feel, in minutes? (optional)").fill("2.5")
    word = page.get_by_label("The robot in one word")
    word.fill("x" * 30)
    expect(word).to_have_value("x" * 20)  # the box takes no more than the server would
    word.fill("Helpful")
    page.click("#continue")
    expect(page.get_by_role("alert")).to_have_text(
        "Please enter a number from 1 to 50 for “How many moves did the round take?”.")
    # Every answer comes back as it was given.
    expect(noticed.get_by_role("checkbox", name="It waited for me")).to_be_checked()
    expect(noticed.get_by_role("checkbox", name="It went first")).not_to_be_checked()
    expect(noticed.get_by_role("checkbox", name="It took a long way")).to_be_checked()
    expect(page.get_by_label("How many moves did the round take?")).to_have_value("80")
    expect(page.locator(".missing")).to_have_count(1)  # the refused answer, marked beside it
    expect(page.locator("#question-rounds .missing-note")).to_have_text("Please check this answer.")
    expect(page.get_by_label("How many moves did the round take?")).to_have_attribute("aria-invalid", "true")
    expect(page.get_by_label("The robot in one word")).to_have_value("Helpful")
    audit.check(page, STUDY, "questionnaire-refused")
    assert stored(db_url, sid) == {}
    page.get_by_label("How many moves did the round take?").fill("12")
    page.click("#continue")
    expect(page.get_by_role("heading", name="A few more questions")).to_be_visible()
    assert stored(db_url, sid) == {"fluent": (4, None), "helped": (2, None), "noticed": (None, "1,3"),
                                   "rounds": (12, None), "minutes": (None, "2.5"), "one_word": (None, "Helpful")}
    audit.check(page, STUDY, "post-test")
    page.get_by_role("group", name="Have you played a game like this before? (optional)").get_by_role(
        "radio", name="No").check()
    page.click("#continue")
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    assert stored(db_url, sid)["played_before"] == (0, None)
    assert not audit.findings, "\n".join(map(str, audit.findings))


def test_two_wrong_attempts_end_the_study_politely(page: Page, server, audit: PageAudit) -> None:
    base, db_url = server
    page.set_viewport_size(SIZES["phone"])
    sid = at_quiz(base)
    page.goto(f"{base}/play/{sid}")
    answer_quiz(page, "Anywhere", ["You", "The robot"], "1")
    expect(page.locator("#quiz-status")).to_contain_text("1 of your 3 answers was not right.")
    answer_quiz(page, "To the green square", ["You", "The robot"], "5")
    expect(page.get_by_role("heading", name="Thank you for your time")).to_be_visible()
    expect(page.locator("#screened-out-message")).to_contain_text("cannot continue with this study")
    audit.check(page, STUDY, "screened-out")
    page.goto(f"{base}/play/{sid}")  # a reload, or the link again: the same end
    expect(page.get_by_role("heading", name="Thank you for your time")).to_be_visible()
    with session_factory(db_url)() as db:
        assert db.get(StudySession, sid).status == "screened_out"
    assert [a[1] for a in attempts(db_url, sid)] == [["quiz_goal"], ["quiz_cost"]]
    assert not audit.findings, "\n".join(map(str, audit.findings))
