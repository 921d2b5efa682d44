"""A non-square grid (12 x 8) is drawn in its own 3:2 shape, fills its canvas to the bottom row, and
clicks land on the cell under the pointer. The study variant is written here, from nav 1."""

from __future__ import annotations

from collections.abc import Iterator

import httpx
import pytest
import yaml
from playwright.sync_api import Page, expect
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Step, Trial
from tests.conftest import STUDIES, AppServer
from tests.e2e.screen import hex_rgb, pixels, scrolls_sideways
from tests.e2e.test_grid_page import SIZE_IDS, SIZES, cell_point
from tests.e2e.participant import through_consent, until
from tests.e2e.test_nav1_browser import play_trial_by_clicking

WIDTH, HEIGHT = 12, 8
OBSTACLES = [[11, 7], [0, 7], [11, 0], [5, 3], [6, 3]]  # the four corners but the start's, and a wall
GOALS = [{"name": "A", "cell": [0, 3]}, {"name": "B", "cell": [11, 4]}, {"name": "C", "cell": [3, 7]},
         {"name": "D", "cell": [9, 7]}]


@pytest.fixture(scope="module")
def wide_server(tmp_path_factory: pytest.TempPathFactory, app_server: AppServer) -> Iterator[tuple[str, str]]:
    """`teamstudy serve` with one study: nav 1 on a 12 x 8 grid."""
    folder = tmp_path_factory.mktemp("wide")
    study = yaml.safe_load((STUDIES / "tasc-nav1.yaml").read_text())
    study["id"] = "grid-12x8"
    study["task"]["params"].update(width=WIDTH, height=HEIGHT, start=[0, 0], goals=GOALS, obstacles=OBSTACLES)
    (folder / "studies").mkdir()
    (folder / "studies" / "grid-12x8.yaml").write_text(yaml.safe_dump(study, sort_keys=False))
    with app_server("wide", STUDIES_DIR=str(folder / "studies"), ALLOW_CONDITION_OVERRIDE="true") as served:
        yield served


@pytest.mark.parametrize("size", SIZES, ids=SIZE_IDS)
def test_a_12_by_8_grid_is_drawn_in_its_own_shape(page: Page, wide_server, size: dict, tmp_path) -> None:
    base, _ = wide_server
    page.set_viewport_size(size)
    page.goto(f"{base}/s/grid-12x8")
    through_consent(page)
    until(page, "document.body.dataset.phase === 'ready'")
    sid = page.url.rsplit("/", 1)[1]
    task = httpx.get(f"{base}/api/sessions/{sid}").json()["task"]
    page.screenshot(path=str(tmp_path / f"grid-12x8-{size['width']}x{size['height']}.png"))
    assert (task["width"], task["height"]) == (WIDTH, HEIGHT)
    box = page.locator("#grid").bounding_box()
    # 3:2 inside the 1 px border: whole cells, as large as fit, at most 52 px (render.js CELL_PX).
    inner_w, inner_h = box["width"] - 2, box["height"] - 2
    assert inner_w / inner_h == pytest.approx(WIDTH / HEIGHT, abs=0.01)
    assert inner_w / WIDTH <= 52.01
    backing = page.evaluate("[document.getElementById('grid').width, document.getElementById('grid').height]")
    assert backing[0] * HEIGHT == backing[1] * WIDTH
    assert not scrolls_sideways(page)
    # Drawn to the bottom row: the obstacles in three corners are black where the screen shows them,
    # and so is the wall in the middle; an empty cell of the last row is white.
    corners = [cell_point(page, task, {"x": x, "y": y}) for x, y in OBSTACLES]
    assert pixels(page, corners) == [hex_rgb("#111111")] * len(OBSTACLES)
    assert pixels(page, [cell_point(page, task, {"x": 6, "y": 7}, 0.3, 0.3)]) == [(255, 255, 255)]


def test_clicks_on_a_12_by_8_grid_land_on_the_cell_under_the_pointer(page: Page, wide_server) -> None:
    base, db_url = wide_server
    page.set_viewport_size(SIZES[1])
    page.goto(f"{base}/s/grid-12x8")
    through_consent(page)
    sid = page.url.rsplit("/", 1)[1]
    until(page, "document.body.dataset.phase === 'ready'")
    page.click("#overlay-button")
    clicked = play_trial_by_clicking(page, base, sid)
    expect(page.locator("#overlay-text")).to_contain_text("The car reached the goal.")
    with session_factory(db_url)() as db:
        trial = db.scalar(select(Trial).where(Trial.session_id == sid, Trial.trial_index == 0))
        steps = db.scalars(select(Step).where(Step.session_id == sid, Step.trial_index == 0)
                           .order_by(Step.step_index)).all()
    assert trial.status == "succeeded"
    assert [s.action for s in steps if s.actor == "human"] == clicked  # each click, the cell meant
    goal = next(g["cell"] for g in GOALS if g["name"] == trial.goal)
    assert steps[-1].state_after == {"x": goal[0], "y": goal[1]}
