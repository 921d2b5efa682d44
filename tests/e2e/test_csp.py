"""The real pages run under the Content-Security-Policy with no violation in Chromium: a study
link, Start, the task pages (a nav 1 trial played, the tower laid out), the completion form's
target, framing by MTurk, and the researcher login, dashboard and logout."""

from __future__ import annotations

import time
from collections.abc import Iterator

import httpx
import pytest
from playwright.sync_api import BrowserContext, Page, expect

from tests.conftest import AppServer
from tests.e2e.participant import open_tower, through_consent
from tests.e2e.test_nav1_browser import play_trial_by_clicking, start_label

TOKEN = "csp-token"
SANDBOX = "https://workersandbox.mturk.com"
PRODUCTION = "https://worker.mturk.com"  # where production workers see a HIT
# Reported from every frame of every page, including documents loaded after the listener is added.
LISTEN = """document.addEventListener('securitypolicyviolation', e =>
  window.reportCspViolation(`${e.violatedDirective} blocked ${e.blockedURI} on ${location.pathname}`));"""


@pytest.fixture(scope="session")
def browser_context_args(browser_context_args: dict) -> dict:
    """The policy enforced, as a participant's browser does (the other e2e tests bypass it)."""
    return {**browser_context_args, "bypass_csp": False}


def _skip_to_last_form(base: str, sid: str) -> None:
    """Move a session to its demographics page, as if every earlier page had been answered."""
    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import StudySession

    with session_factory(_DB_URLS[base])() as db:
        s = db.get(StudySession, sid)
        s.page_index = next(i for i, p in enumerate(s.pages) if p["kind"] == "demographics")
        db.commit()


_DB_URLS: dict[str, str] = {}


@pytest.fixture(scope="module")
def csp_server(app_server: AppServer) -> Iterator[str]:
    """`teamstudy serve` with the researcher side open; a pilot server, so that the nav 1 trial is
    played with the Equal robot (with the Legibility robot a shortest-path clicker can run out of
    moves: the robot's legible detours and the clicks undo each other)."""
    with app_server("csp", RESEARCHER_TOKEN=TOKEN, ALLOW_CONDITION_OVERRIDE="true") as (base, db_url):
        _DB_URLS[base] = db_url
        yield base


@pytest.fixture
def violations(context: BrowserContext, page: Page) -> list[str]:
    """Every CSP violation the pages report, as events and as console errors."""
    seen: list[str] = []
    context.expose_binding("reportCspViolation", lambda _source, text: seen.append(text))
    context.add_init_script(LISTEN)
    page.on("console", lambda m: seen.append(m.text) if "Content Security Policy" in m.text else None)
    return seen


def test_the_listener_sees_a_violation(page: Page, violations: list[str], csp_server: str) -> None:
    """The control: an inline script is refused and reported, so silence below means something."""
    page.goto(f"{csp_server}/")
    page.evaluate("""() => { const s = document.createElement('script');
                             s.textContent = 'window.inlineRan = true'; document.head.appendChild(s); }""")
    deadline = time.monotonic() + 30
    while not any(v.startswith("script-src") for v in violations):  # the refusal is an event
        assert time.monotonic() < deadline, violations
        page.wait_for_timeout(50)
    assert page.evaluate("window.inlineRan") is None


def test_a_participant_plays_with_no_csp_violation(page: Page, violations: list[str], csp_server: str) -> None:
    page.set_viewport_size({"width": 1280, "height": 800})
    posted: list[str] = []

    def mturk(route) -> None:  # stands in for MTurk: there is no network here
        posted.append(route.request.post_data or "")
        route.fulfill(status=200, body="<p>HIT submitted</p>", content_type="text/html")

    page.route(f"{SANDBOX}/mturk/externalSubmit", mturk)
    page.goto(f"{csp_server}/")
    page.goto(f"{csp_server}/s/tasc-nav1?workerId=CSPW1&assignmentId=CSPA1&hitId=CSPH1&turkSubmitTo={SANDBOX}"
              "&condition=equal")
    expect(page.get_by_role("heading", name="Drive the car together")).to_be_visible()
    through_consent(page)
    sid = page.url.rsplit("/", 1)[1]
    first = httpx.get(f"{csp_server}/api/sessions/{sid}").json()
    expect(page.locator("#overlay-button")).to_have_text(start_label(first["trial"]["label"]))
    page.click("#overlay-button")
    assert len(play_trial_by_clicking(page, csp_server, sid)) > 0
    expect(page.locator("#overlay-text")).to_contain_text("The car reached the goal.")
    # The completion form posts to MTurk (form-action): submit one like it from this page.
    with page.expect_navigation(url=f"{SANDBOX}/mturk/externalSubmit"):
        page.evaluate(f"""() => {{ const f = document.createElement('form'); f.method = 'post';
            f.action = '{SANDBOX}/mturk/externalSubmit'; const i = document.createElement('input');
            i.name = 'assignmentId'; i.value = 'CSPA1'; f.append(i); document.body.append(f); f.submit(); }}""")
    expect(page.locator("p")).to_have_text("HIT submitted")
    assert posted == ["assignmentId=CSPA1"]

    open_tower(page, csp_server)
    # The page module lays the blocks out through element.style (the CSSOM, which the policy allows).
    lefts = page.evaluate("[...document.querySelectorAll('#stage > .block')].map((b) => b.style.left)")
    assert lefts and all(left.endswith("px") for left in lefts)
    assert page.locator("#meter-fill").evaluate("(m) => m.style.width").endswith("%")
    assert violations == []


