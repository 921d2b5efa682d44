"""A participant builds the practice tower by real drags in Chromium; the stored moves and the
meter's values agree with the server's record."""

from __future__ import annotations

import re
from collections.abc import Callable

import httpx
import pytest
from playwright.sync_api import Page, expect
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Step, Trial
from teamstudy.tasks.tower.participant import planned_move
from tests.e2e.participant import SETTLED, open_tower, through_consent
from tests.e2e.screen import contrast, css_rgb
from tests.utils import steps_of


def drag_block(page: Page, block: int, area: str) -> bool:
    """Drag ``block`` onto ``area`` and hold until it gets there; False when the robot's idle step
    began before the press (a busy machine can take 3 s between two actions), so nothing was
    dragged and the caller waits for the next turn."""
    selector = f'#stage > .block[data-block="{block}"]'
    box = page.locator(selector).bounding_box()
    target = page.locator(f"#area-{area}").bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    # The press either starts this drag or finds the idle step under way (a state, either way).
    page.wait_for_function(f"document.querySelector('{selector}').classList.contains('dragging')"
                           " || document.body.dataset.phase !== 'your-turn'")
    if not page.evaluate(f"document.querySelector('{selector}').classList.contains('dragging')"):
        page.mouse.up()
        return False
    page.mouse.move(target["x"] + target["width"] / 2, target["y"] + target["height"] / 2, steps=12)
    # A big block lags behind the pointer (its speed is capped); hold on until it arrives.
    page.wait_for_function(
        f"document.querySelector('#stage > .block[data-block=\"{block}\"]').dataset.lag === '0'",
        polling="raf", timeout=90_000,  # a state, not a duration: frames come slowly on a busy machine
    )
    page.mouse.up()
    return True


def build_the_tower(page: Page, base: str, sid: str, move: Callable[[Page, int, str], bool],
                    check: Callable[[dict], None]) -> tuple[list[tuple[int, str]], dict]:
    """Make the planned moves with ``move`` while it is the participant's turn, ``check`` the
    server's view before each; returns the moves made (block, area) and the last view."""
    intended = []
    for _ in range(40):
        page.wait_for_function(SETTLED)
        if page.evaluate("document.body.dataset.phase") != "your-turn":
            break
        view = httpx.get(f"{base}/api/sessions/{sid}").json()
        check(view)
        block, area = planned_move(view["trial"]["state"], view["trial"]["target"])
        step = view["trial"]["step_index"]
        if move(page, block, area):
            intended.append((block, area))
        # The next step, or the trial's end: the next trial's start, or (after the practice) the
        # overlay that leads to the practice-over page.
        page.wait_for_function(f"({SETTLED}) && document.body.dataset.step !== '{step}'"
                               " || ['ready', 'page'].includes(document.body.dataset.phase)")
    return intended, view


