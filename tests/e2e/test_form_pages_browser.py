"""The form pages in Chromium as participants see them, at 390×844 (a phone), 1024×640 and
1280×800: every page without horizontal scrolling, the questionnaire's points as labelled radios
that wrap, blanks named and kept, a mistyped age kept, the keyboard on the scale, and the polite
page a phone gets from a desktop-only study."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from playwright.sync_api import Browser, Page, expect

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.db.models import Response, StudySession
from tests.conftest import AppServer

SIZES = {"phone": (390, 844), "small-laptop": (1024, 640), "laptop": (1280, 800)}
PHONE = {"viewport": {"width": 390, "height": 844}, "is_mobile": True, "has_touch": True,
         "user_agent": "Mozilla/5.0 (Linux; Android 14; Pixel 8) AppleWebKit/537.36 (KHTML, like Gecko) "
                       "Chrome/126.0 Mobile Safari/537.36"}
NO_SIDEWAYS_SCROLL = "document.documentElement.scrollWidth <= window.innerWidth"
STATEMENTS = {
    "mr1": "The robot perceived accurately which goal I was driving to.",
    "cja1": "The robot was lazy.",
    "cms2": "The robot did not cooperate with me.",
}


def session_at(base: str, db_url: str, study: str, kind: str, condition: str | None = None) -> str:
    """A new session of ``study`` moved to its first page of ``kind`` (as if the earlier ones were done)."""
    body = {"condition": condition} if condition else {}
    sid = httpx.post(f"{base}/api/studies/{study}/sessions", json=body).json()["session_id"]
    with session_factory(db_url)() as db:
        s = db.get(StudySession, sid)
        s.page_index = next(i for i, p in enumerate(s.pages) if p["kind"] == kind)
        if kind == "complete":
            s.status = "completed"
        db.commit()
    return sid


def fits(page: Page) -> None:
    """No horizontal scrolling, and nothing that the participant must reach sticks out sideways."""
    assert page.evaluate(NO_SIDEWAYS_SCROLL), page.url
    widest = page.evaluate("""Math.max(...[...document.querySelectorAll('label, button, a, input, textarea, legend')]
                              .map((e) => e.getBoundingClientRect().right))""")
    assert widest <= page.viewport_size["width"], (page.url, widest)


@pytest.mark.parametrize("size", SIZES)
def test_every_form_page_fits_the_screen(page: Page, live_server, size: str, tmp_path: Path) -> None:
    base, db_url = live_server
    page.set_viewport_size(dict(zip(("width", "height"), SIZES[size])))
    for kind in ("consent", "instructions", "practice_over", "questionnaire", "new_teammate", "post_study",
                 "demographics", "complete"):
        sid = session_at(base, db_url, "tasc-tower", kind)
        page.goto(f"{base}/play/{sid}")
        expect(page.locator("h1")).to_be_visible()
        fits(page)
        page.screenshot(path=str(tmp_path / f"tower-{kind}-{size}.png"), full_page=True)


@pytest.mark.parametrize("size", SIZES)
def test_the_questionnaire_reflows_names_the_blanks_and_keeps_the_answers(
        page: Page, live_server, size: str, tmp_path: Path) -> None:
    base, db_url = live_server
    width, height = SIZES[size]
    page.set_viewport_size({"width": width, "height": height})
    sid = session_at(base, db_url, "tasc-nav1", "questionnaire")
    page.goto(f"{base}/play/{sid}")
    expect(page.get_by_role("heading", name="About the robot teammate you just played with")).to_be_visible()
    fits(page)
    items = page.locator("fieldset.item")
    assert items.count() == 10
    # Every point of every statement is on screen (a phone stacks them, wider screens line them up).
    points = page.evaluate("""[...document.querySelectorAll('fieldset.item')].map((f) =>
        [...f.querySelectorAll('label')].map((l) => { const r = l.getBoundingClientRect();
                                                      return [Math.round(r.left), Math.round(r.top)]; }))""")
    assert all(len(p) == 5 and min(x for x, _ in p) >= 0 for p in points)
    rows = {len({top for _, top in p}) for p in points}
    assert rows == ({5} if size == "phone" else {1}), rows  # one point per line on a phone, one row otherwise
    page.screenshot(path=str(tmp_path / f"questionnaire-{size}.png"), full_page=True)
    texts = page.locator("fieldset.item legend .statement").all_inner_texts()
    for item_text in texts:
        if item_text in (STATEMENTS["cja1"], STATEMENTS["cms2"]):
            continue  # left blank
        answer = "Disagree" if "select Disagree" in item_text else "Agree"
        # Each radio is named by its point, inside the group named by its statement.
        page.get_by_role("group", name=item_text).get_by_role("radio", name=answer, exact=True).check()
    page.click("#continue")
    alert = page.get_by_role("alert")
    expect(alert).to_contain_text("Not answered yet (2):")
    expect(alert).to_contain_text(f"“{STATEMENTS['cja1']}”, “{STATEMENTS['cms2']}”")
    expect(page.locator("fieldset.missing")).to_have_count(2)
    expect(page.locator("#item-cja1 .missing-note")).to_have_text("Please answer this statement.")
    lazy = page.get_by_role("group", name=STATEMENTS["cja1"])
    expect(page.get_by_role("group", name=STATEMENTS["mr1"]).get_by_role("radio", name="Agree", exact=True)).to_be_checked()
    fits(page)
    page.screenshot(path=str(tmp_path / f"questionnaire-refused-{size}.png"), full_page=True)
    lazy.get_by_role("radio", name="Strongly disagree").check()
    page.get_by_role("group", name=STATEMENTS["cms2"]).get_by_role("radio", name="Disagree", exact=True).check()
    page.click("#continue")
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    with session_factory(db_url)() as db:
        answers = {r.item_id: r.value for r in db.query(Response).filter(Response.session_id == sid)}
    assert answers == {"mr1": 4, "mr2": 4, "mr3": 4, "cja1": 1, "cja2": 4, "check": 2, "cms1": 4,
                       "cms2": 2, "cms3": 4, "cms4": 4}


def test_the_scale_works_with_the_keyboard(page: Page, live_server) -> None:
    base, db_url = live_server
    sid = session_at(base, db_url, "tasc-nav1", "questionnaire")
    page.goto(f"{base}/play/{sid}")
    first = page.get_by_role("group", name=STATEMENTS["mr1"])
    first.get_by_role("radio", name="Strongly disagree").focus()
    page.keyboard.press("Space")
    page.keyboard.press("ArrowRight")
    page.keyboard.press("ArrowRight")
    expect(first.get_by_role("radio", name="Neither agree nor disagree")).to_be_checked()
    page.keyboard.press("Tab")  # on to the next statement's group
    assert page.evaluate("document.activeElement.name") == "mr2"


def test_a_mistyped_age_is_kept_with_a_friendly_message(page: Page, live_server) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 390, "height": 844})
    sid = session_at(base, db_url, "tasc-nav1", "demographics")
    page.goto(f"{base}/play/{sid}")
    page.fill("#age", "17")
    page.get_by_role("radio", name="Non-binary").check()
    page.fill("#gender_text", "as I like")
    page.click("#finish")
    expect(page.get_by_role("alert")).to_have_text("Please enter your age as a number from 18 to 120.")
    expect(page.locator("#age")).to_have_value("17")
    expect(page.get_by_role("radio", name="Non-binary")).to_be_checked()
    expect(page.locator("#gender_text")).to_have_value("as I like")
    page.fill("#age", "thirty")  # what a number field would have dropped
    page.click("#finish")
    expect(page.locator("#age")).to_have_value("thirty")
    page.fill("#age", "30")
    page.click("#finish")
    expect(page.get_by_role("heading", name="All done: thank you!")).to_be_visible()
    expect(page.locator("#debrief")).to_contain_text("Thank you for taking part!")


def test_a_get_on_a_form_address_goes_back_to_the_page(page: Page, live_server) -> None:
    base, db_url = live_server
    sid = session_at(base, db_url, "tasc-nav1", "demographics")
    page.goto(f"{base}/play/{sid}")
    page.fill("#age", "5")
    page.click("#finish")
    expect(page.get_by_role("alert")).to_be_visible()
    page.goto(page.url)  # the refused page's address, opened again: no raw error, the page itself
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    page.goto(f"{base}/s/tasc-nav1/start")
    expect(page.get_by_role("heading", name="Drive the car together")).to_be_visible()
    page.goto(f"{base}/no/such/page")
    expect(page.get_by_role("heading", name="This page does not exist")).to_be_visible()
    page.goto(f"{base}/api/sessions/{sid}x")  # a browser never sees the API's JSON
    expect(page.get_by_role("heading", name="This page does not exist")).to_be_visible()
    expect(page.locator("p.error")).to_contain_text("there is nothing to read here")


@pytest.fixture(scope="module")
def desktop_only(tmp_path_factory: pytest.TempPathFactory, app_server: AppServer) -> Iterator[str]:
    """`teamstudy serve` with a copy of nav 1 that declares ``devices: [desktop]``."""
    studies = tmp_path_factory.mktemp("desktop") / "studies"
    studies.mkdir()
    text = (REPO_ROOT / "studies" / "tasc-nav1.yaml").read_text()
    (studies / "tasc-nav1.yaml").write_text(text.replace("\ndesign: between\n", "\ndesign: between\ndevices: [desktop]\n"))
    with app_server("desktop", STUDIES_DIR=str(studies)) as (base, _):
        yield base


def test_a_phone_is_asked_to_use_a_computer_and_the_shipped_studies_take_phones(
        browser: Browser, desktop_only: str, live_server, tmp_path: Path) -> None:
    phone = browser.new_context(**PHONE)
    try:
        page = phone.new_page()
        page.goto(f"{desktop_only}/s/tasc-nav1?workerId=PHONE1&assignmentId=A1&hitId=H1"
                  "&turkSubmitTo=https://workersandbox.mturk.com")
        expect(page.get_by_role("heading", name="Please use a computer for this study")).to_be_visible()
        expect(page.locator("#start")).to_have_count(0)
        expect(page.locator("#study-link")).to_contain_text("workerId=PHONE1")
        fits(page)
        page.screenshot(path=str(tmp_path / "use-a-computer-phone.png"), full_page=True)
        base, _ = live_server
        page.goto(f"{base}/s/tasc-nav1")
        page.click("#start")
        expect(page.get_by_role("heading", name="Consent to take part")).to_be_visible()
        fits(page)
    finally:
        phone.close()
    desktop = browser.new_context(viewport={"width": 1280, "height": 800})
    try:
        page = desktop.new_page()
        page.goto(f"{desktop_only}/s/tasc-nav1")
        page.click("#start")
        expect(page.get_by_role("heading", name="Consent to take part")).to_be_visible()
    finally:
        desktop.close()


OPEN_QUESTIONS_YAML = """
  open_questions:              # Chaski 4.2: performance, contribution, fluency
    - {id: performance, text: "How would you describe the robot's performance?"}
    - {id: contribution, text: "What did the robot contribute to the team's effort?", required: true}
    - {id: fluency, text: "How fluent was the teamwork?"}
