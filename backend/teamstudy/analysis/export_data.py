"""An export folder (``teamstudy export --out DIR``) read back for one study: its participants,
test trials and questionnaire answers, exclusion-aware, and its configuration snapshot.

The unit of analysis is the session (``session_id``): a participant who came back twice is two
sessions, and the second is flagged ``repeat_session`` by the export's exclusion rules.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from teamstudy.analysis.errors import ExportFolderError

__all__ = ["StudyData", "load_export"]

REQUIRED = ("participants.csv", "trials.csv", "survey.csv")


@dataclass(frozen=True)
class StudyData:
    """One study's data from an export folder.

    ``participants``, ``trials`` (test trials only: practice trials never count), ``survey`` and
    ``file(name)`` hold only the sessions analysed: without ``include_excluded``, the sessions
    the export flags ``excluded`` are dropped (the export keeps them, flagged, and says why);
    ``dropped`` counts them by reason.
    """

    folder: Path
    study_id: str
    config: dict[str, Any]
    participants: pd.DataFrame
    trials: pd.DataFrame
    survey: pd.DataFrame
    include_excluded: bool
    dropped: dict[str, int] = field(default_factory=dict)
    config_hashes: tuple[str, ...] = ()

    @property
    def design(self) -> str:
        """``between`` or ``within`` (the study's design)."""
        return str(self.config["design"])

    @property
    def task_type(self) -> str:
        """The task's registered id (e.g. ``gridworld-v1``)."""
        return str(self.config["task"]["type"])

    @property
    def conditions(self) -> list[str]:
        """The conditions in the study file's order."""
        return [str(c["name"]) for c in self.config["conditions"]]

    @property
    def title(self) -> str:
        """The study's title as a report about all its levels shows it: with the between_factor's
        neutral wording (schema.BetweenFactor), as written when the study has none."""
        title = str(self.config.get("title", ""))
        neutral = (self.config.get("between_factor") or {}).get("neutral") or {}
        if not neutral:
            return title
        try:  # a study text's {name}, {{ and }} mean what they mean to str.format (study/wording.py)
            return title.format_map(neutral)
        except (KeyError, ValueError, IndexError, AttributeError):
            return title

    @property
    def condition_labels(self) -> dict[str, str]:
        """Each condition's label (its name when it has none)."""
        return {str(c["name"]): str(c.get("label") or c["name"]) for c in self.config["conditions"]}

    @property
    def sessions(self) -> set[str]:
        """The sessions analysed."""
        return set(self.participants["session_id"])

    def file(self, name: str) -> pd.DataFrame:
        """A further export file (``steps.csv``, a task's ``activities.csv`` ...), its rows of the
        study's analysed sessions; empty when the export has no such file.
        """
        path = self.folder / name
        if not path.is_file():
            return pd.DataFrame()
        frame = _read(path)
        if "session_id" not in frame:
            return frame
        return frame[frame["session_id"].isin(self.sessions)].reset_index(drop=True)

    def restricted(self, sessions: set[str]) -> StudyData:
        """The same data for some of the sessions only (e.g. one level of a between factor)."""
        keep = lambda f: f[f["session_id"].isin(sessions)].reset_index(drop=True)  # noqa: E731
        return StudyData(self.folder, self.study_id, self.config, keep(self.participants),
                         keep(self.trials), keep(self.survey), self.include_excluded, self.dropped,
                         self.config_hashes)


def _read(path: Path) -> pd.DataFrame:
    # Ids and texts stay text (a pseudonym like 1e10 must not become a number).
    frame = pd.read_csv(path, dtype={"participant_id": str, "session_id": str, "config_hash": str,
                                     "condition": str, "item_id": str, "subscale": str, "text": str},
                        keep_default_na=True)
    return frame


def _snapshot(folder: Path, hashes: list[str]) -> dict[str, Any]:
    for h in hashes:
        path = folder / "configs" / f"{h}.json"
        if path.is_file():
            data = json.loads(path.read_text(encoding="utf-8"))
            return dict(data.get("config", data))
    raise ExportFolderError(f"{folder}: no configuration snapshot configs/<hash>.json for {', '.join(hashes)}")


def load_export(folder: Path, study_id: str | None = None, *, include_excluded: bool = False) -> StudyData:
    """Read one study of an export folder.

    Parameters
    ----------
    folder : the folder ``teamstudy export --out`` wrote
    study_id : the study to read; may be omitted when the folder holds one study only
    include_excluded : keep the excluded sessions (the sensitivity run)

    Returns
    -------
    StudyData, with the configuration of the snapshot most of its sessions ran with.

    Raises
    ------
    ExportFolderError : not an export folder, an unknown or ambiguous study, or no sessions.
    """
    folder = Path(folder)
    missing = [name for name in REQUIRED if not (folder / name).is_file()]
    if missing:
        raise ExportFolderError(f"{folder} is not a teamstudy export folder (no {', '.join(missing)})")
    participants = _read(folder / "participants.csv")
    studies = sorted(set(participants["study"].astype(str)))
    if study_id is None:
        if len(studies) != 1:
            raise ExportFolderError(f"{folder} holds {len(studies)} studies ({', '.join(studies) or 'none'}): "
                                    f"name one")
        study_id = studies[0]
    if study_id not in studies:
        raise ExportFolderError(f"{folder} has no sessions of study '{study_id}' "
                                f"(it has: {', '.join(studies) or 'none'})")
    participants = participants[participants["study"].astype(str) == study_id]
    dropped: dict[str, int] = {}
    if not include_excluded:
        excluded = participants[participants["excluded"].fillna(0).astype(int) == 1]
        for reasons in excluded["exclusion_reasons"].fillna("").astype(str):
            for reason in reasons.split(";") if reasons else ["unspecified"]:
                dropped[reason] = dropped.get(reason, 0) + 1
        participants = participants[participants["excluded"].fillna(0).astype(int) == 0]
    if participants.empty:
        raise ExportFolderError(f"{folder}: no session of '{study_id}' left to analyse"
                                + ("" if include_excluded else " (all are excluded; see --include-excluded)"))
    hashes = participants["config_hash"].value_counts().index.tolist()
    config = _snapshot(folder, [str(h) for h in hashes])
    sessions = set(participants["session_id"])
    trials = _read(folder / "trials.csv")
    trials = trials[trials["session_id"].isin(sessions) & (trials["practice"].fillna(0).astype(int) == 0)]
    survey = _read(folder / "survey.csv")
    survey = survey[survey["session_id"].isin(sessions)]
    return StudyData(folder, study_id, config, participants.reset_index(drop=True),
                     trials.reset_index(drop=True), survey.reset_index(drop=True), include_excluded,
                     dropped, tuple(str(h) for h in hashes))
