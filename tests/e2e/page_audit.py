"""The checks every participant page must pass, at every screen size, and the player that walks a
study from its link to its completion code (test_every_page.py).

A check resizes the page to each size in turn and, at each, asks three things:
- axe-core (the copy bundled by the pinned ``axe-playwright-python``), run on the WCAG 2.0 and 2.1
  A/AA rules, finds no violation;
- the page does not scroll sideways (``scrollWidth <= innerWidth``), and if it does, which
  elements stick out;
- no visible text is drawn smaller than SMALLEST_TEXT_PX (a page scaled down to fit a phone);
- and it saves a full-page screenshot ``<study>-<size>-<nn>-<page>.png`` for a person to look at.

axe is injected with ``page.evaluate`` (through the debugger, so the pages' Content-Security-Policy,
which refuses inline scripts and eval, does not stop it) once per document.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from axe_playwright_python.base import AXE_SCRIPT
from playwright.sync_api import Page

__all__ = ["SIZES", "PHONE", "AXE_TAGS", "Finding", "PageAudit", "ParticipantApi", "settle"]

#: name -> viewport: a laptop, a small laptop (or a browser window not maximised), a phone.
SIZES: dict[str, dict[str, int]] = {
    "1280x800": {"width": 1280, "height": 800},
    "1024x640": {"width": 1024, "height": 640},
    "390x844": {"width": 390, "height": 844},
}
PHONE = "390x844"
#: The WCAG 2 A/AA rules (axe's best-practice rules are advice, not conformance).
AXE_TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
AXE_OPTIONS = {"runOnly": {"type": "tag", "values": AXE_TAGS}, "resultTypes": ["violations"]}

# The elements wider than the viewport, deepest first: the ones to fix, not their containers.
OVERFLOWING = """() => {
  const width = window.innerWidth;
  const name = (el) => el.tagName.toLowerCase() + (el.id ? '#' + el.id : '')
    + [...el.classList].map((c) => '.' + c).join('');
  const path = (el) => { const parts = []; for (let e = el; e && e !== document.body; e = e.parentElement) parts.unshift(name(e)); return parts.join(' > '); };
  const out = [...document.body.querySelectorAll('*')].filter((el) => {
    const r = el.getBoundingClientRect();
    return r.width > 0 && r.right > width + 0.5 && getComputedStyle(el).position !== 'fixed';
  });
  const leaves = out.filter((el) => !out.some((o) => o !== el && el.contains(o)));
  return leaves.slice(0, 6).map((el) => `${path(el)} (right edge ${Math.round(el.getBoundingClientRect().right)} px)`);
}"""


#: The smallest text a participant must read, in CSS pixels as drawn (after any scaling): below
#: it a phone's reader zooms, and the task beneath moves away. (Ours: WCAG sets no minimum.)
SMALLEST_TEXT_PX = 11
# Visible text drawn smaller than that: its font size times the scale of its transforms.
SMALL_TEXT = """(smallest) => {
  const name = (el) => el.tagName.toLowerCase() + (el.id ? '#' + el.id : '')
    + [...el.classList].map((c) => '.' + c).join('');
  const found = new Map();
  const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
  for (let node = walker.nextNode(); node; node = walker.nextNode()) {
    const el = node.parentElement;
    if (!node.textContent.trim() || !el || !el.checkVisibility({ visibilityProperty: true, opacityProperty: false })) continue;
    const rect = el.getBoundingClientRect();
    if (rect.width === 0 || rect.height === 0 || el.offsetHeight === 0) continue;
    const scale = rect.height / el.offsetHeight;
    const px = parseFloat(getComputedStyle(el).fontSize) * scale;
    if (px < smallest - 0.05 && !found.has(name(el))) found.set(name(el), `${name(el)} (${px.toFixed(1)} px: "${node.textContent.trim().slice(0, 20)}")`);
  }
  return [...found.values()].slice(0, 6);
}"""


def settle(page: Page) -> None:
    """Two animation frames: layout and the pages' resize handlers have run for the new size."""
    page.evaluate("() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))")


