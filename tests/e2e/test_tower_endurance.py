"""A drag is never lost: several hundred drags in Chromium, by mouse and by touch, fast and slow,
stopped and held while a heavy block catches up, let go while it still lags, held until the meter
is full; after every one the page shows the server's state with every block at a finite position,
and at the end the stored steps are exactly the drags made, in order, each charged by the rule.

The study is the shipped tower with a long idle timeout (no step may start by itself between two
drags), a faster meter (so that a held block reaches 100% within the 10 s cap) and a shorter step
cap (so that trials end and the next begins). Most drags run at a faster speed cap (4800 px/s for a
small block, 1600 for a large one), so that a few hundred fit in about a minute; some run at the
shipped cap (600 px/s), where a heavy block lags longest behind the pointer, the windows in which
the old NaN freeze struck.
Nothing waits on a duration: every wait is on a state of the page.
"""

from __future__ import annotations

import random
import shutil
from collections.abc import Iterator

import httpx
import pytest
import yaml
from playwright.sync_api import Browser, Page
from sqlalchemy import select

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.db.models import Step
from teamstudy.tasks.tower.participant import planned_move
from tests.conftest import AppServer
from tests.e2e.participant import SETTLED, through_consent
from tests.utils import SIM_KEY

# Speed cap (px/s for a small block) -> the drags made at it: 240 in all.
DRAGS_AT = {4800: 200, 600: 40}
RATE = 40.0  # %/s: a held block fills the meter from 0 in 2.5 s, well within the 10 s cap
MODES = ("mouse-fast", "mouse-slow", "touch-fast", "mouse-hold", "touch-slow", "mouse-early",
         "touch-hold", "touch-early")


@pytest.fixture(scope="module", params=sorted(DRAGS_AT, reverse=True), ids=lambda cap: f"speed-cap-{cap}")
def fast_tower(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory,
               app_server: AppServer) -> Iterator[tuple[str, str, int]]:
    """A server with the shipped tower study at the endurance pace; yields (base URL, database URL,
    speed cap)."""
    root = tmp_path_factory.mktemp("endurance")
    studies = root / "studies"
    studies.mkdir()
    study = yaml.safe_load((REPO_ROOT / "studies" / "tasc-tower.yaml").read_text())
    study["task"]["params"].update(speed_cap=request.param, idle_timeout_s=3600, exhaustion_rate=RATE, step_cap=40)
    (studies / "tasc-tower.yaml").write_text(yaml.safe_dump(study, sort_keys=False))
    shutil.copy(REPO_ROOT / "studies" / "tasc-nav1.yaml", studies)  # any second study will do
    with app_server("endurance", STUDIES_DIR=str(studies), ALLOW_CONDITION_OVERRIDE="true",
                    SIMULATION_KEY=SIM_KEY) as (base, url):
        yield base, url, request.param


class Touch:
    """One finger on the page, through the DevTools protocol (Chromium turns it into pointer
    events of type touch, as on a phone)."""

    def __init__(self, page: Page) -> None:
        self.cdp = page.context.new_cdp_session(page)
        self.at = (0.0, 0.0)

    def down(self, x: float, y: float) -> None:
        self.at = (x, y)
        self.cdp.send("Input.dispatchTouchEvent", {"type": "touchStart", "touchPoints": [{"x": x, "y": y}]})

    def move(self, x: float, y: float, steps: int = 1) -> None:
        x0, y0 = self.at
        for i in range(1, steps + 1):
            px, py = x0 + (x - x0) * i / steps, y0 + (y - y0) * i / steps
            self.cdp.send("Input.dispatchTouchEvent", {"type": "touchMove", "touchPoints": [{"x": px, "y": py}]})
        self.at = (x, y)

    def up(self) -> None:
        self.cdp.send("Input.dispatchTouchEvent", {"type": "touchEnd", "touchPoints": []})


class Mouse:
    def __init__(self, page: Page) -> None:
        self.mouse = page.mouse

    def down(self, x: float, y: float) -> None:
        self.mouse.move(x, y)
        self.mouse.down()

    def move(self, x: float, y: float, steps: int = 1) -> None:
        self.mouse.move(x, y, steps=steps)

    def up(self) -> None:
        self.mouse.up()


