"""What a participant does in the browser, shared by the browser tests: wait for a page state,
get through consent (by mouse or by keyboard), open the tower task, move the focus with Tab."""

from __future__ import annotations

import re
import time

from playwright.sync_api import Error as PlaywrightError
from playwright.sync_api import Page, expect

# The phases a task page rests in (page.js: setPhase), waiting for the participant or done.
SETTLED = ("['your-turn', 'predict', 'ready', 'completed', 'page', 'notice']"
           ".includes(document.body.dataset.phase)")


def until(page: Page, expression: str, timeout: float = 60.0) -> None:
    """Wait until ``expression`` is true in the page (a state, polled). Playwright's
    wait_for_function polls with eval(), which the pages' Content-Security-Policy refuses;
    page.evaluate goes through the debugger, so this works with the policy enforced too."""
    deadline = time.monotonic() + timeout
    while not holds(page, expression):
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {expression}")
        time.sleep(0.05)


def holds(page: Page, expression: str) -> bool:
    """Whether ``expression`` is true in the page now (false while a navigation replaces it)."""
    return bool(_evaluate_across_navigation(page, expression))


def _evaluate_across_navigation(page: Page, expression: str) -> object:
    """The expression's value, or None while a navigation replaces the page (a form posted with the
    keyboard: the old document may go away while it is read, and the new one may have no body
    yet: an expression on ``document.body`` is then false, not an error)."""
    try:
        return page.evaluate(f"document.body !== null && ({expression})")
    except PlaywrightError as err:
        if "Execution context was destroyed" in str(err) or "navigat" in str(err):
            return None
        raise


def through_consent(page: Page, *, keyboard: bool = False) -> None:
    """Start, agree, read the instructions: the task page follows. With ``keyboard``, as a
    keyboard user does it: Tab to each button, then Enter."""
    press(page, "#start", keyboard=keyboard)
    page.wait_for_url("**/play/*")
    expect(page.get_by_role("heading", name="Consent to take part")).to_be_visible()
    for button in ("#agree", "#continue"):
        press(page, button, keyboard=keyboard)


def press(page: Page, selector: str, *, keyboard: bool = False) -> None:
    """Press a button: a click, or (``keyboard``) Tab until it has the focus and Enter."""
    if not keyboard:
        page.click(selector)
        return
    expect(page.locator(selector)).to_be_visible()
    tab_to(page, selector)
    page.keyboard.press("Enter")


def open_tower(page: Page, base: str, condition: str | None = None) -> str:
    """From the tower study's link (in ``condition`` when given) through consent to the first
    practice tower, started and waiting for the participant's move; returns the session id."""
    page.goto(f"{base}/s/tasc-tower" + (f"?condition={condition}" if condition else ""))
    through_consent(page)
    sid = page.url.rsplit("/", 1)[1]
    expect(page.locator("#overlay-button")).to_have_text(re.compile(r"Start practice tower 1 of \d"))
    page.click("#overlay-button")
    until(page, "document.body.dataset.phase === 'your-turn'")
    return sid


def tab_to(page: Page, selector: str, presses: int = 40) -> None:
    """Press Tab until ``selector`` has the focus (a keyboard user's way to a control)."""
    page.wait_for_selector(selector)  # the page that holds it has loaded
    for _ in range(presses):
        if page.evaluate(f"document.activeElement && document.activeElement.matches({selector!r})"):
            return
        page.keyboard.press("Tab")
    raise AssertionError(f"Tab never reached {selector}")
