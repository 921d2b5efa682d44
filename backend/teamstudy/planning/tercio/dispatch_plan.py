"""A schedule as the dispatcher executes it during a trial, and re-sequencing it mid-trial.

``DispatchPlan`` is a Tercio schedule on the trial's clock: who does each subtask, the expected
times, each agent's and each station's order, and the facts so far. Its STN (``stn``) is the one
of ``sequencer.Schedule.stn`` (eqs. 1-11 for the allocation plus ordering edges) with three
additions for a schedule made during a trial:

- ``not_before``: no subtask not yet begun starts before it (the time the schedule was made);
- ``fixed``: the time points already executed (begins and ends so far), fixed to their times;
  a constraint between two fixed points is left out (they are facts: a participant who was
  faster than their lower bound broke no rule);
- ``dropped_deadlines`` and ``open_upper``: a kit whose deadline D the facts no longer let it
  meet, and a running subtask already past its upper bound, lose that bound (the network must
  stay consistent to be dispatched; the step row records what was dropped).

``resequence`` is the co-leader's answer to a participant running late beyond the schedule's
flexibility (the dispatcher can no longer meet the STN): it keeps the allocation and the facts,
and orders the rest by simulation over time from ``now`` (as the sequencer does: each available
subtask, in the previous schedule's order of expected starts, commits at the earliest time its
agent, its station and its predecessors allow, with its expected duration). It has no
schedulability test: a deadline the new order cannot meet is dropped instead (a re-sequence must
always give a schedule, and the kit is then late, which the export shows).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from teamstudy.planning.stn import INF, STN, TOLERANCE, Constraint
from teamstudy.planning.tercio.problem import TercioProblem
from teamstudy.planning.tercio.sequencer import ORIGIN, Schedule, finish_point, start_point

__all__ = ["DispatchPlan", "plan_of_schedule", "resequence"]

#: A bound the expected times meet by less than this (s, a ms: the network's grain in a trial)
#: counts as broken, so the network in whole ms stays consistent.
MARGIN = 1e-3


@dataclass(frozen=True)
class DispatchPlan:
    """A schedule on the trial's clock (seconds), with the facts it was made with.

    Attributes
    ----------
    problem : TercioProblem
    agent_of : tuple of str
        The agent of each subtask (``problem.subtasks`` order).
    start, finish : tuple of float
        Expected times (the co-leader's message and the export's scheduled times).
    agent_orders, station_orders : tuple of tuple of str
        Each agent's / station's subtasks in order (``problem.agents`` / ``problem.stations``).
    not_before : float
        Unbegun subtasks start no earlier.
    fixed : tuple of (str, float)
        Executed time points and their times.
    dropped_deadlines : tuple of str
        Kits whose deadline D is left out.
    open_upper : tuple of str
        Running subtasks whose duration has no upper bound.
    """

    problem: TercioProblem
    agent_of: tuple[str, ...]
    start: tuple[float, ...]
    finish: tuple[float, ...]
    agent_orders: tuple[tuple[str, ...], ...]
    station_orders: tuple[tuple[str, ...], ...]
    not_before: float = 0.0
    fixed: tuple[tuple[str, float], ...] = ()
    dropped_deadlines: tuple[str, ...] = ()
    open_upper: tuple[str, ...] = ()

    @property
    def makespan(self) -> float:
        """The last expected finish, on the trial's clock."""
        return max(self.finish)

    def stn(self, unit: float = 1.0) -> STN:
        """The network the dispatcher executes (see the module's docstring), in seconds x ``unit``.

        With ``unit`` 1000 the network is in whole ms: every lower bound rounded up and every
        upper bound down to the ms (tighter by less than 1 ms), so that every path sum is exact
        and the dispatcher's windows carry no float error (at times of a few hundred seconds,
        Johnson's potentials in s are exact only to about 1e-9, the tolerance of a rigid
        component, and a fact fixed to its time could then fall out of its own window).
        """
        p = self.problem
        fixed = dict(self.fixed)
        names = p.subtasks
        points = (ORIGIN, *(f(s) for s in names for f in (start_point, finish_point)))

        def lo_of(x: float) -> float:
            return x * unit if unit == 1.0 or not math.isfinite(x) else float(math.ceil(x * unit - 1e-6))

        def hi_of(x: float) -> float:
            return x * unit if unit == 1.0 or not math.isfinite(x) else float(math.floor(x * unit + 1e-6))

        cons = [Constraint(ORIGIN, q, lo_of(t), lo_of(t)) for q, t in self.fixed]

        def link(a: str, b: str, lo: float, hi: float) -> None:
            if not (a in fixed and b in fixed):
                cons.append(Constraint(a, b, lo_of(lo), hi_of(hi)))

        for j, s in enumerate(names):
            row = p.agent_index[self.agent_of[j]]
            for q in (start_point(s), finish_point(s)):
                if q not in fixed:
                    cons.append(Constraint(ORIGIN, q, lo_of(self.not_before), INF))
            hi = INF if s in self.open_upper else float(p.upper[row, j])
            link(start_point(s), finish_point(s), float(p.lower[row, j]), hi)
        for b, a in p.precedence_pairs:
            link(finish_point(names[b]), start_point(names[a]), 0.0, INF)
        for i, task in enumerate(p.tasks):
            if math.isfinite(task.deadline) and task.name not in self.dropped_deadlines:
                link(start_point(names[2 * i]), finish_point(names[2 * i + 1]), 0.0, task.deadline)
        for order in (*self.agent_orders, *self.station_orders):
            for before, after in itertools.pairwise(order):
                link(finish_point(before), start_point(after), 0.0, INF)
        return STN(points, tuple(cons))

    def to_json(self) -> dict[str, Any]:
        """Plain data (the problem is not included: the trial's state keeps it once)."""
        p = self.problem
        return {
            "agent_of": dict(zip(p.subtasks, self.agent_of)),
            "start": dict(zip(p.subtasks, self.start)),
            "finish": dict(zip(p.subtasks, self.finish)),
            "agent_orders": dict(zip(p.agents, map(list, self.agent_orders))),
            "station_orders": dict(zip((s.name for s in p.stations), map(list, self.station_orders))),
            "not_before": self.not_before,
            "fixed": dict(self.fixed),
            "dropped_deadlines": list(self.dropped_deadlines),
            "open_upper": list(self.open_upper),
        }

    @classmethod
    def from_json(cls, problem: TercioProblem, data: Mapping[str, Any]) -> DispatchPlan:
        """The plan ``to_json`` gave, for ``problem``."""
        subtasks = problem.subtasks
        return cls(
            problem,
            tuple(data["agent_of"][s] for s in subtasks),
            tuple(float(data["start"][s]) for s in subtasks),
            tuple(float(data["finish"][s]) for s in subtasks),
            tuple(tuple(data["agent_orders"][a]) for a in problem.agents),
            tuple(tuple(data["station_orders"][s.name]) for s in problem.stations),
            float(data["not_before"]),
            tuple((q, float(t)) for q, t in data["fixed"].items()),
            tuple(data["dropped_deadlines"]),
            tuple(data["open_upper"]),
        )


