"""The Tercio co-leader of the kitting task: allocation by decision-making authority, sequencing,
re-sequencing when the participant runs late.

Authority (a condition's ``agent.authority``, Gombolay et al. 2015, section 4.3):

- ``manual``: the participant's full assignment is fixed; Tercio only sequences it (one
  iteration: there is one allocation);
- ``semi``: the participant's picks are fixed and they do nothing else (``fixed_agents``); Tercio
  allocates the rest between the co-leader and the assistant, 25 iterations;
- ``autonomous``: Tercio allocates everything, 25 iterations (the paper's count);
- the training trial (any condition): the participant does every subtask alone, kit by kit
  (``training_plan``), so their durations can be measured.

The schedule is handed to the dispatcher as a ``DispatchPlan`` on the trial's clock, made at the
time the allocation arrives. ``wall_s`` of each answer is the solver's own time (the paper's
rescheduling time adds the time on the allocation screen).

``node_limit`` (HiGHS branch-and-bound nodes per allocation MILP, 100 by default): with the
participant's measured durations (no round numbers, unlike the paper instance's) HiGHS can take
seconds to prove an allocation optimal, and 25 iterations of that would put tens of seconds of
solver time into every autonomous trial's rescheduling time. At the limit HiGHS returns its
incumbent (a feasible allocation), which the sequencer then orders; a solve stopped before it found
one ends the iterations. When no allocation was found at all, the co-leader tries again with 1,000
nodes, then with no limit. A node limit, unlike a time limit (which the first version used), does
not depend on the machine's speed or load: the same problem always gets the same schedule, so every
recorded schedule can be recomputed from the export.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any, Literal

from teamstudy.planning.tercio import NoSchedulableAllocation, TercioProblem, TercioResult, tercio
from teamstudy.planning.tercio.allocation import allocation_work
from teamstudy.planning.tercio.dispatch_plan import DispatchPlan, plan_of_schedule, resequence

__all__ = ["AUTHORITIES", "Authority", "Planned", "TercioCoLeader"]

Authority = Literal["manual", "semi", "autonomous"]
AUTHORITIES: tuple[str, ...] = ("manual", "semi", "autonomous")
SUBJECT = "subject"


@dataclass(frozen=True)
class Planned:
    """A schedule and how it was found: the solver's iterations (makespans, None: unschedulable),
    the best one's index, the wall time (s) and the participant's share of the expected work."""

    plan: DispatchPlan
    makespans: tuple[float | None, ...]
    best: int
    wall_s: float
    subject_share: float

    def to_json(self) -> dict[str, Any]:
        return {"iterations": len(self.makespans), "makespans_s": list(self.makespans), "best": self.best,
                "solver_s": self.wall_s, "subject_share": self.subject_share}


def _share(problem: TercioProblem, agent_of: tuple[str, ...]) -> float:
    work = allocation_work(problem, agent_of)
    return float(work[problem.agent_index[SUBJECT]] / sum(work))


class TercioCoLeader:
    """One condition's co-leader (``authority``), Tercio with ``iterations`` per allocation."""

    def __init__(self, authority: Authority, iterations: int = 25, node_limit: int = 100) -> None:
        self.authority = authority
        self.iterations = iterations
        self.node_limit = node_limit
        self._references: dict[str, tuple[float, float]] = {}

    def _tercio(self, problem: TercioProblem, **kwargs: Any) -> TercioResult:
        """Tercio with the node limit, then (when no allocation was found within it) with 1,000
        nodes and with none; the wall time is the sum of the tries."""
        spent = 0.0
        for limit in (self.node_limit, max(self.node_limit, 1000), None):
            began = time.perf_counter()
            try:
                result = tercio(problem, node_limit=limit, **kwargs)
            except NoSchedulableAllocation:
                if limit is None:
                    raise
                spent += time.perf_counter() - began
                continue
            return replace(result, wall_time=result.wall_time + spent)
        raise AssertionError("unreachable")  # pragma: no cover

    def allocate(self, problem: TercioProblem, picks: Mapping[str, str], now_s: float) -> Planned:
        """The schedule for ``picks`` (manual: every subtask; semi: the participant's own;
        autonomous: none), made at ``now_s``.

        Raises
        ------
        InvalidAllocation
            A pick names an agent that cannot do the subtask (the adapter checks this first).
        NoSchedulableAllocation
            No allocation tried could be sequenced.
        """
        if self.authority == "manual":
            result = self._tercio(problem, fixed=picks, iterations=1)
        elif self.authority == "semi":
            result = self._tercio(problem, fixed=picks, fixed_agents=(SUBJECT,), iterations=self.iterations)
        else:
            result = self._tercio(problem, iterations=self.iterations)
        return Planned(plan_of_schedule(result.schedule, now_s), tuple(i.makespan for i in result.iterations),
                       result.best, result.wall_time, _share(problem, result.schedule.agent_of))

    def reference_share(self, problem: TercioProblem) -> tuple[float, float]:
        """The participant's share under the autonomous allocation of ``problem`` (Fig. 8's
        reference) and the solver's time; kept per problem (a session's manual and semi trials
        share their problem: the training's durations), in this process."""
        key = json.dumps(problem.to_json(), sort_keys=True)
        if key not in self._references:
            result = self._tercio(problem, iterations=self.iterations)
            if len(self._references) > 256:
                self._references.clear()
            self._references[key] = (_share(problem, result.schedule.agent_of), result.wall_time)
        return self._references[key]

    @staticmethod
    def training_plan(problem: TercioProblem, now_s: float) -> Planned:
        """The training round: the participant fetches and builds every kit alone, kit by kit."""
        began = time.perf_counter()
        n = len(problem.subtasks)
        chain = DispatchPlan(problem, (SUBJECT,) * n, tuple(map(float, range(n))), tuple(map(float, range(1, n + 1))),
                             tuple((problem.subtasks if a == SUBJECT else ()) for a in problem.agents),
                             tuple(() for _ in problem.stations))
        plan = resequence(chain, done={}, running={}, now=now_s)
        return Planned(plan, (plan.makespan - now_s,), 0, time.perf_counter() - began, 1.0)

    @staticmethod
    def resequence(plan: DispatchPlan, done: Mapping[str, tuple[float, float]], running: Mapping[str, float],
                   now_s: float) -> tuple[DispatchPlan, float]:
        """Re-sequence the rest from ``now_s`` keeping the allocation and the facts; returns the
        plan and the wall time (s)."""
        began = time.perf_counter()
        new = resequence(plan, done=done, running=running, now=now_s)
        return new, time.perf_counter() - began
