"""The assembly page's findings of issue 9, in Chromium, each checked on the page's state (never on
a duration):

- at phone size (390x844, touch) and at 1366x768 (mouse), a practice trial played by dragging: the
  bag across the floor to the table, the pieces into the outline (by finger: Chrome's touch events,
  which the page sees as pointer events of type touch);
- a reload mid-build resumes it: the pieces already placed are drawn in the outline, the server
  counts them;
- the trial's card comes up over the trial's last state (every part built), not the one before;
- the robot's avatar and its speech bubble, at its place, cover neither heading nor label;
- a poll answered before an event but delivered after it (a poll and an event crossing, as under
  load) does not bring back the state before the event: the cause of the rare stall of the
  keyboard/Implicit run (the finished build came back with its pieces out of the outline, and the
  page waited for them to be placed again).
"""

from __future__ import annotations

import re
from collections.abc import Iterator

import httpx
import pytest
import yaml
from playwright.sync_api import Browser, Page, Route

from tests.conftest import STUDIES, AppServer
from tests.e2e.participant import through_consent, until
from tests.utils import steps_of

PHASE = "document.body.dataset.phase"
STEP = "document.body.dataset.step"


def _server(app_server: AppServer, tmp_path_factory: pytest.TempPathFactory, name: str,
            scale: float) -> Iterator[tuple[str, str]]:
    folder = tmp_path_factory.mktemp(name)
    study = yaml.safe_load((STUDIES / "chaski-teaming.yaml").read_text())
    study["task"]["params"]["time_scale"] = scale
    (folder / "chaski-teaming.yaml").write_text(yaml.safe_dump(study))
    with app_server(name, STUDIES_DIR=str(folder), ALLOW_CONDITION_OVERRIDE="true") as served:
        yield served


@pytest.fixture(scope="module")
def fast(app_server: AppServer, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, str]]:
    """time_scale 0.02: a 45 s build lasts 0.9 s."""
    yield from _server(app_server, tmp_path_factory, "assembly-page", 0.02)


@pytest.fixture(scope="module")
def slower(app_server: AppServer, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, str]]:
    """time_scale 0.1: the S2 base lasts 4.5 s at least, so the page polls during it."""
    yield from _server(app_server, tmp_path_factory, "assembly-crossing", 0.1)


class Finger:
    """Drags by touch, through Chrome's touch events."""

    def __init__(self, page: Page) -> None:
        self.cdp = page.context.new_cdp_session(page)

    def drag(self, a: dict, b: dict, steps: int = 12) -> None:
        x0, y0 = a["x"] + a["width"] / 2, a["y"] + a["height"] / 2
        x1, y1 = b["x"] + b["width"] / 2, b["y"] + b["height"] / 2
        self.cdp.send("Input.dispatchTouchEvent", {"type": "touchStart", "touchPoints": [{"x": x0, "y": y0}]})
        for i in range(1, steps + 1):
            f = i / steps
            self.cdp.send("Input.dispatchTouchEvent", {"type": "touchMove",
                                                       "touchPoints": [{"x": x0 + (x1 - x0) * f, "y": y0 + (y1 - y0) * f}]})
        self.cdp.send("Input.dispatchTouchEvent", {"type": "touchEnd", "touchPoints": []})


def _mouse_drag(page: Page, a: dict, b: dict) -> None:
    page.mouse.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2)
    page.mouse.down()
    page.mouse.move(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2, steps=8)
    page.mouse.up()


def _overlap(a: dict | None, b: dict | None) -> bool:
    if not a or not b:
        return False
    return a["x"] < b["x"] + b["width"] and b["x"] < a["x"] + a["width"] and a["y"] < b["y"] + b["height"] \
        and b["y"] < a["y"] + a["height"]


def _robot_covers_nothing(page: Page) -> None:
    robot = page.locator("#robot").bounding_box()
    assert robot is not None and page.evaluate("document.querySelector('#robot').classList.contains('placed')")
    for selector in ("#floor-title", "#table-title", ".structure h3", ".part", "#bags .bag", "#bubble"):
        for box in (page.locator(selector).nth(i).bounding_box() for i in range(page.locator(selector).count())):
            assert not _overlap(robot, box), f"the robot covers {selector}"
    bubble = page.locator("#bubble").bounding_box()
    for selector in ("#floor-title", "#table-title", ".part", "#bags .bag"):
        for box in (page.locator(selector).nth(i).bounding_box() for i in range(page.locator(selector).count())):
            assert not _overlap(bubble, box), f"the bubble covers {selector}"


