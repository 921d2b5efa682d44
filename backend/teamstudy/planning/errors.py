"""Errors raised by the planning layer (networkx style: one base class, one subclass per cause)."""

from __future__ import annotations

__all__ = [
    "IllegalUpdate",
    "InconsistentNetwork",
    "InvalidPlan",
    "NotDispatchable",
    "PlanningError",
]


class PlanningError(ValueError):
    """A temporal network, a plan or an execution cannot be used as given."""


class InconsistentNetwork(PlanningError):
    """A simple temporal network has no solution: its distance graph has a negative cycle.

    Parameters
    ----------
    cycle : tuple of str
        The time points of one negative cycle, in order (the last one leads back to the first).
    weight : float
        The total weight of that cycle (negative).
    """

    def __init__(self, cycle: tuple[str, ...], weight: float) -> None:
        self.cycle = tuple(cycle)
        self.weight = float(weight)
        path = " -> ".join((*self.cycle, self.cycle[0])) if self.cycle else "?"
        super().__init__(f"Negative cycle detected: {path} (weight {self.weight:g}).")


class InvalidPlan(PlanningError):
    """An Equal Partners plan names an unknown agent or activity, or has an empty interval."""


class NotDispatchable(PlanningError):
    """A time point was executed while it was not enabled, or outside its window."""


class IllegalUpdate(PlanningError):
    """An update (an agent began or finished an activity) breaks the plan's rules."""
