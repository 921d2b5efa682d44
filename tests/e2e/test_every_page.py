"""Every page a participant meets, in every shipped study, at a laptop's, a small laptop's and a
phone's size: axe-core finds no WCAG 2 A/AA violation, nothing scrolls sideways, no text is drawn
too small to read (page_audit.SMALLEST_TEXT_PX), and a screenshot is saved for a person to look at.

The walk is generic: it follows the session's own page list (``view.page.kind``) from the study
link to the completion code, so a page kind added later is checked without a change here. Form
pages are answered in the browser (each form filled and its button pressed); one trial per study
is played in the real page at phone size (clicks on the grid, drags of the blocks), the other
trials through the participant API from a tab of the site, as the task pages call it. Then the
pages a participant may meet instead: the MTurk preview, the "already taken part" refusal, 404,
405, and the server's front page and researcher side.

To look at the screenshots: run
    TEAMSTUDY_SCREENSHOTS=/tmp/shots .venv/bin/python -m pytest tests/e2e/test_every_page.py
and open /tmp/shots/*.png in an image viewer (``index.txt`` there lists them in walk order); they
are named ``<study>-<size>-<nn>-<page>.png``. Without the variable they go to a pytest temporary
directory (``pytest --basetemp=DIR`` chooses it).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml
from playwright.sync_api import Browser, BrowserContext, Page, expect

from teamstudy.services.session_view import merge_reply
from teamstudy.services.participants import participant_for
from teamstudy.sim.form_answers import answer_form
from teamstudy.tasks.tower.participant import planned_move
from tests.conftest import STUDIES, AppServer
from tests.utils import SIM_KEY
from tests.e2e.page_audit import PHONE, SIZES, PageAudit, ParticipantApi, settle
from tests.e2e.participant import SETTLED, until
from tests.e2e.test_nav1_browser import shortest_path_step
from tests.e2e.test_tower_browser import drag_block

SANDBOX = "https://workersandbox.mturk.com"
#: Studies whose participant's own durations are real seconds that no time_scale shrinks (the
#: kitting task: a participant's manipulations are theirs, about five minutes a session in real
#: time) are walked by their own browser test, with the same audit on every page
#: (tests/e2e/test_kitting_browser.py); the preview and turned-away pages they share with every
#: study are checked here on the others.
WALKED_ELSEWHERE = {"tercio-authority"}
STUDY_IDS = sorted(sid for p in STUDIES.glob("*.yaml")
                   if (sid := yaml.safe_load(p.read_text())["id"]) not in WALKED_ELSEWHERE)
PHASE = "document.body.dataset.phase"

# Problems this harness found in pages that other branches own, as (study, page, size) -> reason.
# Each is reported as an expected failure; delete an entry once its owner's fix has merged (the
# test warns about entries that no longer fail).
KNOWN: dict[tuple[str, str, str], str] = {
}


@pytest.fixture(scope="module")
def audit(tmp_path_factory: pytest.TempPathFactory) -> Iterator[PageAudit]:
    where = os.environ.get("TEAMSTUDY_SCREENSHOTS")
    shots = Path(where) if where else tmp_path_factory.mktemp("screenshots")
    shots.mkdir(parents=True, exist_ok=True)
    result = PageAudit(shots)
    yield result
    (shots / "index.txt").write_text("".join(f"{p}\n" for p in result.screenshots))


def _verdict(audit: PageAudit, study: str) -> None:
    """Fail on an unexpected finding; report known ones as an expected failure."""
    found = [f for f in audit.findings if f.study == study]
    unexpected = [f for f in found if f.key not in KNOWN]
    assert not unexpected, "\n".join(map(str, unexpected))
    known = sorted({f.key for f in found})
    stale = [k for k in KNOWN if k[0] == study and k not in known]
    if stale:
        pytest.fail(f"these KNOWN entries no longer fail, remove them: {stale}")
    if known:
        pytest.xfail("; ".join(f"{k}: {KNOWN[k]}" for k in known))


# --- answering a page, as a participant --------------------------------------------------------

FILL = """(answers) => {
  const form = [...document.querySelectorAll('main form')]
    .find((f) => new URL(f.action).origin === location.origin);
  if (!form) return false;
  form.dataset.answered = 'yes';  // the form whose button is pressed next
  const fields = [...form.elements];
  for (const [name, value] of Object.entries(answers)) {
    for (const el of fields.filter((e) => e.name === name)) {
      if (el.type === 'radio') el.checked = el.value === value;
      else if (el.type !== 'hidden') el.value = value;
    }
  }
  // Whatever the study's answers did not cover (a page kind added later): a middle choice, a
  // checked box, a number in range, a few words.
  const radios = fields.filter((e) => e.type === 'radio');
  for (const name of new Set(radios.map((r) => r.name))) {
    const group = radios.filter((r) => r.name === name);
    if (!group.some((r) => r.checked)) group[Math.floor((group.length - 1) / 2)].checked = true;
  }
  for (const el of fields) {
    if (el.type === 'checkbox' && el.required) el.checked = true;
    else if (el.type === 'number' && !el.value) el.value = el.min || '30';
    else if (el.tagName === 'SELECT' && !el.value) el.selectedIndex = el.options.length - 1;
    else if ((el.tagName === 'TEXTAREA' || (el.type === 'text' && el.required)) && !el.value) el.value = 'It was fine.';
  }
  return true;
}"""


def answer_page(page: Page, view: dict) -> None:
    """Fill in the page's form (the answers a careful simulated participant gives, where the page
    is one the simulator knows) and press its button; the next page follows."""
    answers = answer_form(view.get("form") or {"kind": view["page"]["kind"]}, np.random.default_rng(8), None)
    assert page.evaluate(FILL, answers), f"no form on the {view['page']['kind']} page"
    form = "form[data-answered=yes]"
    button = page.locator(f"{form} button[type=submit], {form} button:not([type])").first
    with page.expect_navigation() as nav:
        button.click()
    response = nav.value
    assert response is not None and response.ok, page.locator("main").inner_text()


# --- playing trials ------------------------------------------------------------------------------

def _tower(view: dict) -> bool:
    return view["task"]["type"].startswith("tower")


def _played_here(view: dict) -> bool:
    """The tasks this walk knows how to play in the page (the navigation and the tower); any other
    task is played through the API by its plug-in's own simulated participant, and in the page by
    its own browser test (the assembly task: tests/e2e/test_assembly_browser.py)."""
    return view["task"]["type"].startswith(("tower", "gridworld"))


def play_part_by_plugin(api: ParticipantApi, sid: str) -> dict:
    """Play the rest of the current trials page with the task plug-in's simulated participant,
    through the participant API; when it lets time pass, poll until the server's clock (the view's
    ``trial.now_ms``) has moved that far (a wait on the server's state, not on a duration)."""
    view = api.view(sid)
    index = view["page"]["index"]
    human = participant_for(view["task"]["type"])(np.random.default_rng(3), 0.0)

    def send(event: dict) -> dict:
        return merge_reply(view, api.call("POST", f"/api/sessions/{sid}/events", event))

    def wait(ms: int) -> dict:
        seen = api.view(sid)
        target = int((seen.get("trial") or {}).get("now_ms") or 0) + ms
        for _ in range(100_000):
            if seen["status"] != "playing" or int(seen["trial"].get("now_ms") or 0) >= target:
                return seen
            seen = api.view(sid)
        raise AssertionError("the server's clock did not move")

    for _ in range(5000):
        if view["status"] not in ("ready", "playing") or view["page"]["index"] != index:
            return view
        if view["status"] == "ready":
            human.new_trial()
            view = api.call("POST", f"/api/sessions/{sid}/trials/{view['trial']['index']}/start")
            continue
        view, _ = human.play_step(view, send, lambda: api.view(sid), False, wait)
    raise AssertionError(f"session {sid}: the trials page {index} did not end")


def play_part_by_api(api: ParticipantApi, sid: str) -> dict:
    """Play the rest of the current trials page through the API; returns the view after it."""
    view = api.view(sid)
    index = view["page"]["index"]
    for _ in range(2000):
        if view["status"] not in ("ready", "playing") or view["page"]["index"] != index:
            return view
        trial = view["trial"]
        if view["status"] == "ready":
            view = api.call("POST", f"/api/sessions/{sid}/trials/{trial['index']}/start")
        elif _tower(view):
            step = trial["step_index"]
            if trial.get("pending") is not None:  # a drag the page left under way
                view = merge_reply(view, api.call("POST", f"/api/sessions/{sid}/events",
                                {"type": "drop", "step_index": step, "block": trial["pending"]["block"], "to": None}))
                continue
            block, area = planned_move(trial["state"], trial["target"])
            api.call("POST", f"/api/sessions/{sid}/events", {"type": "press", "step_index": step, "block": block})
            view = merge_reply(view, api.call("POST", f"/api/sessions/{sid}/events", {"type": "drop", "step_index": step, "block": block, "to": area}))
        elif trial.get("awaiting_prediction") is not None:
            goal = view["task"]["goals"][0]["name"]
            view = merge_reply(view, api.call("POST", f"/api/sessions/{sid}/events",
                            {"type": "predict", "step_index": trial["awaiting_prediction"], "goal": goal, "confidence": 3}))
        else:
            action = shortest_path_step(view)["action"] if trial.get("goal") else "idle"
            view = merge_reply(view, api.call("POST", f"/api/sessions/{sid}/events", {"type": "move", "step_index": trial["step_index"], "action": action}))
    raise AssertionError(f"session {sid}: the trials page {index} did not end")


def _click_cell(page: Page, view: dict, x: int, y: int) -> None:
    box = page.locator("#grid").bounding_box()
    assert box is not None
    w, h = box["width"] / view["task"]["width"], box["height"] / view["task"]["height"]
    page.mouse.click(box["x"] + (x + 0.5) * w, box["y"] + (y + 0.5) * h)


def play_trial_in_page(page: Page, api: ParticipantApi, sid: str, study: str, audit: PageAudit) -> None:
    """Play one trial in the participant's page, as a participant does: press the overlay's
    button, then click cells (or Stay, and answer the prediction form) or drag blocks until the
    trial ends. Each kind of moment (the participant's turn, a prediction, the end) is checked
    once."""
    started, seen = False, set()
    for _ in range(200):
        until(page, SETTLED)
        phase = page.evaluate(PHASE)
        if phase == "notice" or (phase == "ready" and not started):
            started = started or phase == "ready"
            page.click("#overlay-button")
            until(page, f"{PHASE} !== '{phase}'")
            continue
        if phase in ("ready", "page", "completed"):
            audit.check(page, study, "task-after-trial" if phase == "ready" else "task-part-over")
            return
        if phase not in seen:
            seen.add(phase)
            audit.check(page, study, f"task-{phase}")
            # The tower's idle timer ran on during the check: a reload (which resumes exactly)
            # gives the next drag its full time.
            page.reload()
            continue
        view = api.view(sid)
        step = page.evaluate("document.body.dataset.step")
        if phase == "predict":
            page.locator("#prediction input[name=goal]").first.check()
            page.locator("#prediction input[name=confidence]").nth(2).check()
            page.click("#predict")
        elif _tower(view):
            drag_block(page, *planned_move(view["trial"]["state"], view["trial"]["target"]))
        elif view["trial"].get("goal"):
            move = shortest_path_step(view)
            _click_cell(page, view, move["x"], move["y"])
        else:
            page.click("#stay")
        until(page, f"({SETTLED}) && (document.body.dataset.step !== '{step}' || {PHASE} !== '{phase}')")
    raise AssertionError(f"{study}: the trial played in the page did not end")


# --- the walk ------------------------------------------------------------------------------------

def walk(page: Page, api: ParticipantApi, base: str, study: str, worker: str, audit: PageAudit) -> str:
    """From the study link to the completion page, checking each page on arrival; returns the
    session id."""
    page.set_viewport_size(SIZES[PHONE])
    page.goto(f"{base}/s/{study}?workerId={worker}&assignmentId={worker}-A1&hitId={worker}-H"
              f"&turkSubmitTo={SANDBOX}")
    audit.check(page, study, "landing")
    with page.expect_navigation(url="**/play/*"):
        page.click("#start")
    sid = page.url.rsplit("/", 1)[1]
    played = False
    for _ in range(200):
        view = api.view(sid)
        kind = view["page"]["kind"]
        if view["status"] == "completed":
            expect(page.locator("#completion-code")).to_have_text(view["completion_code"])
            audit.check(page, study, kind)
            return sid
        if view["status"] == "page":
            audit.check(page, study, kind)
            answer_page(page, view)
            continue
        until(page, SETTLED)
        audit.check(page, study, f"task-{page.evaluate(PHASE)}")
        if not _played_here(view):
            play_part_by_plugin(api, sid)
        else:
            if not played:  # the first trial in the real page, at phone size
                play_trial_in_page(page, api, sid, study, audit)
                played = True
            if api.view(sid)["page"]["index"] == view["page"]["index"]:
                play_part_by_api(api, sid)
        page.reload()
    raise AssertionError(f"{study}: the walk did not reach the completion page")


@pytest.fixture
def fresh_context(browser: Browser, browser_context_args: dict) -> Iterator[BrowserContext]:
    """A second browser (no cookies): another device of the same worker."""
    context = browser.new_context(**browser_context_args)
    yield context
    context.close()


@pytest.fixture(scope="module")
def pages_server(app_server: AppServer, tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    """The shipped studies, with every ``time_scale`` (a timed task's) at 0.02, so that no trial
    waits out real minutes; a pilot server that knows the tests' simulation key."""
    folder = tmp_path_factory.mktemp("pages-studies")
    for path in STUDIES.glob("*.yaml"):
        study = yaml.safe_load(path.read_text())
        if "time_scale" in study["task"]["params"]:
            study["task"]["params"]["time_scale"] = 0.02
        (folder / path.name).write_text(yaml.safe_dump(study, sort_keys=False))
    with app_server("pages-walk", STUDIES_DIR=str(folder), ALLOW_CONDITION_OVERRIDE="true",
                    SIMULATION_KEY=SIM_KEY) as (base, _):
        yield base


@pytest.mark.parametrize("study", STUDY_IDS)
def test_every_page_of_a_study(study: str, page: Page, context: BrowserContext, fresh_context: BrowserContext,
                               pages_server: str, audit: PageAudit) -> None:
    base = pages_server
    worker = f"PAGES{study.replace('-', '').upper()}"
    api = ParticipantApi(context.new_page(), base)
    page.bring_to_front()  # a drag in a page behind another tab is not followed (no focus)
    walk(page, api, base, study, worker, audit)

    page.goto(f"{base}/s/{study}?assignmentId=ASSIGNMENT_ID_NOT_AVAILABLE&hitId={worker}-H")
    expect(page.locator("#start")).to_have_count(0)
    audit.check(page, study, "preview")

    other = fresh_context.new_page()
    other.set_viewport_size(SIZES[PHONE])
    other.goto(f"{base}/s/{study}?workerId={worker}&assignmentId={worker}-A2&hitId={worker}-H2"
               f"&turkSubmitTo={SANDBOX}")
    with other.expect_navigation() as nav:
        other.click("#start")
    assert nav.value is not None and nav.value.status == 403
    audit.check(other, study, "turned-away")
    _verdict(audit, study)


@pytest.fixture(scope="module")
def open_server(app_server: AppServer) -> Iterator[str]:
    """A server with the researcher side open (the shared live server has it closed)."""
    with app_server("pages", RESEARCHER_TOKEN="pages-token") as (base, _):
        yield base


def test_the_pages_between_studies(page: Page, live_server, open_server: str, audit: PageAudit) -> None:
    """The front page, a mistyped link (404), the researcher side, closed (no RESEARCHER_TOKEN)
    and open (its login form), and a form posted where only reading is allowed (405)."""
    base, _ = live_server
    page.set_viewport_size(SIZES[PHONE])
    for name, url, status in (("index", f"{base}/", 200), ("404-study", f"{base}/s/no-such-study", 404),
                              ("404-session", f"{base}/play/no-such-session", 404),
                              ("researcher-closed", f"{base}/researcher/login", 403),
                              ("researcher-login", f"{open_server}/researcher/login", 200)):
        response = page.goto(url)
        assert response is not None and response.status == status, name
        settle(page)
        audit.check(page, "site", name)
    # A 405: a form posted to a page that is only read (an old bookmark's form, a stale tab).
    page.goto(f"{base}/")
    with page.expect_navigation() as nav:
        page.evaluate("""(action) => { const f = document.createElement('form'); f.method = 'post';
                                       f.action = action; document.body.append(f); f.submit(); }""",
                      f"/s/{STUDY_IDS[0]}")
    assert nav.value is not None and nav.value.status == 405
    audit.check(page, "site", "405")
    _verdict(audit, "site")


def test_the_audit_sees_a_violation_and_an_overflow(page: Page, live_server, tmp_path: Path) -> None:
    """The control: a page made wrong on purpose is caught, so silence above means something."""
    base, _ = live_server
    page.set_viewport_size(SIZES[PHONE])
    page.goto(f"{base}/")
    page.evaluate("""() => { const i = document.createElement('img'); i.src = 'data:,'; i.id = 'bad';
                             i.style.width = '600px'; i.style.height = '10px'; document.querySelector('main').append(i);
                             const p = document.createElement('p'); p.id = 'tiny'; p.textContent = 'fine print';
                             p.style.transform = 'scale(0.5)'; document.querySelector('main').append(p); }""")
    audit = PageAudit(tmp_path)
    audit.check(page, "control", "index")
    phone = [f for f in audit.findings if f.size == PHONE]
    assert {f.problem for f in phone} == {"axe:image-alt", "overflow", "small-text"}
    assert any("img#bad" in w for f in phone for w in f.where)
    (tiny,) = [f.where for f in phone if f.problem == "small-text"]  # 16 px x 0.5 (+ rounding)
    assert len(tiny) == 1 and tiny[0].startswith("p#tiny (8.") and tiny[0].endswith('px: "fine print")')
    # 600 px fit the laptops' windows; 16 px scaled by 0.5 is small at every size.
    assert {f.problem for f in audit.findings if f.size != PHONE} == {"axe:image-alt", "small-text"}
    assert len(audit.screenshots) == 3 and all(p.exists() for p in audit.screenshots)


def test_known_problems_name_real_pages() -> None:
    """Each KNOWN entry names a shipped study (or 'site') and one of the sizes."""
    for study, name, size in KNOWN:
        assert study in [*STUDY_IDS, "site"] and size in SIZES and name, (study, name, size)