def test_participant_builds_a_tower_by_dragging(page: Page, live_server) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 1366, "height": 768})
    sid = open_tower(page, base, "effort")

    def meter_shows_the_server_value(view: dict) -> None:
        shown = float(page.locator("#meter-value").get_attribute("data-value"))
        assert shown == pytest.approx(view["trial"]["exhaustion"])

    intended, view = build_the_tower(page, base, sid, drag_block, meter_shows_the_server_value)
    expect(page.locator("#overlay-text")).to_contain_text("Tower built!")
    # Under the "part finished" overlay the board shows the tower the last step built, bottom first.
    on_table = page.evaluate("""[...document.querySelectorAll('#stage > .block')]
        .filter((b) => b.getAttribute('aria-label').includes('in the table'))
        .sort((a, b) => parseFloat(b.style.top) - parseFloat(a.style.top)).map((b) => Number(b.dataset.block))""")
    assert on_table == view["trial"]["target"]

    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        rows = db.scalars(select(Step).where(Step.session_id == sid, Step.trial_index == 0)
                          .order_by(Step.step_index, Step.id)).all()
    assert trial.status == "succeeded" and trial.practice
    human = [r for r in rows if r.actor == "human" and r.details["pressed_block"] is not None]
    assert [(h.details["pressed_block"], h.details["drop"]) for h in human] == intended
    assert all(h.action != "idle" for h in human)  # every drag landed on a legal area
    # The meter: rate x the charged time, the smallest of the server's press-to-drop time, the hold
    # the page reported and the 10 s cap, as the page showed it.
    for h in human:
        d = h.details
        assert d["input"] == "pointer" and d["page_ms"] is not None and d["cap_ms"] == 10_000
        assert d["charged_ms"] == min(d["server_ms"], d["page_ms"], 10_000)
    drag_total = sum(h.details["charged_ms"] for h in human) / 1000
    assert trial.exhaustion == pytest.approx(8.2 * drag_total)
    assert human[-1].details["exhaustion_after"] == pytest.approx(trial.exhaustion)
    expect(page.locator("#overlay-text")).to_contain_text(
        f"Exhaustion at the end: {round(trial.exhaustion)}%")
    towers = {"T1": [5, 2, 1, 3, 4, 6, 0], "T2": [4, 2, 5, 1, 3, 6, 0], "T3": [2, 5, 4, 0, 6, 1, 3]}
    assert rows[-1].state_after["table"] == towers[trial.goal]


# ---- the keyboard alone -------------------------------------------------------------------------

def focused(page: Page) -> dict:
    return page.evaluate("""() => { const a = document.activeElement;
      return {block: a.dataset.block ?? null, area: a.dataset.area ?? null, onBoard: document.getElementById('stage').contains(a)}; }""")


def keyboard_move(page: Page, block: int, area: str) -> bool:
    """Arrow keys to ``block``, Enter, arrow keys to ``area``, Enter. False when the idle timeout
    began the step first (the pick was refused; nothing was sent for it)."""
    for _ in range(10):
        if focused(page)["block"] == str(block):
            break
        page.keyboard.press("ArrowRight")
    assert focused(page)["block"] == str(block)
    page.keyboard.press("Enter")
    if not page.evaluate("!!document.querySelector('#stage > .block.picked')"):
        return False
    for _ in range(3):
        if focused(page)["area"] == area:
            break
        page.keyboard.press("ArrowRight")
    assert focused(page)["area"] == area
    page.keyboard.press("Enter")
    return True


def test_a_tower_is_built_with_the_keyboard_alone(page: Page, live_server) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 1024, "height": 640})
    page.goto(f"{base}/s/tasc-tower?condition=effort")
    through_consent(page, keyboard=True)
    sid = page.url.rsplit("/", 1)[1]
    page.wait_for_function("document.body.dataset.phase === 'ready'")
    assert page.evaluate("document.activeElement.id") == "overlay-button"  # the overlay takes the focus
    page.keyboard.press("Enter")

    def focus_is_on_the_board(_: dict) -> None:  # after the start, and after every move
        assert focused(page)["onBoard"]

    intended, _ = build_the_tower(page, base, sid, keyboard_move, focus_is_on_the_board)
    expect(page.locator("#overlay-text")).to_contain_text("Tower built!")
    assert page.evaluate("document.activeElement.id") == "overlay-button"

    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        rows = db.scalars(select(Step).where(Step.session_id == sid, Step.trial_index == 0, Step.actor == "human")
                          .order_by(Step.step_index)).all()
    pressed = [r for r in rows if r.details["pressed_block"] is not None]
    assert [(r.details["pressed_block"], r.details["drop"]) for r in pressed] == intended
    assert all(r.action != "idle" and r.details["input"] == "keyboard" for r in pressed)
    # Charged as a drag at the speed cap: distance units x 140 px / (600 / size units) px/s.
    units = {0: 1, 1: 2, 2: 3, 3: 1, 4: 2, 5: 3, 6: 2}
    for r in pressed:
        distance = 2 if r.action.startswith(("place_prep", "removeblock_prep")) else 1
        assert r.details["keyboard_ms"] == round(distance * 140 / (600 / units[r.details["pressed_block"]]) * 1000)
        # ... but never more than the step took on the server's clock.
        assert r.details["charged_ms"] == min(r.details["keyboard_ms"], r.details["server_ms"])
    assert trial.status == "succeeded"
    assert trial.exhaustion == pytest.approx(8.2 * sum(r.details["charged_ms"] for r in rows) / 1000)


