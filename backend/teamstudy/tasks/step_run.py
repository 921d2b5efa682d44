"""One request's work on a copy of a trial's state, for a play adapter on a server-owned timeline
(the assembly and the kitting tasks): the rows it adds and the state it changes reach the
``TrialPlay`` only when the request ends well (``commit``). ``TimedPlay`` is what those adapters
share around it: the clock, ``advance``, and the head and tail of ``apply``."""

from __future__ import annotations

import copy
from typing import Any, ClassVar

from teamstudy.tasks.play import EventConflict, StepRecord, TaskEvent, TrialPlay

__all__ = ["StepRun", "TimedPlay"]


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


class TimedPlay:
    """The shared part of a play adapter whose teammate acts on the server's clock.

    A subclass sets ``step_counter`` (the key of its state that counts the participant's events,
    which an event's ``step_index`` must match) and ``event_types``, and gives ``_new_run`` (its
    ``StepRun``), ``_run_until`` (apply every teammate event due by a time) and ``_event_json``.
    Its ``apply`` is ``run, t = self._open(play, event)``, its own handling, then
    ``return self._close(run, t)``.
    """

    step_counter: ClassVar[str]
    event_types: ClassVar[tuple[type, ...]]

    def _new_run(self, play: TrialPlay, data: dict[str, Any]) -> StepRun:
        raise NotImplementedError

    def _run_until(self, run: Any, until: int) -> None:
        raise NotImplementedError

    @staticmethod
    def _event_json(row: StepRecord) -> dict[str, Any]:
        return {"actor": row.actor, "action": row.action, "t_ms": row.t_ms}

    @staticmethod
    def _t(play: TrialPlay) -> int:
        """Now on the trial's clock, in ms since it started."""
        return max(0, int(play.now_ms()) - int(play.started_ms))

    def advance(self, play: TrialPlay) -> bool:
        """Apply every teammate event due by now, in time order; returns whether the trial is over."""
        if play.state is None:
            return False
        run = self._new_run(play, copy.deepcopy(play.state))
        self._run_until(run, self._t(play))
        run.commit()
        return bool(run.data["done"])

    def _open(self, play: TrialPlay, event: TaskEvent) -> tuple[Any, int]:
        """The head of ``apply``: a run brought up to now, once the event is of this task, the
        trial not over, and the event's ``step_index`` the one expected.

        Raises
        ------
        EventConflict
            Otherwise (nothing is changed).
        """
        if not isinstance(event, self.event_types):
            raise EventConflict(f"this task has no {getattr(event, 'type', '?')!r} events")
        run = self._new_run(play, copy.deepcopy(play.state or {}))
        t = self._t(play)
        self._run_until(run, t)
        if run.data["done"]:
            raise EventConflict("the trial is over")
        expected = run.data[self.step_counter]
        if event.step_index != expected:
            raise EventConflict(f"expected step {expected}, got {event.step_index}")
        return run, t

    def _close(self, run: StepRun, t: int) -> tuple[bool, dict[str, Any]]:
        """The tail of ``apply``: the teammate's events due by ``t``, then the commit; returns
        whether the trial is over and the rows added, as events."""
        self._run_until(run, t)
        run.commit()
        return bool(run.data["done"]), {"events": [self._event_json(r) for r in run.rows]}
