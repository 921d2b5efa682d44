"""The assembly page in Chromium, in each condition, from the study link to the completion code:
the participant builds by dragging pieces (or pressing them with the keyboard), fetches bags by
dragging them to the table, commands the robot in Explicit; the server's record agrees. The study
runs with a small ``time_scale`` so no trial waits out real minutes; every wait is on a state.

The simulated participant decides from the server's view, and only from a view the page shows
(``agreed_view``): a view read while the page's own event was on its way (or before the page polled
a robot's event) is of a state the page is not in, and a decision taken from it used to wait for
what never came (the flake under load; tests/e2e/test_assembly_endurance.py makes that read happen
at every event)."""

from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import numpy as np
import pytest
import yaml
from playwright.sync_api import Page, expect

from teamstudy.tasks.assembly.participant import AssemblyHuman
from tests.conftest import STUDIES, AppServer
from tests.e2e.page_audit import PageAudit
from tests.e2e.participant import holds, through_consent, until
from tests.e2e.test_every_page import answer_page
from tests.utils import SIM_KEY, steps_of

PHASE = "document.body.dataset.phase"
RESTING = "['your-turn', 'working', 'ready', 'page', 'completed', 'notice'].includes(document.body.dataset.phase)"


@pytest.fixture(scope="module")
def fast_server(app_server: AppServer, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, str]]:
    """The Chaski study at time_scale 0.02 (a 45 s build lasts 0.9 s)."""
    folder = tmp_path_factory.mktemp("assembly-studies")
    study = yaml.safe_load((STUDIES / "chaski-teaming.yaml").read_text())
    study["task"]["params"]["time_scale"] = 0.02
    (folder / "chaski-teaming.yaml").write_text(yaml.safe_dump(study))
    with app_server("assembly", STUDIES_DIR=str(folder), ALLOW_CONDITION_OVERRIDE="true", SIMULATION_KEY=SIM_KEY) as served:
        yield served


def drag(page: Page, source: str, target: str) -> None:
    a, b = page.locator(source).bounding_box(), page.locator(target).bounding_box()
    page.mouse.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2)
    page.mouse.down()
    page.mouse.move(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2, steps=8)
    page.mouse.up()


def click(page: Page, selector: str) -> None:
    """A participant's click on the control where it is, enabled or not: a disabled control takes
    no click (Playwright's page.click would wait for it to be enabled again)."""
    box = page.locator(selector).bounding_box()
    if box is not None:
        page.mouse.click(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)


def control_of(event: dict) -> str:
    """The selector of the control that does ``event`` in the page."""
    if event["type"] == "command":
        return f"#command-buttons button[data-bag='{event['bag']}']"
    kind, _, name = event["activity"].partition(":")
    if kind == "fetch":
        return f"#bags .bag[data-bag='{name}']"
    return f".part[data-activity='{event['activity']}'] button"


def act(page: Page, event: dict, keyboard: bool) -> None:
    """Do in the page what the simulated participant decided, as a participant does it. The control
    may have been disabled since the decision (a robot's event shown in between): the press is then
    lost, as a participant's would be (the caller waits for the step, the page's request or the
    control's disabled state)."""
    control = control_of(event)
    if event["type"] == "begin" and event["activity"].startswith("fetch:") and not keyboard:
        drag(page, control, "#table")
    elif keyboard:
        page.focus(control)
        # A disabled button takes no focus: Enter would go to whatever has it.
        if page.evaluate(f"document.activeElement && document.activeElement.matches({control!r})"):
            page.keyboard.press("Enter")
    else:
        click(page, control)


def place_pieces(page: Page, keyboard: bool) -> None:
    for _ in range(12):
        if not page.locator("#tray .piece").count():
            return
        if keyboard:
            page.focus("#tray .piece >> nth=0")
            page.keyboard.press("Enter")
        else:
            drag(page, "#tray .piece >> nth=0", "#outline")
    assert not page.locator("#tray .piece").count(), "the pieces did not go into the outline"


def shows(view: dict) -> str:
    """A page expression: the page rests (no request of its under way) and shows the trial as
    ``view`` has it: the same step, working exactly when the participant has an activity under way,
    and the same controls enabled (each part's Build button, each bag, each command button)."""
    t = view["trial"]
    working = t["human"] is not None

    def disabled(event: dict, expected: bool) -> str:
        return f"document.querySelector({control_of(event)!r})?.disabled === {'true' if expected else 'false'}"
    terms = ["document.querySelector('.play.assembly') !== null",
             f"['your-turn', 'working'].includes({PHASE})",
             f"document.body.dataset.step === '{t['step_index']}'",
             f"({PHASE} === 'working') === {'true' if working else 'false'}"]
    terms += [disabled({"type": "begin", "activity": p["activity"]}, not p["may_begin"] or working) for p in t["parts"]]
    terms += [disabled({"type": "begin", "activity": f"fetch:{b['name']}"}, not b["may_fetch"] or working)
              for b in t["bags"]]
    if t["takes_commands"]:
        terms += [disabled({"type": "command", "bag": b["name"]}, not b["may_command"]) for b in t["bags"]]
    return " && ".join(terms)


def agreed_view(page: Page, base: str, sid: str, timeout: float = 60.0) -> dict:
    """The server's view of the session, read when the page shows the same state (``shows``), so
    that what the simulated participant decides from it can be done in the page.

    A view read while the page's request is under way (a begin not yet applied: no activity in the
    view, the page then working; an activity's end the page sends by itself) or before the page has
    polled a robot's event describes a state the page is not in, and a decision taken from it can
    wait for something that never comes (a build with no pieces placed, a robot asked for nothing).
    A view of a trial not being played (a ready card, a part finished, the study completed) is
    returned as it is: the caller waits for the page's own state then.

    Raises:
        AssertionError: the page and the server did not agree within ``timeout`` seconds.
    """
    deadline = time.monotonic() + timeout
    while True:
        view = httpx.get(f"{base}/api/sessions/{sid}").json()
        if view["status"] != "playing" or holds(page, shows(view)):
            return view
        if time.monotonic() > deadline:
            raise AssertionError(f"the page never showed the server's state: {view['trial']}")
        time.sleep(0.05)


