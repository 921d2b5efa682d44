"""The tower task's replay frame: storage, prep and the table as they were before a step.

Each block is drawn in its colour, as wide as its size (small, medium, large), numbered by its
index; the table is a stack, bottom first; the trial's goal tower stands at the right, small. The
block the step moves is outlined in the mover's colour (the robot blue, the participant orange).
In a time step the participant's row comes first, then the robot's, from the state in between.
"""

from __future__ import annotations

from teamstudy.tasks.replay import ReplayFrame, svg_document, svg_text
from teamstudy.tasks.tower.rules import SIZE_UNITS, action_block

__all__ = ["tower_frame"]

UNIT, BLOCK_H, COLUMN = 22, 22, 150
MOVER_COLOR = {"robot": "#1c64c8", "human": "#d9480f"}
AREAS = (("storage", "Storage"), ("prep", "Prep"), ("table", "Table"))


def _block(x: float, y: float, index: int, color: str, size: str, moved: str | None, scale: float = 1.0) -> str:
    w = SIZE_UNITS.get(size, 1) * UNIT * scale + 14 * scale
    h = BLOCK_H * scale
    stroke = f'stroke="{moved}" stroke-width="4"' if moved else 'stroke="#343a40" stroke-width="1"'
    label = (f'<text x="{x + w / 2:g}" y="{y + h * 0.72:g}" font-size="{13 * scale:g}" text-anchor="middle" '
             f'fill="#fff" stroke="#000" stroke-width="0.6" paint-order="stroke">{index}</text>')
    return (f'<rect x="{x:g}" y="{y:g}" width="{w:g}" height="{h:g}" rx="3" fill="{svg_text(color)}" '
            f'{stroke}/>' + label)


def tower_frame(frame: ReplayFrame) -> str:
    """The tower board of ``frame.params`` in ``frame.state`` ({storage, prep, table}), as SVG."""
    blocks = frame.params["blocks"]
    n = len(blocks)
    state = frame.state
    moved = action_block(frame.action)
    mover = MOVER_COLOR.get(frame.actor, "#212529")
    height = 60 + (n + 1) * (BLOCK_H + 4)
    base = height - 16
    parts = [f'<rect width="{COLUMN * 4}" height="{height}" fill="#fff"/>']
    for k, (area, label) in enumerate(AREAS):
        x0 = k * COLUMN + 10
        parts.append(f'<text x="{x0}" y="22" font-size="15" font-weight="700" fill="#212529">{label}</text>')
        parts.append(f'<line x1="{x0}" y1="{base + 2}" x2="{x0 + COLUMN - 20}" y2="{base + 2}" stroke="#868e96" stroke-width="2"/>')
        ids = [int(b) for b in state.get(area, [])]
        if area == "storage" and "storage" not in state:
            placed = set(state.get("prep", [])) | set(state.get("table", []))
            ids = [b for b in range(n) if b not in placed]
        for j, b in enumerate(ids):
            y = base - (j + 1) * (BLOCK_H + 4)
            parts.append(_block(x0, y, b, blocks[b]["color"], blocks[b]["size"], mover if b == moved else None))
    order = next((t["order"] for t in frame.params.get("towers", []) if t["name"] == frame.goal), None)
    if order is not None:
        x0 = 3 * COLUMN + 20
        parts.append(f'<text x="{x0}" y="22" font-size="13" fill="#495057">Goal {svg_text(frame.goal)}</text>')
        for j, b in enumerate(order):
            goal_y = base - (j + 1) * (BLOCK_H * 0.7 + 3)
            parts.append(_block(x0, goal_y, int(b), blocks[b]["color"], blocks[b]["size"], None, scale=0.7))
    title = f"tower before step: table {list(state.get('table', []))}; {frame.actor} {frame.action}"
    return svg_document(COLUMN * 4, height, "".join(parts), title)
