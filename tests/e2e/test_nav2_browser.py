"""Nav 2 in Chromium at laptop and phone sizes: the prediction form is on screen together with the
whole board when it is asked (no scrolling, nothing sideways), and an answer is stored."""

from __future__ import annotations

import httpx
import pytest
from playwright.sync_api import Page, expect
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Prediction, Trial
from tests.e2e.screen import inside_viewport, overlaps, scrolls_sideways
from tests.e2e.test_grid_page import SIZE_IDS, SIZES, open_task
from tests.e2e.participant import until


@pytest.mark.parametrize("size", SIZES, ids=SIZE_IDS)
def test_the_prediction_form_is_visible_with_the_board(page: Page, live_server, size: dict, tmp_path) -> None:
    base, db_url = live_server
    sid = open_task(page, base, "tasc-nav2", size)
    page.click("#overlay-button")
    until(page, "document.body.dataset.phase === 'predict'")
    page.screenshot(path=str(tmp_path / f"nav2-predict-{size['width']}x{size['height']}.png"))
    assert page.evaluate("scrollY") == 0
    assert inside_viewport(page, "#grid")
    assert inside_viewport(page, "#prediction")  # the question, the scale and the Answer button
    assert not overlaps(page.locator("#grid").bounding_box(), page.locator("#prediction").bounding_box())
    assert not scrolls_sideways(page)
    expect(page.locator("#turn")).to_have_text("Before you move, answer:")

    step = httpx.get(f"{base}/api/sessions/{sid}").json()["trial"]["awaiting_prediction"]
    page.check('#prediction input[name="goal"][value="C"]')
    page.check('#prediction input[name="confidence"][value="2"]')
    page.click("#predict")
    until(page, "document.body.dataset.phase === 'your-turn'")
    expect(page.locator("#prediction")).to_be_hidden()
    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        stored = db.scalars(select(Prediction).where(Prediction.session_id == sid)).all()
    assert [(p.trial_index, p.step_index, p.robot_move, p.goal, p.confidence) for p in stored] == \
        [(0, step, 1, "C", 2)]
    assert stored[0].correct == (trial.goal == "C")
