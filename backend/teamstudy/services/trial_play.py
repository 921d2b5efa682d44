"""A trial between the database and its task's play adapter: load it as a TrialPlay, hand it to
the adapter, write back what the adapter changed and the rows it added (tasks/play.py).

The adapter is named by the runtime's plug-in; nothing here knows which task it is.
"""

from __future__ import annotations

from typing import Annotated, Any, Union

from pydantic import Discriminator, Tag
from sqlalchemy import insert, select
from sqlalchemy.orm import Session

from teamstudy.core.clock import now_ms, utcnow
from teamstudy.db.models import Prediction, Step, StudySession, Trial
from teamstudy.tasks.play import PlayedStep, TrialPlay
from teamstudy.tasks.registry import event_models

__all__ = ["EventBody", "MEASURE_COLUMNS", "measures_of", "play_of", "set_measures", "store_play"]

#: A participant event of any registered task, told apart by its ``type`` (one route takes them all).
EVENT_TYPES = tuple(m.event_type() for m in event_models())


def _event_type(body: Any) -> str | None:
    kind = body.get("type") if isinstance(body, dict) else getattr(body, "type", None)
    return kind if isinstance(kind, str) and kind in EVENT_TYPES else None


EventBody = Annotated[  # type: ignore[valid-type]
    Union[tuple(Annotated[m, Tag(m.event_type())] for m in event_models())],
    Discriminator(_event_type, custom_error_type="event_type",
                  custom_error_message=f"type must say which event this is: one of {', '.join(EVENT_TYPES)}"),
]

#: The measures with a column of their own; a task's other measures go to ``Trial.measures``.
MEASURE_COLUMNS = ("status", "reward", "path_length", "human_moves", "robot_moves", "counter_moves",
                   "exhaustion", "restarts")


def play_of(db: Session, session: StudySession, trial: Trial) -> TrialPlay:
    """The trial as its adapter sees it (the history is read on demand, with what was added so far)."""

    def history() -> list[PlayedStep]:
        rows = db.execute(
            select(Step.step_index, Step.actor, Step.action)
            .where(Step.session_id == trial.session_id, Step.trial_index == trial.trial_index)
            .order_by(Step.step_index, Step.id)
        ).all()
        return [PlayedStep(int(i), a, b) for i, a, b in rows]

    def earlier() -> list[dict[str, Any]]:
        rows = db.scalars(
            select(Trial).where(Trial.session_id == trial.session_id, Trial.trial_index < trial.trial_index)
            .order_by(Trial.trial_index)
        ).all()
        return [{"trial_index": t.trial_index, "goal": t.goal, "condition": t.condition, "practice": t.practice,
                 "status": t.status, "state": t.task_state, "measures": measures_of(t)} for t in rows]

    return TrialPlay(
        goal=trial.goal, condition=trial.condition, practice=trial.practice, simulated=session.simulated,
        state=trial.task_state, next_step=trial.next_step, belief=trial.belief,
        started_ms=trial.started_ms or 0, now_ms=now_ms, history=history, earlier=earlier,
    )


_INSERT_STEPS = insert(Step.__table__)
_INSERT_PREDICTIONS = insert(Prediction.__table__)


def store_play(db: Session, trial: Trial, play: TrialPlay) -> None:
    """Write back the trial's state and insert the rows the adapter appended (then clears them).

    The rows go in at once, as one INSERT per table (SQLAlchemy Core: no objects to track, no ids
    to fetch back); a row the database already holds raises IntegrityError here. The trial's own
    changes are flushed with the transaction, as one UPDATE.
    """
    trial.task_state = play.state
    trial.next_step = play.next_step
    trial.belief = play.belief
    t_ms = now_ms() - (trial.started_ms or 0)
    if play.steps:
        created = utcnow()
        db.execute(_INSERT_STEPS, [
            {"session_id": trial.session_id, "trial_index": trial.trial_index, "step_index": s.step_index,
             "actor": s.actor, "state_before": s.before, "action": s.action, "state_after": s.after,
             "reward": s.reward, "t_ms": t_ms if s.t_ms is None else s.t_ms, "decision": s.decision,
             "details": s.details, "created_at": created} for s in play.steps])
    if play.predictions:
        db.execute(_INSERT_PREDICTIONS, [
            {"session_id": trial.session_id, "trial_index": trial.trial_index, "step_index": p.step_index,
             "robot_move": p.robot_move, "goal": p.goal, "confidence": p.confidence, "correct": p.correct,
             "t_ms": t_ms} for p in play.predictions])
    play.steps.clear()
    play.predictions.clear()


def set_measures(trial: Trial, measures: dict[str, Any]) -> None:
    """A finished trial's measures: the shared ones in their columns, the task's own in ``measures``."""
    own = {k: v for k, v in measures.items() if k not in MEASURE_COLUMNS}
    for key in MEASURE_COLUMNS:
        if key in measures:
            setattr(trial, key, measures[key])
    trial.measures = own or None


def measures_of(trial: Trial) -> dict[str, Any]:
    """Every measure of a trial, as its plug-in's ``trial_values`` reads them."""
    return {**{k: getattr(trial, k) for k in MEASURE_COLUMNS}, **(trial.measures or {})}
