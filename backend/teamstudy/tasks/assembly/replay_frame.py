"""The assembly task's replay frame: who was doing what before a step, and what was done.

The state is who-does-what (``{human, robot, done}``), not a board: the frame is a status table
(tasks/replay.py, status_board), with the bags and structures named as the page names them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from teamstudy.tasks.replay import ReplayFrame, status_board

__all__ = ["assembly_frame", "activity_words"]


def activity_words(activity: str | None, params: Mapping[str, Any]) -> str:
    """``fetch:pink_squares`` as ``fetch Pink Squares``, ``build:S2:base`` as ``build Structure 2
    base``; an activity the parameters do not name is shown as stored; None as ``""``."""
    if not activity:
        return ""
    bags = {b["name"]: b["label"] for b in params.get("bags", [])}
    structures = {s["name"]: s.get("label", s["name"]) for s in params.get("structures", [])}
    kind, _, rest = activity.partition(":")
    if kind == "fetch" and rest in bags:
        return f"fetch {bags[rest]}"
    if kind == "build":
        structure, _, part = rest.partition(":")
        if structure in structures:
            return f"build {structures[structure]} {part}".strip()
    return activity


def assembly_frame(frame: ReplayFrame) -> str:
    """What the participant and the robot were doing before the step, and the parts done."""
    s, p = frame.state, frame.params
    done = [activity_words(a, p) for a in s.get("done", [])]
    rows = [("Participant", activity_words(s.get("human"), p)), ("Robot", activity_words(s.get("robot"), p)),
            ("Done", f"{len(done)}: {', '.join(done)}" if done else "0"),
            (f"Step ({frame.actor})", activity_words(frame.action.partition(":")[2], p) or frame.action)]
    return status_board(rows, f"before step: {frame.actor} {frame.action}", width=560)