# ---- contrast -----------------------------------------------------------------------------------

def test_the_wcag_formula_of_the_tests_matches_known_ratios() -> None:
    assert contrast((0, 0, 0), (255, 255, 255)) == pytest.approx(21.0)
    assert contrast((255, 255, 255), (168, 198, 134)) == pytest.approx(1.90, abs=0.01)  # the 1.9:1
    assert contrast((118, 118, 118), (255, 255, 255)) == pytest.approx(4.54, abs=0.01)  # #767676


def test_every_block_number_reaches_4_5_to_1(page: Page, live_server) -> None:
    base, _ = live_server
    page.goto(f"{base}/s/tasc-tower?condition=value")
    through_consent(page)
    page.wait_for_function("document.body.dataset.phase === 'ready'")
    colours = page.evaluate("""[...document.querySelectorAll('.block')].map(b => {
      const s = getComputedStyle(b); return [b.dataset.block, s.color, s.backgroundColor]; })""")
    assert len(colours) == 14  # the seven blocks and the seven of the target tower
    for block, fg, bg in colours:
        assert contrast(css_rgb(fg), css_rgb(bg)) >= 4.5, (block, fg, bg)
    # The rule for any colour a study may give: the better of black and white, never below 4.5.
    checked = page.evaluate("""async () => {
      const m = await import('/static/js/tower/contrast.js');
      return ['#a8c686', '#f3a712', '#669bbc', 'yellow', 'navy', '#777777', '#767676', 'hsl(200 50% 50%)',
              'rgb(0 128 255)', 'oklch(70% 0.1 150)', 'rebeccapurple', '#808080']
        .map(c => [c, m.rgbOf(c), m.textOn(c)]); }""")
    for colour, bg, text in checked:
        fg = (0, 0, 0) if text == "#000000" else (255, 255, 255)
        other = (255, 255, 255) if fg == (0, 0, 0) else (0, 0, 0)
        assert contrast(fg, tuple(bg)) >= 4.5, colour
        assert contrast(fg, tuple(bg)) >= contrast(other, tuple(bg)), colour


# ---- the screen sizes ---------------------------------------------------------------------------