@dataclass(frozen=True)
class Finding:
    """One problem on one page at one size: an axe rule (``axe:<rule id>``), ``overflow`` or
    ``small-text``."""

    study: str
    page: str
    size: str
    problem: str
    where: tuple[str, ...]
    detail: str = ""

    @property
    def key(self) -> tuple[str, str, str]:
        return (self.study, self.page, self.size)

    def __str__(self) -> str:
        return f"{self.study} / {self.page} / {self.size}: {self.problem} {self.detail} at {'; '.join(self.where)}"


@dataclass
class PageAudit:
    """Runs the checks and keeps what they found, and the screenshots' paths in walk order."""

    shots: Path
    findings: list[Finding] = field(default_factory=list)
    screenshots: list[Path] = field(default_factory=list)
    pages: list[tuple[str, str]] = field(default_factory=list)  # (study, page) in walk order

    def check(self, page: Page, study: str, name: str) -> None:
        """Check ``page`` at every size; it is left at the size it had (checked last)."""
        again = (study, name) in self.pages
        self.pages.append((study, name))
        number = sum(1 for s, _ in self.pages if s == study)
        current = next((k for k, v in SIZES.items() if v == page.viewport_size), PHONE)
        # A page met again (the questionnaire after each condition) is checked at the phone's
        # size only, where a longer text would break first: the suite stays fast.
        sizes = [PHONE] if again else [*(s for s in SIZES if s != current), current]
        if again and current != PHONE:
            sizes.append(current)
        for size in sizes:
            if page.viewport_size != SIZES[size]:
                page.set_viewport_size(SIZES[size])
            settle(page)
            self._overflow(page, study, name, size)
            self._small_text(page, study, name, size)
            self._axe(page, study, name, size)
            path = self.shots / f"{study}-{size}-{number:02d}-{name}.png"
            page.screenshot(path=str(path), full_page=True)
            self.screenshots.append(path)

    def _overflow(self, page: Page, study: str, name: str, size: str) -> None:
        scroll, inner = page.evaluate("[document.documentElement.scrollWidth, window.innerWidth]")
        if scroll > inner:
            self.findings.append(Finding(study, name, size, "overflow", tuple(page.evaluate(OVERFLOWING)),
                                         f"(scrollWidth {scroll} > innerWidth {inner})"))

    def _small_text(self, page: Page, study: str, name: str, size: str) -> None:
        small = page.evaluate(SMALL_TEXT, SMALLEST_TEXT_PX)
        if small:
            self.findings.append(Finding(study, name, size, "small-text", tuple(small),
                                         f"(drawn below {SMALLEST_TEXT_PX} px)"))

    def _axe(self, page: Page, study: str, name: str, size: str) -> None:
        if not page.evaluate("typeof window.axe === 'object'"):
            page.evaluate(AXE_SCRIPT)
        result = page.evaluate("(options) => axe.run(document, options)", AXE_OPTIONS)
        for v in result["violations"]:
            where = tuple(" ".join(map(str, node["target"])) for node in v["nodes"])
            self.findings.append(Finding(study, name, size, f"axe:{v['id']}", where, f"({v['help']})"))


class ParticipantApi:
    """The participant API called from a page of the site, as the task pages call it (fetch,
    same origin, no simulation key). Its own tab, so that the participant's tab keeps no timer
    running against these calls."""

    def __init__(self, page: Page, base: str) -> None:
        self.page = page
        page.goto(f"{base}/healthz")

    def call(self, method: str, path: str, body: dict[str, Any] | None = None) -> dict[str, Any]:
        status, data = self.page.evaluate(
            """async ([method, url, body]) => {
                 const r = await fetch(url, { method, credentials: 'same-origin',
                   headers: body ? { 'Content-Type': 'application/json' } : {},
                   body: body ? JSON.stringify(body) : undefined });
                 return [r.status, await r.json().catch(() => null)];
               }""",
            [method, path, body],
        )
        assert status == 200, f"{method} {path} {body}: {status} {data}"
        return data

    def view(self, sid: str) -> dict[str, Any]:
        return self.call("GET", f"/api/sessions/{sid}")