def test_mturk_may_frame_a_study_page_but_no_one_else_and_no_one_the_researcher_side(
    page: Page, violations: list[str], csp_server: str
) -> None:
    def hit(route) -> None:  # a HIT page holding our page in an iframe, as MTurk shows it
        src = route.request.url.split("?src=", 1)[1]
        route.fulfill(status=200, content_type="text/html",
                      body=f'<h1>HIT</h1><iframe id="task" src="{csp_server}{src}"></iframe>')

    other = "https://framer.example"
    for origin in (SANDBOX, PRODUCTION, other):
        page.route(f"{origin}/hit**", hit)
        # Chromium asks before a public site loads a loopback one (our test server) in a frame.
        page.context.grant_permissions(["local-network-access"], origin=origin)
    for origin in (SANDBOX, PRODUCTION):
        page.goto(f"{origin}/hit?src=/s/tasc-nav1")
        expect(page.frame_locator("#task").get_by_role("heading", name="Drive the car together")).to_be_visible()
        assert violations == [], origin
    for origin, src in ((SANDBOX, "/researcher/login"), (other, "/s/tasc-nav1")):
        page.goto(f"{origin}/hit?src={src}")
        deadline = time.monotonic() + 30
        while not any("frame-ancestors" in v for v in violations):  # the refusal is an event
            assert time.monotonic() < deadline, (origin, src, violations)
            page.wait_for_timeout(50)
        assert not [f for f in page.frames if f.url.startswith(csp_server)], (origin, src)  # an error page
        violations.clear()


def test_the_prolific_completion_page_returns_the_participant_to_prolific(
    page: Page, violations: list[str], csp_server: str
) -> None:
    """After the final form the completion page (debrief, the one code) links back to Prolific."""
    arrived: list[str] = []

    def prolific(route) -> None:
        arrived.append(route.request.url)
        route.fulfill(status=200, content_type="text/html", body="<h1>Prolific: submission complete</h1>")

    page.route("https://app.prolific.com/**", prolific)
    page.goto(f"{csp_server}/s/tasc-nav2?PROLIFIC_PID=CSP1&STUDY_ID=S1&SESSION_ID=PS1")
    page.click("#start")
    page.wait_for_url("**/play/*")
    sid = page.url.rsplit("/", 1)[1]
    with httpx.Client(base_url=csp_server) as api:
        view = api.get(f"/api/sessions/{sid}").json()
        assert view["page"]["kind"] == "consent"
    _skip_to_last_form(csp_server, sid)
    page.reload()
    expect(page.get_by_role("heading", name="About you")).to_be_visible()
    page.fill("#age", "30")
    page.click("#finish")
    expect(page.get_by_role("heading", name="All done: thank you!")).to_be_visible()
    expect(page.locator("#debrief")).to_contain_text("between the two parts of this study")
    expect(page.locator("#completion-code")).to_have_text("TEAMSTUDY")
    assert arrived == []  # no redirect straight from the last form
    page.click("#prolific-return")
    expect(page.get_by_role("heading", name="Prolific: submission complete")).to_be_visible()
    assert arrived == ["https://app.prolific.com/submissions/complete?cc=TEAMSTUDY"]
    assert violations == []


def test_the_researcher_pages_work_with_no_csp_violation(page: Page, violations: list[str], csp_server: str) -> None:
    page.goto(f"{csp_server}/researcher/")
    expect(page.get_by_role("heading", name="Researcher login")).to_be_visible()
    page.fill("#token", TOKEN)
    page.click("button[type=submit]")
    expect(page.get_by_role("heading", name="Studies")).to_be_visible()
    page.click("#logout")
    expect(page.get_by_role("heading", name="Researcher login")).to_be_visible()
    page.goto(f"{csp_server}/researcher/")
    expect(page.get_by_role("heading", name="Researcher login")).to_be_visible()  # logged out
    assert violations == []
