"""A participant plays a nav 1 trial to its end with the keyboard alone, from the study link on:
Tab and Enter through the pages, then on the board the arrow keys choose a cell (two arrows for a
diagonal), Enter moves there and S stays. Focus stays on the board after every move."""

from __future__ import annotations

import time

import httpx
from playwright.sync_api import Page, expect
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Step, Trial
from tests.e2e.participant import SETTLED, through_consent, until
from tests.e2e.test_nav1_browser import shortest_path_step

ARROW = {(1, 0): "ArrowRight", (-1, 0): "ArrowLeft", (0, 1): "ArrowDown", (0, -1): "ArrowUp"}


def keys_for(cursor: tuple[int, int], target: tuple[int, int]) -> list[str]:
    """The arrows that take the cursor from one offset to another (each axis on its own)."""
    keys = []
    dx, dy = target[0] - cursor[0], target[1] - cursor[1]
    keys += [ARROW[(1 if dx > 0 else -1, 0)]] * abs(dx)
    keys += [ARROW[(0, 1 if dy > 0 else -1)]] * abs(dy)
    return keys


def test_a_nav1_trial_played_with_the_keyboard_alone(page: Page, live_server, tmp_path) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 1024, "height": 640})
    page.goto(f"{base}/s/tasc-nav1?condition=value")
    through_consent(page, keyboard=True)
    sid = page.url.rsplit("/", 1)[1]
    until(page, "document.body.dataset.phase === 'ready'")
    expect(page.locator("#overlay-button")).to_be_focused()  # the overlay's button takes the focus
    page.keyboard.press("Enter")

    pressed: list[str] = []
    stayed = False
    deadline = time.monotonic() + 240
    while True:
        until(page, SETTLED)
        if page.evaluate("document.body.dataset.phase") != "your-turn":
            break
        assert time.monotonic() < deadline
        expect(page.locator("#grid")).to_be_focused()  # after the start and after every move
        view = httpx.get(f"{base}/api/sessions/{sid}").json()
        step = view["trial"]["step_index"]
        if not stayed:  # once, the Stay key
            page.keyboard.press("s")
            pressed.append("idle")
            stayed = True
        else:
            move = shortest_path_step(view)
            car = view["trial"]["position"]
            at = tuple(int(v) for v in (page.evaluate("document.getElementById('grid').dataset.cursor") or "0,0").split(","))
            for key in keys_for(at, (move["x"] - car["x"], move["y"] - car["y"])):
                page.keyboard.press(key)
            if len(pressed) == 2:
                page.screenshot(path=str(tmp_path / "nav1-keyboard-cursor.png"))
            assert page.evaluate("document.getElementById('grid').dataset.cursor") == \
                f"{move['x'] - car['x']},{move['y'] - car['y']}"
            page.keyboard.press("Enter")
            pressed.append(move["action"])
        until(page, f"({SETTLED}) && document.body.dataset.step !== '{step}'"
                    " || document.body.dataset.phase !== 'your-turn'")

    expect(page.locator("#overlay-text")).to_contain_text("The car reached the goal.")
    expect(page.locator("#overlay-button")).to_be_focused()  # Enter starts the next trial
    assert page.evaluate("scrollX") == 0  # the arrows moved the cursor, never the page
    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        human = db.scalars(select(Step).where(Step.session_id == sid, Step.trial_index == 0,
                                              Step.actor == "human").order_by(Step.step_index)).all()
    assert trial.status == "succeeded"
    assert [s.action for s in human] == pressed
    assert pressed[0] == "idle" and len(pressed) >= 2