def _state(base: str, sid: str) -> dict:
    return httpx.get(f"{base}/api/sessions/{sid}").json()


@pytest.mark.parametrize("device", ["phone", "desktop"])
def test_a_practice_trial_by_dragging_with_a_reload_mid_build(device: str, browser: Browser, fast) -> None:
    base, _ = fast
    phone = device == "phone"
    context = browser.new_context(viewport={"width": 390, "height": 844} if phone else {"width": 1366, "height": 768},
                                  has_touch=phone, is_mobile=phone, bypass_csp=True)
    page = context.new_page()
    finger = Finger(page) if phone else None

    def drag(source: str, target: str) -> None:
        page.locator(source).scroll_into_view_if_needed()
        a, b = page.locator(source).bounding_box(), page.locator(target).bounding_box()
        finger.drag(a, b) if finger else _mouse_drag(page, a, b)

    try:
        page.goto(f"{base}/s/chaski-teaming?condition=explicit")
        through_consent(page)
        sid = page.url.rsplit("/", 1)[1]
        until(page, f"{PHASE} === 'ready'")
        _robot_covers_nothing(page)  # the ready card: the robot at its place, not at the workspace's corner
        page.click("#overlay-button")
        until(page, f"{PHASE} === 'your-turn'")
        _robot_covers_nothing(page)
        # The bag across the floor to the table (rule 2: one bag before the first structure).
        drag("#bags .bag[data-bag='pink_squares']", "#table")
        until(page, f"{PHASE} === 'working'")
        assert _state(base, sid)["trial"]["human"]["activity"] == "fetch:pink_squares"
        until(page, f"{PHASE} === 'your-turn'")
        assert [b["place"] for b in _state(base, sid)["trial"]["bags"] if b["name"] == "pink_squares"] == ["table"]
        for part in ("base", "top"):
            page.click(f".part[data-activity='build:S2:{part}'] button")
            until(page, f"{PHASE} === 'working'")
            drag("#tray .piece >> nth=0", "#outline")
            until(page, "document.querySelectorAll('#outline .slot.filled').length === 1")
            for _ in range(1000):  # the server counts the piece once its event is answered
                if _state(base, sid)["trial"]["human"]["placed"] == 1:
                    break
            else:
                raise AssertionError("the server did not count the piece")
            if part == "base":
                page.reload()  # mid-build: the piece placed stays placed
                until(page, f"{PHASE} === 'working'")
                assert page.locator("#outline .slot.filled").count() == 1
                assert page.locator("#tray .piece").count() == 2
            while page.locator("#tray .piece").count():
                filled = page.locator("#outline .slot.filled").count()
                drag("#tray .piece >> nth=0", "#outline")
                until(page, f"document.querySelectorAll('#outline .slot.filled').length === {filled + 1}")
            if part == "base":
                until(page, f"{PHASE} === 'your-turn'")
        # The card over the trial's last state: both parts built.
        until(page, f"{PHASE} === 'ready' || {PHASE} === 'page'")
        assert page.locator("#overlay").is_visible() and "Finished in" in page.locator("#overlay-text").inner_text()
        assert page.locator(".part").count() == 2 and page.locator(".part.done").count() == 2
        assert page.locator("#work").is_hidden()
        _robot_covers_nothing(page)
        view = _state(base, sid)
        assert view["previous_trial"]["status"] == "succeeded"
        shown = page.locator("#overlay-text").inner_text()
        assert f"Best time so far: {round(360.9 * 0.02)} s" in shown  # best_time_plan_s x time_scale
    except Exception:
        page.screenshot(path=f"/tmp/page9/shots/fail-{device}.png", full_page=True)
        raise
    finally:
        context.close()


def _begin_the_practice_base(page: Page) -> None:
    """From the practice trial's card, by keyboard: start the trial, begin the base of Structure 2
    (its pieces are on the table), and wait for its pieces in the tray."""
    until(page, f"{PHASE} === 'ready'")
    page.click("#overlay-button")
    until(page, f"{PHASE} === 'your-turn'")
    page.focus(".part[data-activity='build:S2:base'] button")
    page.keyboard.press("Enter")
    until(page, f"{PHASE} === 'working'")


