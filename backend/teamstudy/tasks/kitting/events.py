"""The kitting page's events (the contract, /work/briefs/kitting-contract.md, with its change 1:
``begin_subtask`` / ``end_subtask``, since event types are one namespace across tasks and the
assembly task has ``begin`` and ``end``).

``step_index`` counts the participant's updates: ``allocate``, ``begin_subtask`` and
``end_subtask`` (a ``manipulate`` does not move it, as assembly's ``place``). Every event is also
idempotent by its content: a second begin, a repeated manipulation, a second end are refused (409).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, StringConstraints

from teamstudy.tasks.play import TaskEvent

__all__ = ["AllocateEvent", "BeginSubtaskEvent", "EndSubtaskEvent", "ManipulateEvent", "SUBTASK"]

SUBTASK = r"^[a-z][a-z0-9_]{0,19}\.(fetch|build)$"
Subtask = Annotated[str, StringConstraints(pattern=SUBTASK, max_length=30)]
Agent = Literal["subject", "co-leader", "assistant"]


class AllocateEvent(TaskEvent):
    """The allocation screen's answer: manual, every subtask to an agent; semi, the participant's
    own subtasks, each ``"subject"`` (possibly none)."""

    type: Literal["allocate"]
    assignment: dict[Subtask, Agent] = Field(max_length=24)


class BeginSubtaskEvent(TaskEvent):
    """The participant starts the subtask the co-leader dispatched to them."""

    type: Literal["begin_subtask"]
    subtask: Subtask


class ManipulateEvent(TaskEvent):
    """One manipulation of the running subtask: ``walk``, ``check:<part>``, ``carry``, ``place:<piece>``."""

    type: Literal["manipulate"]
    subtask: Subtask
    what: str = Field(pattern=r"^(walk|carry|check:[a-z][a-z0-9_]{0,19}|place:[a-z][a-z0-9_]{0,19})$", max_length=30)


class EndSubtaskEvent(TaskEvent):
    """The participant finished the running subtask (refused until every manipulation is done)."""

    type: Literal["end_subtask"]
    subtask: Subtask
