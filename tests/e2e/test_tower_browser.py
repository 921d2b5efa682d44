"""A participant builds the practice tower by real drags in Chromium; the stored moves and the
meter's values agree with the server's record."""

from __future__ import annotations

import re

import httpx
import pytest
from playwright.sync_api import Page, expect
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Step, Trial
from teamstudy.sim.tower_human import planned_move
from tests.e2e.test_nav1_browser import through_consent

SETTLED = "['your-turn', 'ready', 'completed', 'notice', 'page'].includes(document.body.dataset.phase)"


def drag_block(page: Page, block: int, area: str) -> None:
    el = page.locator(f'#stage > .block[data-block="{block}"]')
    box = el.bounding_box()
    target = page.locator(f"#area-{area}").bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.mouse.move(target["x"] + target["width"] / 2, target["y"] + target["height"] / 2, steps=12)
    # A big block lags behind the pointer (its speed is capped); hold on until it arrives.
    page.wait_for_function(
        f"document.querySelector('#stage > .block[data-block=\"{block}\"]').dataset.lag === '0'",
        polling="raf", timeout=90_000,  # a state, not a duration: frames come slowly on a busy machine
    )
    page.mouse.up()


def test_participant_builds_a_tower_by_dragging(page: Page, live_server) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 1366, "height": 768})
    page.goto(f"{base}/s/tasc-tower?condition=effort")
    through_consent(page)
    sid = page.url.rsplit("/", 1)[1]
    expect(page.locator("#overlay-button")).to_have_text(re.compile(r"Start practice tower 1 of \d"))
    page.click("#overlay-button")
    intended = []
    for _ in range(40):
        page.wait_for_function(SETTLED)
        if page.evaluate("document.body.dataset.phase") != "your-turn":
            break
        view = httpx.get(f"{base}/api/sessions/{sid}").json()
        shown = float(page.locator("#meter-value").get_attribute("data-value"))
        assert shown == pytest.approx(view["trial"]["exhaustion"])  # the page shows the server's value
        block, area = planned_move(view["trial"]["state"], view["trial"]["target"])
        step = view["trial"]["step_index"]
        drag_block(page, block, area)
        intended.append((block, area))
        page.wait_for_function(f"({SETTLED}) && document.body.dataset.step !== '{step}'"
                               " || document.body.dataset.phase === 'ready'")
    expect(page.locator("#overlay-text")).to_contain_text("Tower built!")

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