def test_a_poll_crossing_an_event_does_not_bring_back_the_state_before_it(page: Page, slower) -> None:
    base, _ = slower
    page.set_viewport_size({"width": 1280, "height": 800})
    page.goto(f"{base}/s/chaski-teaming?condition=implicit")
    through_consent(page, keyboard=True)
    sid = page.url.rsplit("/", 1)[1]
    held: list[tuple[Route, object]] = []
    holding = {"on": False}

    def hold(route: Route) -> None:
        # A poll answered by the server now, delivered to the page later (after the event's answer).
        if route.request.method == "GET" and holding["on"]:
            held.append((route, route.fetch()))
            return
        route.continue_()

    page.route(re.compile(rf".*/api/sessions/{sid}$"), hold)
    _begin_the_practice_base(page)
    for _ in range(3):
        page.focus("#tray .piece >> nth=0")
        page.keyboard.press("Enter")
    holding["on"] = True
    for _ in range(10_000):  # the page's next poll, answered while the base is under way
        if held:
            break
        page.evaluate("1")
    else:
        raise AssertionError("the page did not poll during the build")
    holding["on"] = False
    stale = held[0][1].json()
    assert stale["trial"]["human"]["activity"] == "build:S2:base"
    # The bar fills; the page ends the base itself; then the old poll's answer arrives.
    until(page, f"{STEP} === '{stale['trial']['step_index'] + 1}' && {PHASE} === 'your-turn'")
    for route, response in held:
        route.fulfill(response=response)
    until(page, "document.body.dataset.staleViews === '1'")
    assert page.evaluate(PHASE) == "your-turn" and page.evaluate(STEP) == str(stale["trial"]["step_index"] + 1)
    assert page.locator("#work").is_hidden()
    assert page.locator(".part[data-activity='build:S2:base']").get_attribute("class") == "part done"
    page.unroute(re.compile(rf".*/api/sessions/{sid}$"))


def test_a_piece_whose_answer_is_lost_counts_once(page: Page, fast) -> None:
    """A piece's request applied by the server and its answer lost (the connection dropped): the
    page sends it again, the server refuses a piece sent twice (409, with its state), and the page
    takes the piece as counted: the pieces placed meanwhile go on, none comes back to the tray, no
    error is shown, and the server stores each piece once. (Before: the refusal emptied the queue
    and drew the pieces placed meanwhile back in the tray, with the refusal's message.) The retry is
    held until the other two pieces are placed, so they are always queued behind it."""
    base, db_url = fast
    page.set_viewport_size({"width": 1280, "height": 800})
    page.goto(f"{base}/s/chaski-teaming?condition=implicit")
    through_consent(page, keyboard=True)
    sid = page.url.rsplit("/", 1)[1]
    first_piece: list[Route] = []  # the requests of piece 1, in order

    def lose_first_answer(route: Route) -> None:
        event = route.request.post_data_json
        if event["type"] != "place" or event["placed"] != 1:
            route.continue_()
            return
        first_piece.append(route)
        if len(first_piece) == 1:
            route.fetch()  # the server applies it...
            route.abort("connectionreset")  # ...and the page never hears back
        # the retry waits for the test

    page.route(re.compile(rf".*/api/sessions/{sid}/events$"), lose_first_answer)
    _begin_the_practice_base(page)
    assert page.locator("#tray .piece").count() == 3
    page.focus("#tray .piece >> nth=0")
    page.keyboard.press("Enter")
    for _ in range(10_000):  # the page's retry of piece 1
        if len(first_piece) == 2:
            break
        page.evaluate("1")
    else:
        raise AssertionError("the page did not send the piece again")
    for _ in range(2):
        page.focus("#tray .piece >> nth=0")
        page.keyboard.press("Enter")
    assert page.locator("#tray .piece").count() == 0
    first_piece[1].continue_()
    # The base ends (step 2: its begin was step 0's event, its end step 1's) with no piece to redo.
    until(page, f"{STEP} === '2' && {PHASE} === 'your-turn'")
    assert page.locator("#tray .piece").count() == 0
    assert page.locator("#feedback").inner_text() == "" and page.locator("#error").is_hidden()
    rows = steps_of(db_url, sid, actor="human")
    assert [r.details["placed"] for r in rows if r.action == "place:build:S2:base"] == [1, 2, 3]
    assert [r.action for r in rows if not r.action.startswith("place:")] == ["begin:build:S2:base", "end:build:S2:base"]
    page.unroute(re.compile(rf".*/api/sessions/{sid}/events$"))