def plan_of_schedule(schedule: Schedule, offset: float) -> DispatchPlan:
    """Tercio's schedule (which starts at 0) made at ``offset`` s on the trial's clock."""
    return DispatchPlan(
        schedule.problem, schedule.agent_of, tuple(t + offset for t in schedule.start),
        tuple(t + offset for t in schedule.finish), schedule.agent_orders, schedule.station_orders,
        not_before=offset,
    )


def resequence(
    plan: DispatchPlan,
    *,
    done: Mapping[str, tuple[float, float]],
    running: Mapping[str, float],
    now: float,
) -> DispatchPlan:
    """Re-sequence the subtasks not yet begun from ``now``, keeping the allocation and the facts.

    Parameters
    ----------
    plan
        The schedule in force.
    done
        Subtasks finished: (begin, end) in seconds.
    running
        Subtasks begun and not finished: begin.
    now
        The time of the re-sequence (at or after every fact).

    Returns
    -------
    DispatchPlan
        With ``not_before = now``, every fact fixed, and the bounds the facts broke dropped; its
        STN is consistent (the expected times satisfy it).

    Notes
    -----
    O(n^2) for n subtasks.
    """
    p = plan.problem
    names = p.subtasks
    n = len(names)
    rows = np.array([p.agent_index[a] for a in plan.agent_of])
    expected = p.expected[rows, np.arange(n)]
    upper = p.upper[rows, np.arange(n)]
    start = np.full(n, np.nan)
    finish = np.full(n, np.nan)
    fixed: dict[str, float] = {}
    open_upper = []
    agent_free = np.full(len(p.agents), now)
    station_free = np.full(len(p.stations), now)
    station = p.station_of
    for s, (b, e) in done.items():
        j = p.subtask_index[s]
        start[j], finish[j] = b, e
        fixed[start_point(s)], fixed[finish_point(s)] = b, e
    for s, b in running.items():
        j = p.subtask_index[s]
        start[j] = b
        fixed[start_point(s)] = b
        finish[j] = max(now, b + expected[j])
        if b + upper[j] < now + MARGIN:
            open_upper.append(s)
        agent_free[rows[j]] = max(agent_free[rows[j]], finish[j])
        if station[j] >= 0:
            station_free[station[j]] = max(station_free[station[j]], finish[j])
    previous = {s: t for s, t in zip(names, plan.start)}
    preds: list[list[int]] = [[] for _ in range(n)]
    for b, a in p.precedence_pairs:
        preds[a].append(b)
    left = sorted((j for j in range(n) if np.isnan(start[j])), key=lambda j: (previous[names[j]], j))
    while left:
        ready = [j for j in left if not any(np.isnan(finish[b]) for b in preds[j])]
        # The earliest possible start of each ready subtask; the first in the previous order among
        # the earliest commits (a list schedule by simulation over time).

        def earliest(j: int) -> float:
            t = max(agent_free[rows[j]], *(finish[b] for b in preds[j]), now)
            return max(t, station_free[station[j]]) if station[j] >= 0 else t

        j = min(ready, key=lambda k: (earliest(k), left.index(k)))
        start[j] = earliest(j)
        finish[j] = start[j] + expected[j]
        agent_free[rows[j]] = finish[j]
        if station[j] >= 0:
            station_free[station[j]] = finish[j]
        left.remove(j)
    dropped = tuple(t.name for i, t in enumerate(p.tasks)
                    if finish[2 * i + 1] - start[2 * i] > t.deadline - MARGIN)

    def ordered(members: list[int]) -> tuple[str, ...]:
        return tuple(names[j] for j in sorted(members, key=lambda j: (start[j], j)))

    agent_orders = tuple(ordered([j for j in range(n) if rows[j] == a]) for a in range(len(p.agents)))
    station_orders = tuple(ordered([j for j in range(n) if station[j] == r]) for r in range(len(p.stations)))
    return replace(plan, start=tuple(map(float, start)), finish=tuple(map(float, finish)),
                   agent_orders=agent_orders, station_orders=station_orders, not_before=float(now),
                   fixed=tuple(fixed.items()), dropped_deadlines=dropped, open_upper=tuple(open_upper))