def until_changed(base: str, sid: str, view: dict, timeout: float = 60.0) -> None:
    """Wait until the server's view of the session differs from ``view`` (its clock apart): a
    robot's event, a trial's end."""
    def state(v: dict) -> dict:
        return {**v, "trial": {k: x for k, x in (v.get("trial") or {}).items() if k != "now_ms"}}
    deadline = time.monotonic() + timeout
    while state(httpx.get(f"{base}/api/sessions/{sid}").json()) == state(view):
        if time.monotonic() > deadline:
            raise AssertionError(f"the session stayed as it was: {view.get('trial')}")
        time.sleep(0.05)


def play_in_page(page: Page, base: str, sid: str, keyboard: bool, audit: PageAudit | None) -> dict:
    human = AssemblyHuman(np.random.default_rng(0))
    audited: set[str] = set()
    for _ in range(3000):
        view = agreed_view(page, base, sid)
        if view["status"] == "completed":
            page.wait_for_selector("#completion-code")
            return view
        if view["status"] == "page":
            # The task page shows its "part finished" card (phase 'page'), or the form page is
            # already loading: wait for one of the two, never on a half-loaded document.
            form = "document.querySelector('main form') !== null"
            until(page, f"{form} || (document.querySelector('.play.assembly') !== null && {PHASE} === 'page')")
            if page.locator(".play.assembly").count():
                with page.expect_navigation():
                    page.click("#overlay-button")
                until(page, form)
            answer_page(page, view)
            continue
        if view["status"] == "ready":
            until(page, f"{PHASE} === 'ready'")
            page.click("#overlay-button")
            until(page, f"{PHASE} !== 'ready'")
            continue
        if view["status"] != "playing":
            page.reload()
            continue
        # The page showed this view's state when it was read (it may have moved on since by itself:
        # a poll, the end of an activity whose bar is full; the waits below allow for both).
        phase = "working" if view["trial"]["human"] is not None else "your-turn"
        if audit is not None and phase not in audited:
            audited.add(phase)
            audit.check(page, "chaski-teaming", f"assembly-{phase}")
        step = view["trial"]["step_index"]
        if phase == "working":
            # The pieces the page shows (none for a fetch) go into the outline; then the page ends the
            # activity by itself once its bar is full. Pieces drawn again (a refused piece: the page
            # redraws them as the server counts them) are placed again.
            place_pieces(page, keyboard)
            until(page, f"document.body.dataset.step !== '{step}' || {PHASE} !== 'working'"
                        " || document.querySelector('#tray .piece') !== null")
            continue
        events = human.choose(view)
        if not events:
            # Nothing to do but wait for the robot: wait for the server's state to change.
            until_changed(base, sid, view)
            continue
        for event in events:
            until(page, RESTING)
            control = control_of(event)
            if page.locator(control).is_disabled() or not page.locator(control).is_visible():
                break  # the state moved on (the robot is busy, the participant is): decide again
            act(page, event, keyboard)
            # The page sends the event (busy, then the next step), or the press was lost (the control
            # was disabled in between).
            until(page, f"document.body.dataset.step !== '{step}' || !({RESTING})"
                        f" || document.querySelector({control!r}).disabled")
            step = page.evaluate("document.body.dataset.step")
    raise AssertionError("the session did not finish in the page")


def commanding(condition: str) -> bool:
    """Whether the condition's robot takes commands (the explicit robot; until Chaski is
    registered the implicit condition plays with it too)."""
    study = yaml.safe_load((STUDIES / "chaski-teaming.yaml").read_text())
    (c,) = [c for c in study["conditions"] if c["name"] == condition]
    return (c.get("agent") or study["agent"])["type"] == "explicit"


@pytest.mark.parametrize("condition,keyboard", [("explicit", False), ("implicit", True)])
def test_a_session_in_the_page(condition: str, keyboard: bool, page: Page, fast_server,
                               tmp_path: Path) -> None:
    base, db_url = fast_server
    page.set_viewport_size({"width": 1280, "height": 800})
    page.goto(f"{base}/s/chaski-teaming?condition={condition}")
    through_consent(page, keyboard=keyboard)
    sid = page.url.rsplit("/", 1)[1]
    audit = PageAudit(tmp_path) if condition == "explicit" else None
    final = play_in_page(page, base, sid, keyboard, audit)
    expect(page.locator("#completion-code")).to_have_text(final["completion_code"])
    if audit is not None:
        assert not audit.findings, "\n".join(map(str, audit.findings))
    rows = steps_of(db_url, sid)
    by_trial = {}
    for r in rows:
        by_trial.setdefault(r.trial_index, []).append(r)
    assert sorted(by_trial) == [0, 1, 2]
    for trial, mine in by_trial.items():
        builds = [r for r in mine if r.action.startswith("end:build:")]
        assert len(builds) == (2 if trial == 0 else 8)  # the practice structure S2, then all three
        commands = [r for r in mine if r.action.startswith("command:")]
        robot = [r for r in mine if r.actor == "robot" and r.action.startswith("begin:")]
        if commanding(condition):
            assert len(commands) == len(robot) and all(r.details["commanded"] for r in robot)
        if trial > 0:
            assert len(robot) >= 3  # rule 2: the participant fetches at most one bag per gap
        else:
            assert not commands
