"""The nav page as a participant sees it, in Chromium: the board greys at once after a click, the
practice is labelled, the overlay leaves the goal (and the tower's target) in view, the page never
scrolls sideways, and its text and marks have enough contrast."""

from __future__ import annotations

import time

import httpx
import pytest
from playwright.sync_api import Page, Route, expect

from tests.e2e.screen import contrast, css_rgb, hex_rgb, inside_viewport, overlaps, pixels, scrolls_sideways
from tests.e2e.participant import SETTLED, through_consent, until
from tests.e2e.test_nav1_browser import shortest_path_step

SIZES = [{"width": 1280, "height": 800}, {"width": 1024, "height": 640}, {"width": 390, "height": 844}]
SIZE_IDS = ["1280x800", "1024x640", "390x844"]
GOAL = hex_rgb("#1b7a35")  # render.js COLORS.goal
OTHER_GOAL = hex_rgb("#a6dcae")
MOVE = hex_rgb("#8fb8ff")


def open_task(page: Page, base: str, study: str, size: dict) -> str:
    """A new participant on ``study`` at ``size``, at the first trial's overlay; returns the session id."""
    page.set_viewport_size(size)
    page.goto(f"{base}/s/{study}")
    through_consent(page)
    until(page, "document.body.dataset.phase === 'ready'")
    return page.url.rsplit("/", 1)[1]


def cell_point(page: Page, task: dict, cell: dict, fx: float = 0.5, fy: float = 0.5) -> tuple[float, float]:
    """A point inside a grid cell (fx, fy: where in the cell, 0..1), in viewport pixels."""
    box = page.locator("#grid").bounding_box()
    inner_w, inner_h = box["width"] - 2, box["height"] - 2  # inside the 1 px border
    return (box["x"] + 1 + (cell["x"] + fx) * inner_w / task["width"],
            box["y"] + 1 + (cell["y"] + fy) * inner_h / task["height"])


def test_a_click_greys_the_board_before_the_reply(page: Page, live_server) -> None:
    """The reply to the move is held back (as a slow network would, but for as long as the test
    needs, so no duration is involved): the board is grey and says so while it is on its way."""
    base, _ = live_server
    sid = open_task(page, base, "tasc-nav1", SIZES[0])
    page.click("#overlay-button")
    until(page, "document.body.dataset.phase === 'your-turn'")
    view = httpx.get(f"{base}/api/sessions/{sid}").json()
    move = shortest_path_step(view)
    other = next(m for m in view["trial"]["legal_moves"] if m["action"] not in ("idle", move["action"])
                 and (m["x"], m["y"]) not in {(g["x"], g["y"]) for g in view["task"]["goals"]})
    assert pixels(page, [cell_point(page, view["task"], other, 0.2, 0.2)]) == [MOVE]  # blue before

    held: list[Route] = []
    page.route("**/api/sessions/*/events", held.append)
    step = view["trial"]["step_index"]
    page.mouse.click(*cell_point(page, view["task"], move))
    # The click's handler has run when click() returns: the state is read at once, not waited for.
    state = page.evaluate("""() => ({
        pending: document.querySelector('.board').classList.contains('pending'),
        busy: document.querySelector('.board').getAttribute('aria-busy'),
        phase: document.body.dataset.phase,
        turn: document.getElementById('turn').textContent,
        filter: getComputedStyle(document.getElementById('grid')).filter,
        stay: document.getElementById('stay').disabled })""")
    assert state == {"pending": True, "busy": "true", "phase": "busy", "turn": "Sending your move…",
                     "filter": "grayscale(1)", "stay": True}
    deadline = time.monotonic() + 30
    while not held:  # the request reaches the route: the reply has not been sent
        assert time.monotonic() < deadline, "the move was never sent"
        page.evaluate("0")
    # On the screen: the cell that was blue is grey now (no move is offered while one is in flight).
    r, g, b = pixels(page, [cell_point(page, view["task"], other, 0.2, 0.2)])[0]
    assert max(r, g, b) - min(r, g, b) <= 2 and (r, g, b) != MOVE
    assert held[0].request.post_data_json == {"type": "move", "step_index": step, "action": move["action"]}
    held[0].continue_()
    until(page, f"({SETTLED}) && document.body.dataset.step !== '{step}'")
    assert page.evaluate("document.querySelector('.board').classList.contains('pending')") is False
    page.unroute("**/api/sessions/*/events")


def test_the_practice_trial_is_labelled_practice(page: Page, live_server) -> None:
    """The page shows the server's label (it numbers the trials of each part), and the overlay's
    button starts that trial."""
    base, _ = live_server
    sid = open_task(page, base, "tasc-nav1", SIZES[0])
    assert httpx.get(f"{base}/api/sessions/{sid}").json()["trial"]["label"] == "Practice 1 of 1"
    expect(page.locator("#progress")).to_have_text("Practice 1 of 1")
    expect(page.locator("#overlay-button")).to_have_text("Start practice 1 of 1")


