"""What the participant's screen shows: pixels of a real screenshot, boxes in the viewport, and the
WCAG contrast of two colours (for the browser tests of the task pages)."""

from __future__ import annotations

import base64
import re

from playwright.sync_api import Page

# Decodes the screenshot in the page itself (no imaging library needed): a PNG -> RGB at points.
_PIXELS = """async ([b64, points]) => {
  const blob = await (await fetch('data:image/png;base64,' + b64)).blob();
  const bmp = await createImageBitmap(blob);
  const canvas = new OffscreenCanvas(bmp.width, bmp.height);
  const ctx = canvas.getContext('2d');
  ctx.drawImage(bmp, 0, 0);
  return points.map(([x, y]) => Array.from(ctx.getImageData(Math.floor(x), Math.floor(y), 1, 1).data.slice(0, 3)));
}"""


def pixels(page: Page, points: list[tuple[float, float]]) -> list[tuple[int, int, int]]:
    """The RGB colours a screenshot of the viewport has at ``points`` (viewport CSS pixels)."""
    shot = base64.b64encode(page.screenshot()).decode()
    return [tuple(c) for c in page.evaluate(_PIXELS, [shot, [list(p) for p in points]])]


def hex_rgb(color: str) -> tuple[int, int, int]:
    color = color.lstrip("#")
    return int(color[0:2], 16), int(color[2:4], 16), int(color[4:6], 16)


def css_rgb(color: str) -> tuple[float, float, float, float]:
    """``rgb(1, 2, 3)`` or ``rgba(1, 2, 3, 0.5)`` as (r, g, b, alpha)."""
    parts = [float(p) for p in re.findall(r"[\d.]+", color)]
    return (parts[0], parts[1], parts[2], parts[3] if len(parts) > 3 else 1.0)


def luminance(rgb: tuple[float, ...]) -> float:
    """WCAG 2 relative luminance of an sRGB colour."""
    def channel(c: float) -> float:
        c = c / 255
        return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4
    r, g, b = (channel(c) for c in rgb[:3])
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    """The WCAG contrast ratio of two colours, from 1 to 21."""
    la, lb = sorted((luminance(a), luminance(b)), reverse=True)
    return (la + 0.05) / (lb + 0.05)


def inside_viewport(page: Page, selector: str) -> bool:
    """Whether the element's whole box is on screen without scrolling."""
    box = page.locator(selector).bounding_box()
    size = page.viewport_size
    return (box is not None and box["x"] >= 0 and box["y"] >= 0
            and box["x"] + box["width"] <= size["width"] and box["y"] + box["height"] <= size["height"])


def overlaps(a: dict, b: dict) -> bool:
    """Whether two bounding boxes (Playwright's dicts) share any area."""
    return not (a["x"] + a["width"] <= b["x"] or b["x"] + b["width"] <= a["x"]
                or a["y"] + a["height"] <= b["y"] or b["y"] + b["height"] <= a["y"])


def scrolls_sideways(page: Page) -> bool:
    return bool(page.evaluate("document.documentElement.scrollWidth > document.documentElement.clientWidth"))