def centre(b: dict) -> tuple[float, float]:
    return b["x"] + b["w"] / 2, b["y"] + b["h"] / 2


def wait_lag_zero(page: Page, block: int) -> None:
    page.wait_for_function(
        f"document.querySelector('#stage > .block[data-block=\"{block}\"]').dataset.lag === '0'",
        polling="raf", timeout=60_000)


class Participant:
    """One participant in a browser context of its own (no shared resume cookie) who drags on and
    on; a new participant takes over when a session's towers are all done."""

    def __init__(self, browser: Browser, base: str, rng: random.Random) -> None:
        self.browser, self.base, self.rng = browser, base, rng
        self.context = None
        self.made: dict[str, list[dict]] = {}
        self.errors: list[str] = []
        self.restarts_seen = 0
        self.pending: dict | None = None

    def _new_session(self) -> None:
        if self.context is not None:
            self.context.close()
        self.context = self.browser.new_context(viewport={"width": 1024, "height": 640}, has_touch=True,
                                                bypass_csp=True)
        self.page = self.context.new_page()
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(f"{self.base}/s/tasc-tower?condition=effort")
        through_consent(self.page)
        self.sid = self.page.url.rsplit("/", 1)[1]
        self.devices = {"mouse": Mouse(self.page), "touch": Touch(self.page)}
        self.made[self.sid] = []

    def _ready(self) -> dict:
        """Press on through overlays until it is the participant's turn; returns the page's state."""
        while True:
            if self.context is None:
                self._new_session()
            self.page.wait_for_function(SETTLED, polling="raf", timeout=60_000)
            state = self.page.evaluate(STATE)
            if state["phase"] in ("ready", "notice"):
                self.page.click("#overlay-button")
                self.page.wait_for_function("!['ready', 'notice'].includes(document.body.dataset.phase)",
                                            polling="raf", timeout=60_000)
                continue
            if state["phase"] != "your-turn":  # this session's towers are over: a new participant
                self.context.close()
                self.context = None
                continue
            return state

    def drag(self, i: int) -> None:
        """Make drag ``i`` up to the release; ``settle`` checks what it did."""
        state = self._ready()
        page = self.page
        trial = httpx.get(f"{self.base}/api/sessions/{self.sid}").json()["trial"]
        drops = {int(b): areas for b, areas in trial["legal_drops"].items() if areas}
        device_name, pace = MODES[i % len(MODES)].split("-")
        device = self.devices[device_name]
        if i % 50 == 49:
            pace = "full"  # hold until the projected meter is full: the tower starts over
        block, area = planned_move(trial["state"], trial["target"])
        if block not in drops or self.rng.random() < 0.5:
            block = self.rng.choice(sorted(drops))
            area = self.rng.choice(["storage", "prep", "table"])  # legal or not
        start = centre(state["blocks"][str(block)])
        goal = centre(state["areas"][area])
        device.down(*start)
        if pace == "fast":
            device.move(*goal, steps=2)
            wait_lag_zero(page, block)
        elif pace == "slow":
            device.move(*goal, steps=8)
            wait_lag_zero(page, block)
        elif pace == "hold":  # stop half-way while the block lags, hold until it arrives, go on
            device.move((start[0] + goal[0]) / 2, (start[1] + goal[1]) / 2 - 40, steps=1)
            wait_lag_zero(page, block)
            device.move(*goal, steps=3)
            wait_lag_zero(page, block)
        elif pace == "full":
            device.move(*goal, steps=3)
            page.wait_for_function("document.getElementById('meter').classList.contains('full')",
                                   polling="raf", timeout=60_000)
            # The live meter: the projection shows the limit while the block is still held.
            assert page.get_attribute("#meter", "aria-valuenow") == "100"
        device.up()  # "early": let go at once, the block still on its way
        self.pending = {"block": block, "area": area, "legal": area in drops[block], "pace": pace,
                        "step": trial["step_index"], "trial": trial["index"], "mode": MODES[i % len(MODES)]}

    def settle(self) -> None:
        """Wait until the page shows the drop's outcome; every block sane."""
        drag, self.pending = self.pending, None
        self.page.wait_for_function(
            f"({SETTLED}) && document.body.dataset.step !== '{drag['step']}'"
            " || ['ready', 'notice', 'page'].includes(document.body.dataset.phase)", polling="raf", timeout=60_000)
        state = self.page.evaluate(STATE)
        assert state["sane"], f"{drag} left a block broken: {state}"
        drag["feedback"] = state["feedback"]
        if state["overlay"] and "100% exhaustion" in state["overlayText"]:
            self.restarts_seen += 1
            assert not state["idleOn"]  # the idle countdown waits for the notice
        self.made[self.sid].append(drag)


