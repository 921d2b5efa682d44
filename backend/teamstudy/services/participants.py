"""The simulated participant of each registered task, for the simulation driver (sim/), which may
not reach the task layer itself."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from teamstudy.tasks.plugin import SimulatedParticipant
from teamstudy.tasks.registry import plugin

__all__ = ["participant_for"]


def participant_for(task_id: str) -> Callable[[np.random.Generator, float], SimulatedParticipant]:
    """The factory ``(rng, noise) -> participant`` of the task ``task_id`` (as a view names it)."""
    return plugin(task_id).participant
