"""Write a study's data to CSV, with the configuration each session ran with beside it.

``steps.csv``: one row per move (robot rows carry the decision's explanation as JSON).
``trials.csv``: one row per trial with its measures. ``sessions.csv``: one row per session.
``configs/<hash>.json``: each configuration snapshot, named by the hash the rows cite.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.db.models import ConfigSnapshot, Step, StudySession, Trial

__all__ = ["ExportSummary", "STEP_COLUMNS", "TRIAL_COLUMNS", "export_all"]

STEP_COLUMNS = [
    "session_id", "participant_id", "study", "condition", "trial_index", "goal", "step_index",
    "actor", "state_before", "action", "state_after", "reward", "t_ms", "decision", "details",
    "config_hash", "simulated",
]
TRIAL_COLUMNS = [
    "session_id", "participant_id", "study", "condition", "trial_index", "practice", "goal",
    "status", "reward", "task_time_s", "path_length", "human_moves", "robot_moves",
    "human_counter_moves", "exhaustion_pct", "restarts", "started_at", "ended_at", "config_hash",
    "simulated",
]
SESSION_COLUMNS = [
    "session_id", "participant_id", "study", "condition_order", "status", "simulated", "seed",
    "created_at", "finished_at", "config_hash",
]


@dataclass(frozen=True)
class ExportSummary:
    sessions: int
    trials: int
    steps: int
    configs: int


def _json(value: Any) -> str:
    # Key order is kept: a decision lists its candidates in the fixed action order.
    return "" if value is None else json.dumps(value, separators=(",", ":"), ensure_ascii=False)


def _blank(value: Any) -> Any:
    return "" if value is None else value


def _iso(value: Any) -> str:
    return value.isoformat() if value is not None else ""


def export_all(db: Session, out: Path, *, study_id: str | None = None) -> ExportSummary:
    """Export every session (or one study's) to ``out``; creates the folder."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "configs").mkdir(exist_ok=True)
    query = select(StudySession).order_by(StudySession.created_at, StudySession.id)
    if study_id:
        query = query.where(StudySession.study_id == study_id)
    sessions = {s.id: s for s in db.scalars(query)}
    trials = {
        (t.session_id, t.trial_index): t
        for t in db.scalars(select(Trial).order_by(Trial.session_id, Trial.trial_index))
        if t.session_id in sessions
    }
    with open(out / "sessions.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(SESSION_COLUMNS)
        for s in sessions.values():
            writer.writerow([
                s.id, s.participant_id, s.study_id, _json(s.condition_order), s.status,
                int(s.simulated), s.seed, _iso(s.created_at), _iso(s.finished_at), s.config_hash,
            ])
    with open(out / "trials.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(TRIAL_COLUMNS)
        for (sid, _), t in trials.items():
            s = sessions[sid]
            writer.writerow([
                sid, s.participant_id, s.study_id, t.condition, t.trial_index, int(t.practice),
                t.goal, t.status, _blank(t.reward),
                "" if t.task_time_ms is None else t.task_time_ms / 1000.0,
                _blank(t.path_length), _blank(t.human_moves), _blank(t.robot_moves),
                _blank(t.counter_moves), _blank(t.exhaustion), _blank(t.restarts),
                _iso(t.started_at), _iso(t.ended_at), s.config_hash, int(s.simulated),
            ])
    n_steps = 0
    with open(out / "steps.csv", "w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(STEP_COLUMNS)
        steps = db.scalars(
            select(Step).order_by(Step.session_id, Step.trial_index, Step.step_index)
        )
        for st in steps:
            s = sessions.get(st.session_id)
            if s is None:
                continue
            t = trials[(st.session_id, st.trial_index)]
            writer.writerow([
                st.session_id, s.participant_id, s.study_id, t.condition, st.trial_index, t.goal,
                st.step_index, st.actor, _json(st.state_before), st.action, _json(st.state_after),
                st.reward, st.t_ms, _json(st.decision), _json(st.details), s.config_hash,
                int(s.simulated),
            ])
            n_steps += 1
    hashes = {s.config_hash for s in sessions.values()}
    for digest in sorted(hashes):
        snapshot = db.get(ConfigSnapshot, digest)
        assert snapshot is not None
        (out / "configs" / f"{digest}.json").write_text(
            json.dumps({"hash": digest, "config": snapshot.config}, indent=2, sort_keys=True),
            encoding="utf-8",
        )
    return ExportSummary(len(sessions), len(trials), n_steps, len(hashes))