# The page in one call: its phase, every block and area, the sanity of every block, the messages.
STATE = """() => {
  const box = (el) => { const r = el.getBoundingClientRect(); return {x: r.x, y: r.y, w: r.width, h: r.height}; };
  const blocks = [...document.querySelectorAll('#stage > .block')];
  const out = {phase: document.body.dataset.phase, areas: {}, blocks: {},
    sane: blocks.every(b => Number.isFinite(parseFloat(b.style.left)) && Number.isFinite(parseFloat(b.style.top))
      && !b.classList.contains('dragging') && (b.dataset.lag === undefined || b.dataset.lag === '0')),
    feedback: document.getElementById('feedback').textContent,
    overlay: !document.getElementById('overlay').hidden,
    overlayText: document.getElementById('overlay-text').textContent,
    idleOn: document.getElementById('idle').classList.contains('on')};
  for (const a of ['storage', 'prep', 'table']) out.areas[a] = box(document.getElementById('area-' + a));
  for (const b of blocks) out.blocks[b.dataset.block] = box(b);
  return out;
}"""


def test_several_hundred_drags_are_never_lost(browser: Browser, fast_tower) -> None:
    base, db_url, speed_cap = fast_tower
    n_drags = DRAGS_AT[speed_cap]
    # Two participants at once: while one's drop is on its way, the other drags.
    players = [Participant(browser, base, random.Random(seed)) for seed in (8, 9)]
    for i in range(0, n_drags, len(players)):
        for k, player in enumerate(players):
            player.drag(i + k)
        for player in players:
            player.settle()
    for player in players:
        player.context.close()
        assert player.errors == []

    restarts = paces = 0
    seen_paces = set()
    for player in players:
        for sid, drags in player.made.items():
            with session_factory(db_url)() as db:
                rows = db.scalars(select(Step).where(Step.session_id == sid, Step.actor == "human")
                                  .order_by(Step.trial_index, Step.step_index)).all()
            assert len(rows) == len(drags)  # one time step per drag: none lost, none doubled, none idle
            for drag, row in zip(drags, rows):
                d = row.details
                assert (row.trial_index, row.step_index, d["pressed_block"]) == (
                    drag["trial"], drag["step"], drag["block"]), drag
                assert d["input"] == "pointer" and d["page_ms"] is not None and d["started_by"] == "press"
                assert d["charged_ms"] == min(d["server_ms"], d["page_ms"], d["cap_ms"])
                if drag["pace"] != "early":  # held until the block was there: it landed where let go
                    if drag["legal"]:
                        assert d["drop"] == drag["area"] and row.action != "idle", drag
                    else:
                        assert row.action == "idle" and "went back" in drag["feedback"], drag
                elif row.action == "idle":
                    assert "went back" in drag["feedback"] and "cost" in drag["feedback"], drag
                restarts += d["restart"]
                paces += 1
                seen_paces.add(drag["mode"].split("-")[0] + "-" + drag["pace"])
    assert paces == n_drags
    assert restarts == sum(p.restarts_seen for p in players) >= n_drags // 50
    assert seen_paces >= {f"{d}-{p}" for d in ("mouse", "touch") for p in ("fast", "slow", "hold", "early")}
