"""The post-test questionnaires (Tercio, Tables 2 and 3) in Chromium at 1366×768 and 390×844: each
section on its own page after the last questionnaire, in the human co-leader level's wording,
fitting the screen; a blank statement named and the answers kept; Table 3 next (that level only),
then demographics; and the back button or a reload never goes back to an answered section."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from playwright.sync_api import Page, expect

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.db.models import Response, StudySession
from tests.conftest import AppServer
from tests.e2e.page_audit import PageAudit
from tests.e2e.test_form_pages_browser import fits
from tests.unit.study.test_post_test import TABLE_2_HUMAN, TABLE_2_OPEN, TABLE_2_ROBOT, TABLE_3_FIRST_LAST
from tests.utils import SIM_KEY

EXAMPLES = REPO_ROOT / "tests" / "unit" / "study" / "examples"
SIZES = {"laptop": (1366, 768), "phone": (390, 844)}


@pytest.fixture(scope="module")
def server(app_server: AppServer) -> Iterator[tuple[str, str]]:
    """`teamstudy serve` with the example studies (post-test.yaml among them)."""
    with app_server("posttest", STUDIES_DIR=str(EXAMPLES), SIMULATION_KEY=SIM_KEY) as served:
        yield served


def at_post_test(base: str, db_url: str, level: str) -> tuple[str, int]:
    """A new session of ``level`` moved to its first post-test page (as if the trials and their
    questionnaires were done); returns (session id, that page's index)."""
    while True:
        sid = httpx.post(f"{base}/api/studies/post-test/sessions", json={}).json()["session_id"]
        with session_factory(db_url)() as db:
            s = db.get(StudySession, sid)
            if not s.cell.startswith(level + ":"):
                continue
            s.page_index = next(i for i, p in enumerate(s.pages) if p["kind"] == "post_test")
            s.current_trial = 3  # the three trials were played
            db.commit()
            return sid, s.page_index


def stored(db_url: str, sid: str) -> dict[str, tuple[int | None, str | None]]:
    with session_factory(db_url)() as db:
        return {r.item_id: (r.value, r.text) for r in db.query(Response).filter(Response.session_id == sid)}


@pytest.mark.parametrize("size", SIZES)
def test_tables_2_and_3_for_the_human_co_leader_level(page: Page, server, size: str, tmp_path: Path) -> None:
    base, db_url = server
    width, height = SIZES[size]
    page.set_viewport_size({"width": width, "height": height})
    sid, _ = at_post_test(base, db_url, "human")
    page.goto(f"{base}/play/{sid}")
    expect(page.get_by_role("heading", name="Your overall preference")).to_be_visible()
    expect(page.locator("fieldset.item legend .statement")).to_have_text(TABLE_2_HUMAN)
    expect(page.locator(".open-question label .statement")).to_have_text(TABLE_2_OPEN)
    expect(page.locator(".about-robot")).to_have_count(0)  # about the study, not one robot
    fits(page)
    page.screenshot(path=str(tmp_path / f"post-test-table2-{size}.png"), full_page=True)
    # Every point of every statement on screen: a row on the laptop, one under the other on a phone.
    rows = page.evaluate("""[...document.querySelectorAll('fieldset.item')].map((f) =>
        new Set([...f.querySelectorAll('label')].map((l) => Math.round(l.getBoundingClientRect().top))).size)""")
    assert rows == ([5, 5, 5] if size == "phone" else [1, 1, 1]), rows
    group = page.get_by_role("group", name=TABLE_2_HUMAN[0])
    group.get_by_role("radio", name="Strongly agree").check()
    page.get_by_role("group", name=TABLE_2_HUMAN[2]).get_by_role("radio", name="Disagree", exact=True).check()
    page.get_by_label(TABLE_2_OPEN[0]).fill("The autonomous one:\nit was quickest.")
    page.click("#continue")
    alert = page.get_by_role("alert")
    expect(alert).to_contain_text(f"Please answer this statement before you continue: “{TABLE_2_HUMAN[1]}”")
    expect(page.locator("fieldset.missing")).to_have_count(1)
    expect(page.locator("#item-q23 .missing-note")).to_have_text("Please answer this statement.")
    expect(group.get_by_role("radio", name="Strongly agree")).to_be_checked()
    expect(page.get_by_label(TABLE_2_OPEN[0])).to_have_value("The autonomous one:\nit was quickest.")
    fits(page)
    page.screenshot(path=str(tmp_path / f"post-test-table2-refused-{size}.png"), full_page=True)
    assert stored(db_url, sid) == {}
    page.get_by_role("group", name=TABLE_2_HUMAN[1]).get_by_role("radio", name="Agree", exact=True).check()
    page.click("#continue")
    expect(page.get_by_role("heading", name="How you allocated the work")).to_be_visible()
    statements = page.locator("fieldset.item legend .statement")
    expect(statements).to_have_count(8)
    expect(statements.first).to_have_text(TABLE_3_FIRST_LAST[0])
    expect(statements.last).to_have_text(TABLE_3_FIRST_LAST[1])
    expect(page.locator("textarea")).to_have_count(0)
    fits(page)
    page.screenshot(path=str(tmp_path / f"post-test-table3-{size}.png"), full_page=True)
    # A reload shows the session's page (the back button is in the robot level's test: here the
    # entry before is the refused form's reply, which Chromium offers to send again).
    page.reload()
    expect(page.get_by_role("heading", name="How you allocated the work")).to_be_visible()
    for k in range(8):
        page.locator("fieldset.item").nth(k).get_by_role("radio").nth(k % 5).check()
    page.click("#continue")
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    answers = stored(db_url, sid)
    assert answers == {"q22": (5, None), "q23": (4, None), "q24": (2, None),
                       "q25": (None, "The autonomous one:\nit was quickest."),
                       **{f"q{n}": ((n - 27) % 5 + 1, None) for n in range(27, 35)}}


def test_the_robot_level_gets_table_2_only(page: Page, server, tmp_path: Path) -> None:
    base, db_url = server
    page.set_viewport_size({"width": 1366, "height": 768})
    sid, _ = at_post_test(base, db_url, "robot")
    page.goto(f"{base}/play/{sid}")
    expect(page.locator("fieldset.item legend .statement")).to_have_text(TABLE_2_ROBOT)
    page.screenshot(path=str(tmp_path / "post-test-table2-robot-laptop.png"), full_page=True)
    for text in TABLE_2_ROBOT:
        page.get_by_role("group", name=text).get_by_role("radio", name="Neither agree nor disagree").check()
    page.click("#continue")
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    # The back button: the entry before is the session's address, so Table 2 is not shown again
    # (its answers cannot be given twice); the page the session is on is.
    page.go_back()
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    expect(page.get_by_role("heading", name="Your overall preference")).to_have_count(0)
    assert stored(db_url, sid) == {"q22": (3, None), "q23": (3, None), "q24": (3, None)}


def test_both_sections_pass_the_page_audit(page: Page, server, tmp_path: Path) -> None:
    """axe-core's WCAG 2.1 A/AA rules, no sideways scrolling and no shrunken text, at every size
    the suite checks, on Table 2 (refused once, so its marks are checked too) and Table 3."""
    base, db_url = server
    audit = PageAudit(tmp_path)
    sid, _ = at_post_test(base, db_url, "human")
    page.goto(f"{base}/play/{sid}")
    audit.check(page, "post-test", "table2")
    page.click("#continue")
    expect(page.get_by_role("alert")).to_be_visible()
    audit.check(page, "post-test", "table2-refused")
    for text in TABLE_2_HUMAN:
        page.get_by_role("group", name=text).get_by_role("radio", name="Agree", exact=True).check()
    page.click("#continue")
    expect(page.get_by_role("heading", name="How you allocated the work")).to_be_visible()
    audit.check(page, "post-test", "table3")
    assert audit.findings == [], "\n".join(map(str, audit.findings))
