"""The kitting page (Tercio's study) in Chromium, from the study link to the completion code: the
training round and the three conditions (manual, semi-autonomous, autonomous), in the order the
study gives, played in the page as a participant does: the allocation screen filled in by clicks,
each subtask begun, its manipulations done by mouse drags (walk the avatar, carry the kit, place
the pieces) and ticks, and finished with Done. The study runs with a tiny ``time_scale`` so the
co-leader's and the assistant's subtasks pass quickly; every wait is on a state of the page.

The page is audited (page_audit.PageAudit: axe's WCAG A/AA rules, no sideways scroll, no text
below 11 px) at 1280x800, 1024x640 and 390x844 the first time each screen shows, and the
screenshots (with 1366x768 ones) are kept for a person to look at (exports/screens/kitting/)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
import yaml
from playwright.sync_api import Page, expect

from teamstudy.core.settings import REPO_ROOT
from teamstudy.tasks.kitting.participant import greedy_allocation
from tests.conftest import STUDIES, AppServer
from tests.e2e.page_audit import PageAudit
from tests.e2e.participant import through_consent, until
from tests.e2e.test_every_page import answer_page

PHASE = "document.body.dataset.phase"
STEP = "document.body.dataset.kitStep"
RESTING = "['your-turn', 'waiting', 'ready', 'page', 'completed', 'notice'].includes(document.body.dataset.phase)"
SHOTS = REPO_ROOT / "exports" / "screens" / "kitting"
STUDY = "tercio-authority"
#: How long a read of the server may take: a request that starts a round runs Tercio (25
#: allocations) in the request, seconds on a busy machine; httpx's default 5 s is a duration, this
#: is a wait for the answer.
SERVER_S = 300.0


def manual_choice(view: dict) -> dict[str, str]:
    """The manual round's allocation, as the study's simulated participant chooses it (a greedy
    allocation, each subtask to whoever would finish it soonest; at optimism 1: no planning
    fallacy). An allocation the co-leader cannot schedule within the deadlines is refused."""
    station = {f"{k['name']}.fetch": k["station"] for k in view["task"]["kits"]}
    return greedy_allocation(view["trial"]["expected_s"], station, 1.0)


@pytest.fixture(scope="module")
def kitting_server(app_server: AppServer, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, str]]:
    """The Tercio study at time_scale 0.05 (the co-leader's 120 s fetch lasts 6 s). The page's
    participant takes 2-4 s a subtask here, 40-80 plan s, within the paper's range; at a scale much
    smaller the deadline D (600 plan s from a kit's fetch to its build's end) is shorter than the
    test's own pace and Tercio finds no schedulable allocation."""
    folder = tmp_path_factory.mktemp("kitting-studies")
    study = yaml.safe_load((STUDIES / f"{STUDY}.yaml").read_text())
    study["task"]["params"]["time_scale"] = 0.05
    (folder / f"{STUDY}.yaml").write_text(yaml.safe_dump(study))
    with app_server("kitting", STUDIES_DIR=str(folder)) as served:
        yield served


def drag(page: Page, source: str, target: str) -> None:
    a, b = page.locator(source).bounding_box(), page.locator(target).bounding_box()
    assert a is not None and b is not None, (source, target)
    page.mouse.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2)
    page.mouse.down()
    page.mouse.move(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2, steps=8)
    page.mouse.up()


def settled(page: Page) -> None:
    until(page, f"{PHASE} !== 'busy'")


def allocate(page: Page, view: dict) -> str:
    """Fill in the allocation screen; returns which one it was (manual or semi)."""
    semi = page.locator("#allocation table.alloc.semi").count() > 0
    if semi:
        for n in ("k1.fetch", "k1.build"):
            page.check(f"tr[data-subtask='{n}'] input[type=checkbox]")
        expect(page.locator("#alloc-count")).to_have_text("You take 2 of 16 subtasks; the co-leader allocates the other 14.")
    else:
        expect(page.locator("#allocation tbody tr")).to_have_count(16)
        for n, agent in manual_choice(view).items():
            page.check(f"tr[data-subtask='{n}'] input[data-agent='{agent}']")
        expect(page.locator("#alloc-count")).to_have_text("All 16 subtasks are assigned.")
    page.click("#alloc-send")
    until(page, f"{STEP} !== 'allocate' || document.querySelector('#alloc-error').textContent !== ''")
    error = page.locator("#alloc-error").text_content()
    assert not error, f"the server refused the allocation: {error}"
    return "semi" if semi else "manual"


