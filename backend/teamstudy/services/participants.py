"""The simulated participant of each registered task, for the simulation driver (sim/), which may
not reach the task layer itself."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from teamstudy.tasks.plugin import SimulatedParticipant
from teamstudy.tasks.registry import PLUGINS, plugin

__all__ = ["events_storing_a_row", "is_timed", "participant_for"]


def participant_for(task_id: str) -> Callable[[np.random.Generator, float], SimulatedParticipant]:
    """The factory ``(rng, noise) -> participant`` of the task ``task_id`` (as a view names it)."""
    return plugin(task_id).participant


def is_timed(task_id: str) -> bool:
    """Whether the task's teammate acts on its own timeline (its adapter has ``advance``), so that
    its participants take real time: a simulation then runs the server on a virtual clock."""
    return hasattr(plugin(task_id).adapter, "advance")


def events_storing_a_row() -> dict[str, bool]:
    """For every registered event type, whether an accepted one stores a participant row (a
    step whose actor is the participant, or a goal prediction: ``TaskEvent.stores_a_row``)."""
    return {event.event_type(): event.stores_a_row for p in PLUGINS.values() for event in p.events}
