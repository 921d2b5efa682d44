"""Appending moves to a trial's step log."""

from __future__ import annotations

from typing import Any

from sqlalchemy.orm import Session

from teamstudy.db.models import Step, Trial
from teamstudy.core.clock import now_ms

__all__ = ["record_step"]


def record_step(
    db: Session,
    trial: Trial,
    *,
    actor: str,
    before: dict[str, Any],
    action: str,
    after: dict[str, Any],
    reward: float,
    decision: dict[str, Any] | None = None,
    details: dict[str, Any] | None = None,
    step_index: int | None = None,
) -> None:
    """Add one row; ``step_index`` defaults to the trial's next step (turn-based tasks advance it
    per row, simultaneous ones once per time step, by the caller)."""
    db.add(
        Step(
            session_id=trial.session_id,
            trial_index=trial.trial_index,
            step_index=trial.next_step if step_index is None else step_index,
            actor=actor,
            state_before=before,
            action=action,
            state_after=after,
            reward=reward,
            t_ms=now_ms() - (trial.started_ms or 0),
            decision=decision,
            details=details,
        )
    )
