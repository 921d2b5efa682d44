"""One participant from an MTurk link to the externalSubmit form, refreshing mid-trial once."""

from __future__ import annotations

import httpx
from playwright.sync_api import Page, expect
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Response, StudySession
from tests.e2e.participant import through_consent
from tests.e2e.test_nav1_browser import play_trial_by_clicking, start_label


def test_mturk_participant_from_link_to_external_submit(page: Page, live_server) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 1280, "height": 720})
    submitted: dict[str, str] = {}

    def capture(route) -> None:  # stands in for MTurk: there is no network here
        submitted["body"] = route.request.post_data or ""
        submitted["url"] = route.request.url
        route.fulfill(status=200, body="<p>HIT submitted</p>", content_type="text/html")

    page.route("https://workersandbox.mturk.com/mturk/externalSubmit", capture)
    link = (f"{base}/s/tasc-nav1?workerId=E2EWORKER&assignmentId=ASG42&hitId=HIT7"
            "&turkSubmitTo=https://workersandbox.mturk.com")
    page.goto(link)
    through_consent(page)
    sid = page.url.rsplit("/", 1)[1]
    for number in range(1, 6):
        view = httpx.get(f"{base}/api/sessions/{sid}").json()
        assert view["trial"]["number"] == number and view["trial"]["practice"] == (number == 1)
        expect(page.locator("#overlay-button")).to_have_text(start_label(view["trial"]["label"]))
        page.click("#overlay-button")
        play_trial_by_clicking(page, base, sid, refresh_after=2 if number == 2 else None)
        if number == 1:  # the practice, then a page that says the real trials begin
            expect(page.locator("#overlay-button")).to_have_text("Continue")
            page.click("#overlay-button")
            expect(page.get_by_role("heading", name="The practice is over")).to_be_visible()
            page.click("#continue")
    # The last trial leads on to the questionnaire.
    expect(page.locator("#overlay-button")).to_have_text("Continue")
    page.click("#overlay-button")
    expect(page.get_by_role("heading", name="About the robot teammate you just played with")).to_be_visible()
    for item in page.locator("form.likert fieldset.item").all():
        text = item.locator("legend").inner_text()
        value = "2" if "select Disagree" in text else "4"
        item.locator(f'input[value="{value}"]').check()
    page.click("#continue")
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    page.fill("#age", "41")
    page.check('input[name="gender"][value="5"]')
    page.click("#finish")
    expect(page.get_by_role("heading", name="All done: thank you!")).to_be_visible()
    code = page.locator("#completion-code").inner_text()
    form = page.locator("#mturk-form")
    assert form.get_attribute("action") == "https://workersandbox.mturk.com/mturk/externalSubmit"
    page.click("#submit-hit")
    page.wait_for_function("document.body.innerText.includes('HIT submitted')")
    assert "assignmentId=ASG42" in submitted["body"] and f"completionCode={code}" in submitted["body"]

    with session_factory(db_url)() as db:
        session = db.get(StudySession, sid)
        answers = {r.item_id: r.value for r in db.scalars(select(Response).where(Response.session_id == sid))}
    assert session.status == "completed" and session.worker_id == "E2EWORKER" and session.platform == "mturk"
    assert answers["check"] == 2 and answers["mr1"] == 4 and answers["age"] == 41
    assert httpx.get(f"{base}/api/sessions/{sid}").json()["completion_code"] == code
    # The same worker coming back is turned away.
    page.goto(link.replace("ASG42", "ASG43"))
    page.context.clear_cookies()
    page.goto(link.replace("ASG42", "ASG43"))
    page.click("#start")
    expect(page.get_by_role("heading", name="You cannot start this study again")).to_be_visible()


def test_a_hostile_turk_submit_to_never_reaches_a_form(page: Page, live_server) -> None:
    base, _ = live_server
    dialogs: list[str] = []
    page.on("dialog", lambda d: (dialogs.append(d.message), d.dismiss()))
    page.goto(f"{base}/s/tasc-nav1?workerId=EVIL1&assignmentId=A1&hitId=H1"
              "&turkSubmitTo=javascript:alert(document.domain)//x")
    expect(page.locator("p.error")).to_contain_text("does not come from Mechanical Turk")
    assert page.locator("#start").count() == 0 and dialogs == []
