"""What a task plug-in's play adapter works on, and what it gives back: the seam between a task and
the session service.

The adapter is pure: it reads and changes a ``TrialPlay`` (the trial's stored state, its next step,
the robot's belief) and appends the rows to store (``steps``, ``predictions``); the session service
loads a ``TrialPlay`` from the database, hands it to the adapter, and writes back what changed, in
one transaction. An adapter refuses an event with ``EventConflict`` (the event does not fit the
trial's current state: a retry, a stale page; the server answers 409 with the current view) or
``EventInvalid`` (a malformed or illegal event: 422). Nothing it did is stored when it raises.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol

from pydantic import BaseModel, ConfigDict, Field

__all__ = [
    "EventConflict", "EventInvalid", "PlayAdapter", "PlaySetup", "PlayedStep", "PredictionRecord",
    "StepRecord", "TaskEvent", "TrialPlay", "STEP_INDEX_MAX",
]

#: The largest step index an event may name (a trial never comes close).
STEP_INDEX_MAX = 1_000_000


class EventConflict(Exception):
    """The event does not fit the trial's state now (answered with 409 and the current view)."""


class EventInvalid(ValueError):
    """The event is malformed or illegal (answered with 422); nothing changes."""


class TaskEvent(BaseModel):
    """A participant event: ``type`` names it (unique across plug-ins), ``step_index`` is the step
    the page expects it to take. ``simulation_only`` fields may be set only by a client that holds
    the simulation key."""

    model_config = ConfigDict(extra="forbid", strict=True)  # "1", 1.0 and true are not 1
    simulation_only: ClassVar[tuple[str, ...]] = ()
    #: Whether an accepted event of this type stores a row of the participant's (a step whose
    #: actor is the participant, or a goal prediction): ``teamstudy loadtest`` checks that every
    #: acknowledged one is in the database.
    stores_a_row: ClassVar[bool] = True

    step_index: int = Field(ge=0, le=STEP_INDEX_MAX, description="the step this event is expected to take")

    @classmethod
    def event_type(cls) -> str:
        """The name in this event's ``type: Literal["..."]`` field."""
        return cls.model_fields["type"].annotation.__args__[0]  # type: ignore[union-attr,no-any-return]


@dataclass(frozen=True)
class StepRecord:
    """One row of the step log (``steps.csv``)."""

    step_index: int
    actor: str
    before: dict[str, Any]
    action: str
    after: dict[str, Any]
    reward: float
    decision: dict[str, Any] | None = None
    details: dict[str, Any] | None = None
    #: When it happened, ms since the trial's start; None: now (the request's time). A task whose
    #: robot acts on its own timeline applies a robot event when the next request comes, at the
    #: time it fell due.
    t_ms: int | None = None


@dataclass(frozen=True)
class PredictionRecord:
    """The participant's prediction of the robot's goal (``predictions.csv``)."""

    step_index: int
    robot_move: int
    goal: str
    confidence: int
    correct: bool


@dataclass(frozen=True)
class PlayedStep:
    """A stored step, as an adapter reads the trial's history."""

    step_index: int
    actor: str
    action: str


@dataclass
class TrialPlay:
    """A trial as its adapter sees it; the adapter changes ``state``, ``next_step``, ``belief`` and
    appends to ``steps`` and ``predictions``.

    ``history`` returns the steps stored before this request, in order (loaded on demand);
    ``now_ms`` is the server's clock, ``started_ms`` the trial's start on it; ``earlier`` returns
    the session's earlier trials, in order, each as ``{"trial_index", "goal", "condition",
    "practice", "status", "state", "measures"}`` (loaded on demand: a task whose trials depend on
    earlier ones, such as the kitting task's durations measured in its training trial, reads them).
    """

    goal: str
    condition: str
    practice: bool
    simulated: bool
    state: dict[str, Any] | None
    next_step: int
    belief: list[float] | None
    started_ms: int
    now_ms: Callable[[], int]
    history: Callable[[], Sequence[PlayedStep]]
    steps: list[StepRecord] = field(default_factory=list)
    predictions: list[PredictionRecord] = field(default_factory=list)
    earlier: Callable[[], Sequence[Mapping[str, Any]]] = field(default=lambda: ())


@dataclass(frozen=True)
class PlaySetup:
    """What a study says about how its trials are played, beyond the task's own parameters."""

    participant_knows_goal: bool = True
    predict_robot_goal: bool = False


class PlayAdapter(Protocol):
    """A task's play adapter: one per study configuration, shared by its sessions."""

    def begin(self, play: TrialPlay) -> tuple[bool, list[dict[str, Any]]]:
        """Start the trial (the robot may move first); returns (trial over, events)."""

    def apply(self, play: TrialPlay, event: TaskEvent) -> tuple[bool, dict[str, Any]]:
        """Apply a participant event (and the robot's reply); returns (trial over, reply fields:
        ``events`` and whatever else the page needs)."""

    def task_view(self) -> dict[str, Any]:
        """The task as the page draws it (the same for every trial)."""

    def trial_view(self, play: TrialPlay, *, active: bool) -> dict[str, Any]:
        """The trial's fields of the participant's view (merged into ``view.trial``)."""

    def measures(self, play: TrialPlay) -> Mapping[str, Any]:
        """A finished trial's measures, by Trial column."""

    # Optional: ``event_names() -> {(event model name, field): [names]}``, the names a field of
    # an event may take in this configuration (the API's document lists them).
    #
    # Optional: ``advance(play) -> bool`` for a task whose teammate acts on its own timeline:
    # apply, in time order, every teammate event that fell due by ``play.now_ms()``; returns
    # whether the trial is over. The session service calls it on every request of the session
    # (a page's poll included) before anything else, so no background thread is needed and
    # several server processes can serve one session.
    #
    # Optional: ``outcome(measures) -> dict``: what the page shows of a finished trial beyond the
    # shared fields (merged into the view's ``previous_trial``).