def do_subtask(page: Page) -> str:
    """The manipulations of the participant's subtask under way, then Done; returns its kind."""
    if page.locator("#work-steps button[data-what='walk']").count():
        drag(page, ".avatar.subject", ".station.target")
        until(page, "!document.querySelector(\"#work-steps input[data-what^='check:']\").disabled")
        for box in page.locator("#work-steps input[data-what^='check:']").all():
            box.check()
        settled(page)
        drag(page, "#work-steps button[data-what='carry']", ".station[data-station='build_subject']")
        kind = "fetch"
    else:
        for piece in page.locator("#work-steps button[data-what^='place:']").all():
            name = piece.get_attribute("data-what").split(":")[1]
            drag(page, f"#work-steps button[data-what='place:{name}']", f"#work-steps .slot[data-piece='{name}']")
        kind = "build"
    until(page, "document.querySelector('#done').disabled === false")
    return kind


def play(page: Page, base: str, sid: str, audit: PageAudit) -> tuple[dict, dict[str, int]]:
    seen: dict[str, int] = {}

    def first(name: str) -> bool:
        seen[name] = seen.get(name, 0) + 1
        return seen[name] == 1

    def look(name: str, trial: dict | None = None) -> None:
        # Not while a training subtask runs: the audit's time would be measured as the
        # participant's own duration (and the deadlines planned from it).
        if trial is not None and trial.get("authority") == "training":
            return
        if not first(name):
            return
        audit.check(page, STUDY, f"kitting-{name}")
        size = page.viewport_size
        page.set_viewport_size({"width": 1366, "height": 768})
        page.screenshot(path=str(SHOTS / f"real-{name}-1366x768.png"), full_page=True)
        page.set_viewport_size({"width": 390, "height": 844})
        page.screenshot(path=str(SHOTS / f"real-{name}-390x844.png"), full_page=True)
        page.set_viewport_size(size)

    for _ in range(5000):
        view = httpx.get(f"{base}/api/sessions/{sid}", timeout=SERVER_S).json()
        if view["status"] == "completed":
            page.wait_for_selector("#completion-code")
            return view, seen
        if view["status"] == "page":
            form = "document.querySelector('main form') !== null"
            until(page, f"{form} || (document.querySelector('.play.kitting') !== null && {PHASE} === 'page')")
            if page.locator(".play.kitting").count():
                with page.expect_navigation():
                    page.click("#overlay-button")
                until(page, form)
            answer_page(page, view)
            continue
        until(page, RESTING)
        phase, step = page.evaluate(PHASE), page.evaluate(STEP)
        if phase == "ready":
            look(f"ready-{view['trial'].get('authority')}")
            page.click("#overlay-button")
            until(page, f"{PHASE} !== 'ready'")
            continue
        if phase != "your-turn" and phase != "waiting":
            continue
        if step == "allocate":
            look(f"allocate-{view['trial']['authority']}")
            allocate(page, view)
            continue
        if step == "begin":
            look("begin", view["trial"])
            title = page.locator("#work-title").text_content()
            page.click("#begin")
            until(page, f"{STEP} !== 'begin' || document.querySelector('#work-title').textContent !== {title!r}")
            continue
        if step == "work":
            kind = do_subtask(page)
            look(f"work-{kind}-done", view["trial"])
            page.click("#done")
            until(page, f"{STEP} !== 'work' || {PHASE} === 'page'")
            seen[f"ended-{kind}"] = seen.get(f"ended-{kind}", 0) + 1
            continue
        # Nothing for the participant: the co-leader or the assistant is at work. Wait for the
        # page to show a new state (a subtask due, the round's end).
        if step == "wait":
            look("wait", view["trial"])
        turn = page.locator("#turn").text_content()
        until(page, f"{STEP} !== {step!r} || {PHASE} === 'page' || document.querySelector('#turn').textContent !== {turn!r}")
    raise AssertionError("the session did not finish in the page")


def test_a_participant_plays_the_tercio_study_in_the_page(page: Page, kitting_server: tuple[str, str], tmp_path: Path) -> None:
    base, _ = kitting_server
    SHOTS.mkdir(parents=True, exist_ok=True)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.set_viewport_size({"width": 1280, "height": 800})
    page.goto(f"{base}/s/{STUDY}")
    through_consent(page)
    sid = page.url.rsplit("/", 1)[1]
    audit = PageAudit(SHOTS)
    try:
        final, seen = play(page, base, sid, audit)
    except AssertionError as failure:
        page.screenshot(path=str(SHOTS / "failure.png"), full_page=True)
        raise AssertionError(f"{failure}; the page's errors: {errors}") from failure
    assert not errors
    expect(page.locator("#completion-code")).to_have_text(final["completion_code"])
    # The training round: all 16 subtasks the participant's (8 fetches, 8 builds), then the
    # semi round's 2 (1 and 1) and what the manual and autonomous allocations give them.
    assert seen.get("ended-fetch", 0) >= 8 + 1 and seen.get("ended-build", 0) >= 8 + 1
    assert seen.get("allocate-manual") == 1 and seen.get("allocate-semi") == 1 and "allocate-autonomous" not in seen
    assert not audit.findings, "\n".join(map(str, audit.findings))
