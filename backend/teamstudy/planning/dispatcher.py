"""Dispatching a (minimal dispatchable) STN: enabled and live time points, neighbour propagation.

The dispatcher of Muscettola, Morris and Tsamardinos (1998). Time is absolute; every time point
has a window ``[lb, ub]``. Executing a leader ``x`` at ``t`` fixes it and its rigid members, then
propagates along the dispatchable graph's edges *out of and into x only*::

    ub[c] = min(ub[c], t + E[x, c])      lb[c] = max(lb[c], t - E[c, x])

A time point is *enabled* when every leader it must follow (a negative edge ``c -> p`` says ``X_p
< X_c``) has been executed, and *live* at ``now`` when ``lb <= now <= ub``.

What stays exact. On the full APSP graph every window equals the one a new APSP with the executed
times fixed gives. On the minimal dispatchable graph the lower bound of an enabled time point,
raised to ``now``, is exact, and the upper bound is sound (never tighter than the exact one) but may
be looser while a point that dominates the missing edge is unexecuted: the triangle rule removed
``A -> C`` because ``B -> C`` is tighter once B is executed, and B is not necessarily a predecessor
of C. This is what the paper's theorem promises (greedy dispatch never fails), not more: an
executive that executes every point by its upper bound keeps every constraint.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from teamstudy.planning.dispatchable import DispatchableNetwork
from teamstudy.planning.errors import NotDispatchable
from teamstudy.planning.stn import INF, TOLERANCE

__all__ = ["DispatchState", "enabled", "execute", "live", "start_dispatch"]


@dataclass(frozen=True)
class DispatchState:
    """Where a dispatch stands.

    Attributes
    ----------
    times : ndarray of float, shape (n,)
        Execution time of each point, ``nan`` while unexecuted.
    lb, ub : ndarray of float, shape (n,)
        Each point's window (absolute times).
    now : float
        The time of the latest execution (dispatch moves forward only).
    """

    times: np.ndarray
    lb: np.ndarray
    ub: np.ndarray
    now: float

    @property
    def executed(self) -> np.ndarray:
        """Which points have been executed."""
        return ~np.isnan(self.times)


def start_dispatch(net: DispatchableNetwork, *, now: float = 0.0) -> DispatchState:
    """The state before any time point is executed: every window is ``[-inf, inf]``."""
    n = len(net.points)
    return DispatchState(np.full(n, np.nan), np.full(n, -INF), np.full(n, INF), float(now))


def enabled(net: DispatchableNetwork, state: DispatchState) -> np.ndarray:
    """Unexecuted leaders all of whose required predecessors have been executed.

    Notes
    -----
    O(n^2) vectorized.
    """
    must_follow = net.edges < 0  # [c, p]: p precedes c
    waiting = (must_follow & ~state.executed[None, :]).any(axis=1)
    is_leader = net.leader == np.arange(len(net.points))
    return is_leader & ~state.executed & ~waiting


def live(net: DispatchableNetwork, state: DispatchState, now: float) -> np.ndarray:
    """Enabled points whose window contains ``now``."""
    ok = (state.lb <= now + TOLERANCE) & (now <= state.ub + TOLERANCE)
    return enabled(net, state) & ok


def execute(
    net: DispatchableNetwork, state: DispatchState, point: int | str, t: float
) -> DispatchState:
    """Execute a leader at time ``t`` and propagate to its neighbours.

    Parameters
    ----------
    point : int or str
        A leader (its rigid members execute with it).
    t : float
        The execution time, not earlier than ``state.now``.

    Returns
    -------
    DispatchState
        The new state; ``state`` is unchanged.

    Raises
    ------
    NotDispatchable
        If the point is not a leader, not enabled, or ``t`` is before ``now`` or outside its window.

    Notes
    -----
    O(n) for the neighbour updates (vectorized over one row and one column of the graph).
    """
    x = net.points.index(point) if isinstance(point, str) else int(point)
    if net.leader[x] != x:
        raise NotDispatchable(
            f"{net.points[x]} executes with its leader {net.points[net.leader[x]]}"
        )
    if not enabled(net, state)[x]:
        raise NotDispatchable(f"{net.points[x]} is not enabled")
    if t < state.now - TOLERANCE or not (state.lb[x] - TOLERANCE <= t <= state.ub[x] + TOLERANCE):
        raise NotDispatchable(
            f"{net.points[x]} at {t:g} is outside [{max(state.lb[x], state.now):g}, {state.ub[x]:g}]"
        )
    times = state.times.copy()
    members = np.nonzero(net.leader == x)[0]
    times[members] = t + net.offset[members]
    ub = np.minimum(state.ub, t + net.edges[x, :])
    lb = np.maximum(state.lb, t - net.edges[:, x])
    # A member's window follows its leader's.
    lead = net.leader
    ub = np.minimum(ub, ub[lead] + net.offset)
    lb = np.maximum(lb, lb[lead] + net.offset)
    ub[members] = lb[members] = times[members]
    return replace(state, times=times, lb=lb, ub=ub, now=float(t))