@pytest.mark.parametrize("size", SIZES, ids=SIZE_IDS)
@pytest.mark.parametrize("study", ["tasc-nav1", "tasc-nav2"])
def test_the_overlay_leaves_the_goals_in_view(page: Page, live_server, study: str, size: dict, tmp_path) -> None:
    """The card is beside the board (below it on a phone), on screen, and every goal it talks about
    is drawn in its own colour, uncovered, on screen."""
    base, _ = live_server
    sid = open_task(page, base, study, size)
    view = httpx.get(f"{base}/api/sessions/{sid}").json()
    task, goal = view["task"], view["trial"]["goal"]
    page.screenshot(path=str(tmp_path / f"{study}-overlay.png"))
    card = page.locator(".overlay-card").bounding_box()
    assert not overlaps(card, page.locator("#grid").bounding_box())
    assert inside_viewport(page, ".overlay-card")
    expect(page.locator("#overlay-button")).to_be_focused()
    for g in task["goals"]:
        x, y = cell_point(page, task, g)
        assert 0 <= x < size["width"] and 0 <= y < size["height"]
        assert page.evaluate(f"document.elementFromPoint({x}, {y}).id") == "grid"  # nothing over it
        # Near the cell's corner: the fill, away from the star or the letter.
        want = GOAL if g["name"] == goal else OTHER_GOAL
        assert pixels(page, [cell_point(page, task, g, 0.15, 0.15)]) == [want]
    if study == "tasc-nav1":
        expect(page.locator("#overlay-text")).to_contain_text("dark green cell with the star")
        expect(page.locator("#legend-goal")).to_have_text("your goal (dark green, with a star)")
    # The legend's swatches are drawn by the board's own code: the same fills (near a corner, inside
    # the swatch's frame), and for nav 2 the lettered goal.
    swatches = {"goal": GOAL, "otherGoal": OTHER_GOAL, "move": MOVE, "obstacle": (17, 17, 17)}
    for kind, want in swatches.items():
        sw = page.locator(f'canvas.swatch[data-swatch="{kind}"]')
        if not sw.is_visible():
            assert kind == "goal" and study == "tasc-nav2"  # nav 2: no goal is the participant's
            continue
        sw.scroll_into_view_if_needed()
        box = sw.bounding_box()
        assert pixels(page, [(box["x"] + 3, box["y"] + 3)]) == [want], kind


@pytest.mark.parametrize("size", SIZES, ids=SIZE_IDS)
def test_the_tower_overlay_leaves_the_target_in_view(page: Page, live_server, size: dict) -> None:
    """The tower page uses the same overlay: its card leaves the target tower clear and unwashed."""
    base, _ = live_server
    page.set_viewport_size(size)
    page.goto(f"{base}/s/tasc-tower")
    through_consent(page)
    until(page, "document.body.dataset.phase === 'ready'")
    assert css_rgb(page.evaluate("getComputedStyle(document.getElementById('overlay')).backgroundColor"))[3] == 0
    assert not overlaps(page.locator(".overlay-card").bounding_box(), page.locator("#target").bounding_box())
    blocks = page.locator("#target .block")
    assert blocks.count() > 0
    for i in range(blocks.count()):
        box = blocks.nth(i).bounding_box()
        color = css_rgb(blocks.nth(i).evaluate("b => getComputedStyle(b).backgroundColor"))
        shown = pixels(page, [(box["x"] + box["width"] * 0.15, box["y"] + box["height"] / 2)])[0]
        assert max(abs(a - b) for a, b in zip(shown, color[:3])) <= 1


@pytest.mark.parametrize("size", SIZES[1:], ids=SIZE_IDS[1:])
@pytest.mark.parametrize("study", ["tasc-nav1", "tasc-nav2"])
def test_the_nav_page_never_scrolls_sideways(page: Page, live_server, study: str, size: dict) -> None:
    base, _ = live_server
    open_task(page, base, study, size)
    assert not scrolls_sideways(page)
    assert inside_viewport(page, "#grid")
    page.click("#overlay-button")
    until(page, "['your-turn', 'predict'].includes(document.body.dataset.phase)")
    assert not scrolls_sideways(page)
    assert inside_viewport(page, "#grid")


def test_text_and_marks_have_enough_contrast(page: Page, live_server) -> None:
    """WCAG AA: 4.5:1 for the page's text against what is behind it, and for the marks on the board
    (the goal's star, the goal letters, the move dot) against their cells."""
    assert round(contrast((118, 118, 118), (255, 255, 255)), 2) == 4.54  # the helper: #767676 on white
    assert round(contrast((0, 0, 0), (255, 255, 255)), 2) == 21.0
    base, _ = live_server
    for study in ("tasc-nav1", "tasc-nav2"):
        open_task(page, base, study, SIZES[0])
        page.click("#overlay-button")
        until(page, "['your-turn', 'predict'].includes(document.body.dataset.phase)")
        pairs = page.evaluate("""() => {
          const bg = (el) => { for (; el; el = el.parentElement) { const c = getComputedStyle(el).backgroundColor;
                                 if (!c.startsWith('rgba(0, 0, 0, 0')) return c; } return 'rgb(255, 255, 255)'; };
          const sel = '.bar h1, #progress, #turn, #score, .legend dd, #keys, summary, .prediction legend, .prediction label, .prediction .scale, #predict';
          return [...document.querySelectorAll(sel)].filter((e) => e.offsetParent && e.textContent.trim())
            .map((e) => [e.id || e.className || e.tagName, getComputedStyle(e).color, bg(e)]);
        }""")
        assert len(pairs) >= 9
        for name, fg, back in pairs:
            assert contrast(css_rgb(fg), css_rgb(back)) >= 4.5, (study, name, fg, back)
    colors = page.evaluate("import('/static/js/gridworld/render.js').then((m) => m.COLORS)")
    for mark, cell in [("goalMark", "goal"), ("letter", "otherGoal"), ("moveMark", "move")]:
        assert contrast(hex_rgb(colors[mark]), hex_rgb(colors[cell])) >= 4.5, (mark, cell)
