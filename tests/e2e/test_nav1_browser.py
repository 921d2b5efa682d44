"""A participant plays a whole nav 1 trial in Chromium by clicking cells; the steps are stored."""

from __future__ import annotations

from collections import deque

import httpx
from playwright.sync_api import Page, expect
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Step, Trial
from tests.e2e.participant import SETTLED, through_consent, until


def start_label(label: str) -> str:
    """The overlay's button for a trial label: "Practice 1 of 1" -> "Start practice 1 of 1"."""
    return f"Start {label[0].lower()}{label[1:]}"


def shortest_path_step(view: dict) -> dict:
    """The highlighted move that starts a shortest 8-connected path to the participant's goal."""
    task, trial = view["task"], view["trial"]
    goal = next((g["x"], g["y"]) for g in task["goals"] if g["name"] == trial["goal"])
    blocked = {(o["x"], o["y"]) for o in task["obstacles"]}
    dist, queue = {goal: 0}, deque([goal])
    while queue:
        x, y = queue.popleft()
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                n = (x + dx, y + dy)
                if 0 <= n[0] < task["width"] and 0 <= n[1] < task["height"] and n not in blocked and n not in dist:
                    dist[n] = dist[(x, y)] + 1
                    queue.append(n)
    moves = [m for m in trial["legal_moves"] if m["action"] != "idle"]
    return min(moves, key=lambda m: dist.get((m["x"], m["y"]), 999))


def play_trial_by_clicking(page: Page, base: str, sid: str, refresh_after: int | None = None) -> list[str]:
    """Click the shortest path's next cell on each turn until the trial ends; returns the moves.
    With ``refresh_after``, the page is reloaded once after that many moves."""
    clicked: list[str] = []
    for _ in range(60):
        until(page, SETTLED)
        if page.evaluate("document.body.dataset.phase") != "your-turn":
            break
        expect(page.locator("#turn")).to_contain_text("Your turn")
        view = httpx.get(f"{base}/api/sessions/{sid}").json()
        move = shortest_path_step(view)
        box = page.locator("#grid").bounding_box()
        # Columns and rows each by their own size: a 12 x 8 grid is wider than it is tall.
        cell_w, cell_h = box["width"] / view["task"]["width"], box["height"] / view["task"]["height"]
        step = page.evaluate("document.body.dataset.step")
        page.mouse.click(box["x"] + (move["x"] + 0.5) * cell_w, box["y"] + (move["y"] + 0.5) * cell_h)
        clicked.append(move["action"])
        until(page, f"({SETTLED}) && document.body.dataset.step !== '{step}'"
                    " || document.body.dataset.phase !== 'your-turn'")
        if refresh_after is not None and len(clicked) == refresh_after:
            page.reload()
    until(page, SETTLED)
    return clicked


def test_participant_plays_a_nav1_trial_by_clicking(page: Page, live_server, tmp_path) -> None:
    base, db_url = live_server
    page.set_viewport_size({"width": 1280, "height": 800})
    page.goto(f"{base}/s/tasc-nav1?condition=equal")
    expect(page.get_by_role("heading", name="Drive the car together")).to_be_visible()
    through_consent(page)
    sid = page.url.rsplit("/", 1)[1]
    # The first trial is the practice: labelled so, by the server's label.
    first = httpx.get(f"{base}/api/sessions/{sid}").json()["trial"]
    assert first["practice"] is True
    expect(page.locator("#progress")).to_have_text(first["label"])
    expect(page.locator("#overlay-button")).to_have_text(start_label(first["label"]))
    page.click("#overlay-button")
    clicked = play_trial_by_clicking(page, base, sid)
    view = httpx.get(f"{base}/api/sessions/{sid}").json()
    expect(page.locator("#overlay-text")).to_contain_text("The car reached the goal.")
    # The practice is over: a page says so before the real trials (issue 8, point 6).
    expect(page.locator("#overlay-button")).to_have_text("Continue")
    page.screenshot(path=str(tmp_path / "nav1-after-trial.png"))

    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        steps = db.scalars(select(Step).where(Step.session_id == sid, Step.trial_index == 0)
                           .order_by(Step.step_index)).all()
    assert trial.status == "succeeded" and trial.condition == "equal" and trial.practice
    assert [s.actor for s in steps] == ["robot", "human"] * (len(steps) // 2) + ["robot"] * (len(steps) % 2)
    assert [s.action for s in steps if s.actor == "human"] == clicked
    goal = next(g for g in view["task"]["goals"] if g["name"] == trial.goal)
    assert steps[-1].state_after == {"x": goal["x"], "y": goal["y"]}
    assert steps[0].state_before == {"x": 4, "y": 1}
    for before, after in zip(steps, steps[1:]):
        assert after.state_before == before.state_after
    assert all(s.decision and s.decision["chosen"] == s.action for s in steps if s.actor == "robot")
    assert trial.reward == 100 - len(steps)
    # The overlay and the side panel give the same figures for the trial just played.
    n, points = len(steps), 100 - len(steps)
    expect(page.locator("#overlay-text")).to_contain_text(f"Moves: {n}. Points: {points}.")
    expect(page.locator("#score")).to_have_text(f"Last trial: Moves: {n} · Points: {points}")
    page.click("#overlay-button")
    expect(page.get_by_role("heading", name="The practice is over")).to_be_visible()


def test_a_refresh_resumes_where_the_participant_was(page: Page, live_server) -> None:
    base, _ = live_server
    page.goto(f"{base}/s/tasc-nav2?condition=legibility")
    through_consent(page)
    page.click("#overlay-button")
    # Nav 2: after each robot move, say which goal it is heading to and how sure, then move.
    page.wait_for_function("document.body.dataset.phase === 'predict'")
    page.check('#prediction input[name="goal"][value="B"]')
    page.check('#prediction input[name="confidence"][value="4"]')
    page.click("#predict")
    page.wait_for_function("document.body.dataset.phase === 'your-turn'")
    page.click("#stay")
    page.wait_for_function("document.body.dataset.phase === 'predict' && document.body.dataset.step === '3'")
    page.reload()
    page.wait_for_function("document.body.dataset.phase === 'predict' && document.body.dataset.step === '3'")
    shown = httpx.get(f"{base}/api/sessions/{page.url.rsplit('/', 1)[1]}").json()["trial"]
    assert shown["practice"] is True
    expect(page.locator("#progress")).to_have_text(shown["label"])
    # Nav 2: the goal is not shown as the participant's; the goals carry letters instead.
    expect(page.locator("#legend-other")).to_contain_text("only the robot knows")
    page.goto(f"{base}/s/tasc-nav2")  # the study link again: same session, same place
    page.wait_for_function("document.body.dataset.phase === 'predict' && document.body.dataset.step === '3'")