@pytest.mark.parametrize(("width", "height", "layout"), [(390, 844, "narrow"), (1024, 640, "wide"), (1280, 800, "wide")])
def test_the_tower_fits_the_screen_with_legible_labels(browser, live_server, tmp_path, width, height, layout) -> None:
    base, _ = live_server
    context = browser.new_context(viewport={"width": width, "height": height}, has_touch=width < 500,
                                  bypass_csp=True)
    page = context.new_page()
    sid = open_tower(page, base, "value")
    page.screenshot(path=str(tmp_path / f"tower-{width}x{height}.png"))
    fit = page.evaluate("""() => {
      const stage = document.getElementById('stage');
      const r = stage.getBoundingClientRect();
      const scale = r.width / stage.offsetWidth;
      const px = (el) => parseFloat(getComputedStyle(el).fontSize) * scale;
      return {layout: stage.dataset.layout, scale, scrollWidth: document.documentElement.scrollWidth,
              stageRight: r.right, stageBottom: r.bottom + window.scrollY,
              blockFont: Math.min(...[...document.querySelectorAll('.block')].map(px)),
              labelFont: Math.min(...[...document.querySelectorAll('.area > span, .target > span')].map(px)),
              blocksInside: [...document.querySelectorAll('#stage .block')].every(b => {
                const q = b.getBoundingClientRect();
                return q.left >= r.left - 1 && q.right <= r.right + 1 && q.top >= r.top - 1 && q.bottom <= r.bottom + 1; })};
    }""")
    assert fit["layout"] == layout and fit["scale"] == 1  # nothing shrunk
    assert fit["scrollWidth"] <= width  # no horizontal scrolling
    assert fit["stageRight"] <= width and fit["stageBottom"] <= height  # the whole board in the first screen
    assert fit["blockFont"] >= 14 and fit["labelFont"] >= 14 and fit["blocksInside"]
    if width < 500:  # and a block is dragged by touch at that size
        from tests.e2e.test_tower_endurance import Touch

        touch = Touch(page)
        view = httpx.get(f"{base}/api/sessions/{sid}").json()
        block, area = planned_move(view["trial"]["state"], view["trial"]["target"])
        b = page.locator(f'#stage > .block[data-block="{block}"]').bounding_box()
        a = page.locator(f"#area-{area}").bounding_box()
        touch.down(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2)
        touch.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2, steps=6)
        page.wait_for_function(f"document.querySelector('#stage > .block[data-block=\"{block}\"]').dataset.lag === '0'",
                               polling="raf", timeout=60_000)
        touch.up()
        page.wait_for_function(f"({SETTLED}) && document.body.dataset.step === '1'")
        expect(page.locator("#feedback")).to_contain_text(f"You moved block {block} to")
    context.close()


# ---- the drop at the release, the live meter, a block that went back, a restart -----------------

def crawl(page: Page, speed_cap: float) -> None:
    """Every view the page receives gets this speed cap: at 1 px/s the robot's animation of a move
    would take minutes, so a drop sent only after it would never come."""
    def handle(route):
        response = route.fetch()
        try:
            body = response.json()
        except ValueError:
            route.fulfill(response=response)
            return
        if isinstance(body, dict) and isinstance(body.get("task"), dict):
            body["task"]["speed_cap"] = speed_cap
        route.fulfill(response=response, json=body)

    page.route("**/api/sessions/**", handle)


def test_the_drop_is_sent_at_release_while_the_robot_still_moves(page: Page, live_server) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 1024, "height": 640})
    crawl(page, 1)
    sid = open_tower(page, base, "effort")
    expect(page.locator("#idle")).to_have_class(re.compile(r"\bon\b"))  # the idle countdown shows
    expect(page.locator("#idle-text")).to_have_text(re.compile(r"Robot moves in [123] s"))
    block = page.locator('#stage > .block[data-block="5"]').bounding_box()
    prep = page.locator("#area-prep").bounding_box()
    page.mouse.move(block["x"] + 20, block["y"] + 17)
    page.mouse.down()
    page.mouse.move(prep["x"] + prep["width"] / 2, prep["y"] + 40, steps=4)
    expect(page.locator("#idle")).not_to_have_class(re.compile(r"\bon\b"))  # a step is under way
    # The robot is under way (its block marked) and the meter rises while the block is held.
    page.wait_for_function("document.querySelector('#stage > .block.robot') !== null")
    page.wait_for_function("Number(document.getElementById('meter').getAttribute('aria-valuenow')) >= 2")
    with page.expect_request(lambda r: r.url.endswith("/events") and (r.post_data_json or {}).get("type") == "drop") as sent:
        page.mouse.up()  # the block crawls at 1/3 px/s: it is let go long before it reaches prep
    body = sent.value.post_data_json
    assert body["block"] == 5 and body["to"] is None and body["input"] == "pointer" and body["held_ms"] > 0
    page.wait_for_function(f"({SETTLED}) && document.body.dataset.step === '1'")
    expect(page.locator("#feedback")).to_contain_text(
        "Block 5 went back: you let go before it reached prep (a large block moves slowly).")
    human = steps_of(db_url, sid, actor="human")[0]
    d = human.details
    assert human.action == "idle" and d["page_ms"] == body["held_ms"]
    assert d["charged_ms"] == min(d["server_ms"], d["page_ms"], 10_000)
    cost = 8.2 * d["charged_ms"] / 1000
    expect(page.locator("#feedback")).to_contain_text(f"This move cost {cost:.1f}%.")
    shown = float(page.locator("#meter-value").get_attribute("data-value"))
    assert shown == pytest.approx(cost)  # the server's value replaced the projection
    assert page.get_attribute("#meter", "aria-valuenow") == str(round(cost))


