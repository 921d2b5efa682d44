"""What a task's replay hook draws: one stored step, as the participant saw the board before it.

A task plug-in may set ``replay_frame`` (tasks/plugin.py): given a :class:`ReplayFrame` it returns
one small SVG document (no external assets, no script) of the board in ``state`` (a step's
``state_before``). The researcher's participant page and ``teamstudy replay`` show these frames
step by step; a task without the hook shows its steps as text only.

:func:`status_board` draws a task whose state is who-does-what rather than a board (the assembly
and kitting tasks): a table of labelled rows, as SVG. :func:`svg_text` escapes text for SVG.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from html import escape
from typing import Any

__all__ = ["ReplayFrame", "status_board", "svg_document", "svg_text"]

#: The font every frame uses (a system font: no asset to fetch).
FONT = "system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif"


@dataclass(frozen=True)
class ReplayFrame:
    """One step to draw.

    Attributes
    ----------
    state : the state before the step (``Step.state_before``), as stored.
    params : the task parameters of the trial's condition (``task.params`` with the condition's
        own ``task_params`` in place).
    goal : the trial's goal (a gridworld goal's name, a tower's name, an assembly's goal).
    actor : who made the step (``human``, ``robot``, ``co-leader``, ...).
    action : the step's action as stored.
    state_after : the state after the step (``Step.state_after``).
    """

    state: Mapping[str, Any]
    params: Mapping[str, Any]
    goal: str
    actor: str
    action: str
    state_after: Mapping[str, Any]


def svg_text(value: Any) -> str:
    """``value`` as text safe inside an SVG element or attribute (quotes escaped too)."""
    return escape(str(value), quote=True)


def svg_document(width: float, height: float, body: str, title: str) -> str:
    """A standalone SVG document of ``width`` x ``height`` user units, scaled to its container,
    titled ``title`` (read out by screen readers: role img)."""
    return (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width:g} {height:g}" '
            f'width="{width:g}" height="{height:g}" role="img" aria-label="{svg_text(title)}" '
            f'font-family="{FONT}"><title>{svg_text(title)}</title>{body}</svg>')


def status_board(rows: Sequence[tuple[str, str]], title: str, *, width: int = 420) -> str:
    """A board of ``(label, value)`` rows, e.g. ``("Robot", "fetch: Pink Squares")``, as SVG.

    Parameters
    ----------
    rows : the rows, top to bottom; a value of ``""`` is drawn as an en dash (nothing).
    title : the frame's title.
    width : the board's width in user units.

    Returns
    -------
    str
        One SVG document, 28 units per row plus a margin.
    """
    row_h, pad = 28, 8
    height = pad * 2 + row_h * max(len(rows), 1)
    parts = [f'<rect x="0" y="0" width="{width}" height="{height}" fill="#f8f9fa" stroke="#adb5bd"/>']
    for k, (label, value) in enumerate(rows):
        y = pad + k * row_h
        if k % 2:
            parts.append(f'<rect x="1" y="{y}" width="{width - 2}" height="{row_h}" fill="#e9ecef"/>')
        parts.append(f'<text x="{pad}" y="{y + 19}" font-size="14" font-weight="600" fill="#212529">'
                     f'{svg_text(label)}</text>')
        parts.append(f'<text x="{width * 0.38:g}" y="{y + 19}" font-size="14" fill="#212529">'
                     f'{svg_text(value or "–")}</text>')
    return svg_document(width, height, "".join(parts), title)