"""


@pytest.fixture(scope="module")
def open_questions_server(tmp_path_factory: pytest.TempPathFactory, app_server: AppServer) -> Iterator[tuple[str, str]]:
    """`teamstudy serve` with a copy of nav 1 whose questionnaire ends with three open questions."""
    studies = tmp_path_factory.mktemp("open") / "studies"
    studies.mkdir()
    text = (REPO_ROOT / "studies" / "tasc-nav1.yaml").read_text()
    last_item = next(line for line in text.splitlines() if line.startswith("    - {id: cms4,"))
    (studies / "tasc-nav1.yaml").write_text(text.replace(last_item + "\n", last_item + OPEN_QUESTIONS_YAML))
    with app_server("open", STUDIES_DIR=str(studies)) as served:
        yield served


def test_open_questions_are_labelled_text_boxes_that_keep_a_long_answer(page: Page, open_questions_server,
                                                                       tmp_path: Path) -> None:
    base, db_url = open_questions_server
    page.set_viewport_size({"width": 390, "height": 844})
    sid = session_at(base, db_url, "tasc-nav1", "questionnaire")
    page.goto(f"{base}/play/{sid}")
    performance = page.get_by_role("textbox", name="How would you describe the robot's performance? (optional)",
                                   exact=True)
    contribution = page.get_by_role("textbox", name="What did the robot contribute to the team's effort?", exact=True)
    fluency = page.get_by_role("textbox", name="How fluent was the teamwork? (optional)", exact=True)
    for box in (performance, contribution, fluency):
        expect(box).to_be_visible()
        expect(box).to_have_attribute("maxlength", "5000")
    fits(page)
    # A long answer over many lines: 5,000 characters as the page counts them (a line break is one).
    lines = [f"Line {n}: the robot brought the next bag while I was still building." for n in range(1, 200)]
    long = "\n".join(lines)[:5000]
    assert len(long) == 5000 and long.count("\n") == 73  # the browser sends 73 CR LF: 5,073 characters
    for text in page.locator("fieldset.item legend .statement").all_inner_texts():
        if text == STATEMENTS["cja1"]:
            continue  # left blank, with the required open question
        answer = "Disagree" if "select Disagree" in text else "Agree"
        page.get_by_role("group", name=text).get_by_role("radio", name=answer, exact=True).check()
    performance.fill(long)
    page.click("#continue")
    alert = page.get_by_role("alert")
    expect(alert).to_contain_text(f"Not answered yet (2): “{STATEMENTS['cja1']}”, "
                                  "“What did the robot contribute to the team's effort?”")
    expect(page.locator("#question-contribution.missing .missing-note")).to_have_text("Please answer this question.")
    expect(contribution).to_have_accessible_description("⚠ Please answer this question.")  # the note's sign is CSS
    expect(performance).to_have_value(long)  # kept whole, line breaks and all
    fits(page)
    page.screenshot(path=str(tmp_path / "open-questions-refused-phone.png"), full_page=True)
    page.get_by_role("group", name=STATEMENTS["cja1"]).get_by_role("radio", name="Disagree", exact=True).check()
    contribution.fill("It fetched three bags.\nAnd it waited when I was slow.")
    page.click("#continue")
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    with session_factory(db_url)() as db:
        texts = {r.item_id: r.text for r in db.query(Response).filter(Response.session_id == sid) if r.text}
    assert texts == {"performance": long, "contribution": "It fetched three bags.\nAnd it waited when I was slow."}
