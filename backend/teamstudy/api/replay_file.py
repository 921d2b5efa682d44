"""``teamstudy replay``'s output: a participant's replay as files, readable with no server.

``index.html`` is one self-contained page (its style inline, every board an inline SVG, no script,
no network: it opens from a disk, a zip or an e-mail) with the record's summary and every trial,
step after step, each with the robot's explanation; ``frames/`` holds one SVG per step that has a
board (``trial-<T>-step-<NNN>-<actor>.svg``), for slides and papers.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from teamstudy.api.templating import FRONTEND, templates
from teamstudy.services.participant_record import ParticipantRecord

__all__ = ["ReplayFiles", "write_replay"]

# The page's own style: the site's colours and the replay's layout, inlined.
STYLE_FILES = ("site.css", "replay.css")


@dataclass(frozen=True)
class ReplayFiles:
    """What was written: the page, and the SVG frames."""

    page: Path
    frames: list[Path]


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "_", name)


def write_replay(record: ParticipantRecord, out: Path) -> ReplayFiles:
    """Write ``record``'s replay into folder ``out`` (created if missing).

    Returns
    -------
    ReplayFiles

    Raises
    ------
    OSError
        If ``out`` cannot be created or written.
    """
    frames_dir = out / "frames"
    frames_dir.mkdir(parents=True, exist_ok=True)
    frames = []
    for trial in record.trials:
        for st in trial.steps:
            if st.svg is None:
                continue
            path = frames_dir / f"trial-{trial.trial_index}-step-{st.number:03d}-{_safe(st.actor)}.svg"
            path.write_text(st.svg, encoding="utf-8")
            frames.append(path)
    style = "\n".join((FRONTEND / "static" / "css" / name).read_text(encoding="utf-8") for name in STYLE_FILES)
    html = templates.env.get_template("replay_file.html").render(r=record, style=style)
    page = out / "index.html"
    page.write_text(html, encoding="utf-8")
    return ReplayFiles(page, frames)
