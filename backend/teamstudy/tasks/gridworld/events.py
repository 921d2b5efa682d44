"""The navigation page's events: a move of the car, and (nav 2) a prediction of the robot's goal."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from teamstudy.tasks.params import Name
from teamstudy.tasks.play import TaskEvent

__all__ = ["MoveEvent", "PredictEvent"]


class MoveEvent(TaskEvent):
    """The participant moves the car (``action``: one of the task's actions, e.g. ``NE``)."""

    type: Literal["move"]
    action: Name


class PredictEvent(TaskEvent):
    """Nav 2: after the robot's move ``step_index``, the goal the participant thinks it heads to."""

    type: Literal["predict"]
    goal: Name
    confidence: int = Field(ge=1, le=5)