def test_a_restart_is_an_overlay_and_the_idle_timeout_waits_for_it(page: Page, live_server) -> None:
    from sqlalchemy.orm.attributes import flag_modified

    base, db_url = live_server
    page.set_viewport_size({"width": 1024, "height": 640})
    sid = open_tower(page, base, "value")
    with session_factory(db_url)() as db:  # as if the participant had tired to 99.5% already
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        trial.task_state = {**trial.task_state, "exhaustion": 99.5}
        flag_modified(trial, "task_state")
        db.commit()
    page.reload()
    page.wait_for_function("document.body.dataset.phase === 'your-turn'")
    expect(page.locator("#meter-value")).to_have_text("100%")
    assert page.get_attribute("#meter", "aria-valuenow") == "100"  # 99.5 rounds to 100
    block = page.locator('#stage > .block[data-block="0"]').bounding_box()
    prep = page.locator("#area-prep").bounding_box()
    page.mouse.move(block["x"] + 10, block["y"] + 10)
    page.mouse.down()
    page.mouse.move(prep["x"] + prep["width"] / 2, prep["y"] + 40, steps=4)
    page.wait_for_function("document.querySelector('#stage > .block[data-block=\"0\"]').dataset.lag === '0'",
                           polling="raf")
    page.mouse.up()
    page.wait_for_function("document.body.dataset.phase === 'notice'")
    expect(page.locator("#overlay-text")).to_contain_text("You reached 100% exhaustion, so the tower started over")
    expect(page.locator("#overlay")).to_be_visible()
    expect(page.locator("#meter-value")).to_have_text("0%")
    # While the notice is up, no idle countdown runs, so the robot cannot start a step alone.
    expect(page.locator("#idle")).not_to_have_class(re.compile(r"\bon\b"))
    assert len(steps_of(db_url, sid, actor="human")) == 1
    assert page.evaluate("document.activeElement.id") == "overlay-button"
    page.keyboard.press("Enter")
    page.wait_for_function("document.body.dataset.phase === 'your-turn'")
    expect(page.locator("#idle")).to_have_class(re.compile(r"\bon\b"))
    assert page.evaluate("document.getElementById('stage').contains(document.activeElement)")
    [human] = steps_of(db_url, sid, actor="human")
    assert human.details["restart"] is True and human.action == "place_prep:0"


def test_a_reload_mid_drag_ends_that_step_at_no_cost(page: Page, live_server) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 1024, "height": 640})
    sid = open_tower(page, base, "value")
    block = page.locator('#stage > .block[data-block="3"]').bounding_box()
    page.mouse.move(block["x"] + 10, block["y"] + 10)
    page.mouse.down()
    page.mouse.move(block["x"] + 60, block["y"] + 30, steps=3)
    for _ in range(200):  # the press has reached the server (a state, polled)
        if httpx.get(f"{base}/api/sessions/{sid}").json()["trial"]["pending"] is not None:
            break
        page.wait_for_function("true", polling="raf")
    page.reload()
    page.mouse.up()
    page.wait_for_function(f"({SETTLED}) && document.body.dataset.step === '1'")
    expect(page.locator("#feedback")).to_contain_text("interrupted when the page was reloaded: block 3 went back, at no cost")
    [human] = steps_of(db_url, sid, actor="human")
    assert human.action == "idle" and human.details["input"] == "resume" and human.details["charged_ms"] == 0
    assert human.details["pressed_block"] == 3 and human.details["exhaustion_after"] == 0
