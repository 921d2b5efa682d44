"""The researcher dashboard in Chromium: pause and reopen a study (and what a new arrival then
sees), the simulated toggle (and the download links that follow it), the figures refreshing in
place without a reload, and a layout that fits a laptop (1366x768) and a phone (390x844)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from playwright.sync_api import Page, expect

from tests.conftest import AppServer
from tests.utils import SIM, SIM_KEY

TOKEN = "dash-token"
NAV1 = "tasc-nav1"
#: Where the screenshots go (looked at by hand; kept out of the repository).
SHOTS = Path(os.environ.get("DASHBOARD_SHOTS", "/tmp/teamstudy-dashboard-shots"))


@pytest.fixture(scope="module")
def dash_server(app_server: AppServer) -> Iterator[str]:
    with app_server("dash", RESEARCHER_TOKEN=TOKEN, ALLOW_CONDITION_OVERRIDE="true",
                    SIMULATION_KEY=SIM_KEY) as (base, _):
        yield base


def _log_in(page: Page, base: str) -> None:
    page.goto(f"{base}/researcher/")
    page.fill("#token", TOKEN)
    page.click("button[type=submit]")
    expect(page.get_by_role("heading", name="Studies")).to_be_visible()


def _refresh_now(page: Page) -> int:
    """Ask the dashboard's script to refresh now (it does on becoming visible); returns the count
    of refreshes before, to wait for the next one."""
    before = int(page.locator("#progress").get_attribute("data-refreshed") or 0)
    page.evaluate("() => document.dispatchEvent(new Event('visibilitychange'))")
    return before


def test_pause_and_reopen_in_the_browser(page: Page, dash_server: str) -> None:
    page.set_viewport_size({"width": 1366, "height": 768})
    _log_in(page, dash_server)
    state = page.locator(f"#state-{NAV1}")
    expect(state).to_have_text("Open: taking participants")
    page.click(f"#pause-{NAV1}")
    expect(state).to_contain_text("Paused")
    expect(page.locator(f"#reopen-{NAV1}")).to_be_visible()
    arrival = page.context.new_page()
    arrival.goto(f"{dash_server}/s/{NAV1}")
    expect(arrival.get_by_role("heading", name="This study is paused")).to_be_visible()
    expect(arrival.get_by_role("link", name="Try again")).to_be_visible()
    arrival.close()
    page.click(f"#reopen-{NAV1}")
    expect(state).to_have_text("Open: taking participants")
    expect(page.locator(f"#pause-{NAV1}")).to_be_visible()


def test_the_simulated_toggle_and_the_refresh_in_place(page: Page, dash_server: str) -> None:
    page.set_viewport_size({"width": 1366, "height": 768})
    _log_in(page, dash_server)
    toggle = page.locator("#simulated-toggle")
    expect(toggle).to_have_attribute("aria-checked", "false")
    export = page.locator("#export-all")
    expect(export).to_have_attribute("href", "/researcher/export.zip")
    with httpx.Client(base_url=dash_server) as api:
        assert api.post(f"/api/studies/{NAV1}/sessions", json={"simulated": True, "condition": "value"},
                        headers=SIM).status_code == 201
    # A new simulated session shows only with the toggle on.
    before = _refresh_now(page)
    expect(page.locator("#progress")).to_have_attribute("data-refreshed", str(before + 1))
    expect(page.locator(f"#study-{NAV1}")).not_to_contain_text("simulated)")
    toggle.click()
    expect(toggle).to_have_attribute("aria-checked", "true")
    expect(export).to_have_attribute("href", "/researcher/export.zip?simulated=1")
    expect(page.locator(f"#study-{NAV1}")).to_contain_text("(1 simulated)")
    # The figures refresh without a reload: a marker set on this window survives the refresh.
    page.evaluate("() => { window.notReloaded = true; }")
    equal = page.locator(f"#study-{NAV1} tr", has_text="equal").locator("td.active")
    start = int(equal.inner_text())
    with httpx.Client(base_url=dash_server) as api:
        assert api.post(f"/api/studies/{NAV1}/sessions", json={"condition": "equal"}).status_code == 201
    before = _refresh_now(page)
    expect(page.locator("#progress")).to_have_attribute("data-refreshed", str(before + 1))
    expect(equal).to_have_text(str(start + 1))
    assert page.evaluate("() => window.notReloaded === true")
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "dashboard-1366x768.png"), full_page=True)
    page.screenshot(path=str(SHOTS / "dashboard-1366x768-top.png"))


def test_the_dashboard_fits_a_phone(page: Page, dash_server: str) -> None:
    page.set_viewport_size({"width": 390, "height": 844})
    _log_in(page, dash_server)
    expect(page.locator(f"#pause-{NAV1}")).to_be_visible()
    # Nothing but the tables' own boxes scrolls sideways.
    assert page.evaluate("() => document.documentElement.scrollWidth") <= 390
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(SHOTS / "dashboard-390x844.png"), full_page=True)
    page.locator(f"#study-{NAV1}").scroll_into_view_if_needed()
    page.screenshot(path=str(SHOTS / "dashboard-390x844-nav1.png"))
    page.goto(f"{dash_server}/researcher/progress")  # the fragment opened by hand is still HTML
    expect(page.locator(f"#study-{NAV1}")).to_be_visible()


@pytest.fixture(scope="module")
def full_server(app_server: AppServer, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, str]]:
    """Nav 1 with a target of one included participant per cell, on a server of its own."""
    from teamstudy.core.settings import REPO_ROOT

    folder = tmp_path_factory.mktemp("full-studies")
    text = (REPO_ROOT / "studies" / f"{NAV1}.yaml").read_text()
    assert "per_cell: 51" in text
    (folder / f"{NAV1}.yaml").write_text(text.replace("per_cell: 51", "per_cell: 1"))
    with app_server("full", RESEARCHER_TOKEN=TOKEN, STUDIES_DIR=str(folder), SIMULATION_KEY=SIM_KEY) as served:
        yield served


def test_the_full_and_paused_pages_pass_the_page_audit(page: Page, full_server: tuple[str, str],
                                                       tmp_path: Path) -> None:
    """What a new arrival sees of a full study (its link, an MTurk preview) and of a paused one,
    and the dashboard itself: no WCAG A/AA violation, no sideways scroll, no tiny text, at every
    size of the audit."""
    from teamstudy.db.engine import session_factory
    from teamstudy.db.models import StudySession
    from tests.e2e.page_audit import PageAudit, settle

    base, db_url = full_server
    with httpx.Client(base_url=base) as api:
        ids = [api.post(f"/api/studies/{NAV1}/sessions", json={}).json()["session_id"] for _ in range(3)]
    with session_factory(db_url)() as db:
        for sid in ids:
            row = db.get(StudySession, sid)
            assert row is not None
            row.status, row.included, row.exclusion_reasons = "completed", True, []
        db.commit()
    audit = PageAudit(SHOTS)
    SHOTS.mkdir(parents=True, exist_ok=True)
    page.set_viewport_size({"width": 390, "height": 844})
    response = page.goto(f"{base}/s/{NAV1}")
    assert response is not None and response.status == 410
    expect(page.get_by_role("heading", name="This study is full")).to_be_visible()
    expect(page.get_by_role("link", name="The studies on this server")).to_be_visible()
    settle(page)
    audit.check(page, "closing", "full")
    page.goto(f"{base}/s/{NAV1}?assignmentId=ASSIGNMENT_ID_NOT_AVAILABLE&hitId=H1")
    expect(page.locator("#study-full")).to_contain_text("Please do not accept this HIT")
    audit.check(page, "closing", "preview-full")
    _log_in(page, base)
    expect(page.locator(f"#state-{NAV1}")).to_contain_text("Full: every cell has its target")
    audit.check(page, "closing", "dashboard")
    page.click(f"#pause-{NAV1}")
    expect(page.locator(f"#state-{NAV1}")).to_contain_text("Paused")
    page.context.clear_cookies()
    response = page.goto(f"{base}/s/{NAV1}")
    assert response is not None and response.status == 503
    expect(page.get_by_role("heading", name="This study is paused")).to_be_visible()
    audit.check(page, "closing", "paused")
    assert audit.findings == []
