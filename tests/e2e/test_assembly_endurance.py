"""The browser session of test_assembly_browser.py on the slowest machine there can be: every event
the page sends (a begin, a piece, an end, a command) reaches the server only after the test's next
read of the session (the page's request is held by a Playwright route and let go when the test's
read has been answered). So every read the test makes while the page's event is on its way is a
read of the state before that event, deterministically: the race that made the test fail under
load, where it happened now and then.

The failure it reproduces (test_a_session_in_the_page, about 1 run in 11 with both cores busy; every
run here): the test read the server's view right after pressing Build, before the page's ``begin``
had landed; the view had no activity under way, the page then showed the build, and the test, taking
the build for a fetch, placed no pieces and waited for a step that never came (60 s). Or it read a
fetch under way that the page had just ended, took itself for busy and waited for the robot, which
in Explicit waits for a command. The test now decides only from a view the page shows
(test_assembly_browser.agreed_view); this file proves that it does, whatever the page's requests
take. Nothing waits on a duration: the held requests go on the test's reads, every wait is on a
state.

One session by default (Implicit, by keyboard: the run that failed); ``TEAMSTUDY_ENDURANCE=N`` plays
N, alternating with Explicit by mouse.
"""

from __future__ import annotations

import os
from pathlib import Path

import httpx
import pytest
from playwright.sync_api import Page, Response, Route

from tests.e2e.participant import through_consent
from tests.e2e.test_assembly_browser import fast_server, play_in_page  # noqa: F401  (a fixture)
from tests.utils import steps_of

SESSIONS = int(os.environ.get("TEAMSTUDY_ENDURANCE", "1"))
RUNS = [("implicit", True), ("explicit", False)]


class HeldEvents:
    """The page's event requests, held until the test's next read of the server has been answered
    (installed as the route of the events endpoint and as ``httpx.get``), and the status of each
    one's answer."""

    def __init__(self, page: Page) -> None:
        self.held: list[Route] = []
        self.statuses: list[int] = []
        self._get = httpx.get
        page.route("**/api/sessions/*/events", self.hold)
        page.on("response", self.answered)

    def hold(self, route: Route) -> None:
        self.held.append(route)

    def answered(self, response: Response) -> None:
        if response.request.method == "POST" and response.url.endswith("/events"):
            self.statuses.append(response.status)

    def get(self, *args, **kwargs) -> httpx.Response:  # type: ignore[no-untyped-def]
        response = self._get(*args, **kwargs)
        held, self.held = self.held, []
        for route in held:
            route.continue_()
        return response


@pytest.mark.parametrize("run", range(SESSIONS),
                         ids=lambda i: f"{RUNS[i % 2][0]}-{'keyboard' if RUNS[i % 2][1] else 'mouse'}-{i}")
def test_a_session_whose_events_land_after_each_read(run: int, page: Page, fast_server: tuple[str, str],  # noqa: F811
                                                     tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    condition, keyboard = RUNS[run % 2]
    base, db_url = fast_server
    page.set_viewport_size({"width": 1280, "height": 800})
    page.goto(f"{base}/s/chaski-teaming?condition={condition}")
    through_consent(page, keyboard=keyboard)
    sid = page.url.rsplit("/", 1)[1]
    events = HeldEvents(page)
    monkeypatch.setattr(httpx, "get", events.get)
    final = play_in_page(page, base, sid, keyboard, None)
    assert page.locator("#completion-code").text_content() == final["completion_code"]
    # Every event the page sent was held, and each one accepted is stored once: the three trials'
    # builds (the practice S2, then S1, S2 and S3: 2 + 8 + 8 parts), each with all its pieces in order.
    rows = steps_of(db_url, sid, actor="human")
    sent = [r for r in rows if r.action.split(":")[0] in ("begin", "end", "place", "command")]
    assert sum(200 <= s < 300 for s in events.statuses) == len(sent)
    builds = [r for r in rows if r.action.startswith("end:build:")]
    assert len(builds) == 18
    for end in builds:
        activity = end.action.removeprefix("end:")
        placed = [r.details for r in rows if r.trial_index == end.trial_index and r.action == f"place:{activity}"]
        assert [d["placed"] for d in placed] == list(range(1, placed[0]["pieces"] + 1)), activity
