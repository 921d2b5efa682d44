"""One request's work on a copy of a trial's state, for a play adapter on a server-owned timeline
(the assembly and the kitting tasks): the rows it adds and the state it changes reach the
``TrialPlay`` only when the request ends well (``commit``)."""

from __future__ import annotations

from typing import Any

from teamstudy.tasks.play import StepRecord, TrialPlay

__all__ = ["StepRun"]


class StepRun:
    """A request's copy of the trial's state (``data``) and the step rows it adds; a task's
    subclass says what a row's ``before``/``after`` summary holds (``summary``)."""

    def __init__(self, play: TrialPlay, data: dict[str, Any]) -> None:
        self.play = play
        self.data = data
        self.rows: list[StepRecord] = []
        self.next_step = play.next_step

    def summary(self) -> dict[str, Any]:
        """The state as a step row's ``state_before`` / ``state_after`` records it."""
        raise NotImplementedError

    def record(self, actor: str, action: str, t: int, change: Any, *, details: dict[str, Any] | None = None,
               decision: dict[str, Any] | None = None) -> None:
        """Apply ``change()`` and add its step row (the summaries before and after), at ``t`` ms."""
        before = self.summary()
        change()
        self.rows.append(StepRecord(self.next_step, actor, before, action, self.summary(), 0.0,
                                    decision=decision, details=details, t_ms=t))
        self.next_step += 1

    def commit(self) -> None:
        """Hand the state and the rows to the trial."""
        self.play.state = self.data
        self.play.steps.extend(self.rows)
        self.play.next_step = self.next_step
