"""Discrete-event runs of a plan: simulated humans and robots driven by a decision function.

Used by the tests (every execution the executive produces is checked) and by the latency bench.
Humans act at random within the plan: when free they begin, uniformly at random, one of the
activities they may begin now (``chaski.legal_begins``, no look-ahead), or wait for the next event
when there is none; each activity takes a duration drawn uniformly within their bounds (whole
seconds when ``integer``). Robots do what ``decide`` says, at every update and at every
``next_decision_at``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from teamstudy.planning.chaski import Decision, legal_begins
from teamstudy.planning.compiled_plan import CompiledPlan
from teamstudy.planning.execution import Event, rebuild
from teamstudy.planning.stn import TOLERANCE

__all__ = ["SimulatedRun", "simulate_team"]

DecideFn = Callable[[Sequence[Event], float, str], Decision]


@dataclass(frozen=True)
class SimulatedRun:
    """What happened in one run.

    Attributes
    ----------
    events : tuple of Event
    decisions : tuple of Decision
    latencies : tuple of float
        Wall-clock seconds of each ``decide`` call (for the bench; never asserted on).
    finished : bool
        Every activity ended.
    stuck_at : float or None
        The time at which nobody could do anything more, if the run did not finish.
    human_choices : tuple of tuple
        ``(t, human, options, chosen)`` for every human begin (for the tests).
    """

    events: tuple[Event, ...]
    decisions: tuple[Decision, ...]
    latencies: tuple[float, ...]
    finished: bool
    stuck_at: float | None
    human_choices: tuple[tuple[float, str, tuple[str, ...], str], ...] = field(default=())


def simulate_team(
    compiled: CompiledPlan,
    decide: DecideFn,
    *,
    seed: int = 0,
    integer: bool = True,
    overrun: float = 0.0,
    max_steps: int = 10_000,
    max_decisions: int | None = None,
    on_step: Callable[[Sequence[Event], float, str], None] | None = None,
) -> SimulatedRun:
    """Run the plan once.

    Parameters
    ----------
    compiled : CompiledPlan
    decide : callable (events, now, robot) -> Decision
        The robots' policy (``ChaskiExecutive.decide`` or the baseline's).
    seed : int
    integer : bool
        Draw whole-second human durations (keeps every time an integer for CP-SAT checks).
    overrun : float
        Probability that a human activity takes 1.5 times its upper bound (a bound violation).
    max_decisions : int, optional
        Stop after this many robot decisions (the run is then unfinished, ``stuck_at`` None).
    on_step : callable, optional
        Called with ``(events, now, who)`` after every event (``who``: "human" or "robot").

    Returns
    -------
    SimulatedRun
    """
    rng = np.random.default_rng(seed)
    plan = compiled.plan
    humans = [a.name for a in plan.agents if a.human]
    robots = [a.name for a in plan.agents if not a.human]
    events: list[Event] = []
    decisions: list[Decision] = []
    latencies: list[float] = []
    choices: list[tuple[float, str, tuple[str, ...], str]] = []
    human_end: dict[str, tuple[str, float]] = {}
    robot_wake: dict[str, float | None] = {r: 0.0 for r in robots}
    now = 0.0
    steps = 0

    def push(ev: Event, who: str) -> None:
        events.append(ev)
        if on_step is not None:
            on_step(events, now, who)

    while steps < max_steps:
        steps += 1
        for h, (act, t_end) in sorted(human_end.items()):
            if t_end <= now + TOLERANCE:
                push(Event(now, h, act, "end"), "human")
                del human_end[h]
        changed = True
        while changed and steps < max_steps:
            changed = False
            steps += 1
            if max_decisions is not None and len(decisions) >= max_decisions:
                return SimulatedRun(
                    tuple(events), tuple(decisions), tuple(latencies), False, None, tuple(choices)
                )
            for r in robots:
                for _ in range(4):
                    t0 = time.perf_counter()
                    d = decide(events, now, r)
                    latencies.append(time.perf_counter() - t0)
                    decisions.append(d)
                    ev = d.event()
                    robot_wake[r] = d.next_decision_at
                    if ev is None:
                        break
                    push(ev, "robot")
                    changed = True
            state = rebuild(compiled, events, now)
            for h in humans:
                if h in human_end:
                    continue
                options = tuple(legal_begins(state, h))
                if not options:
                    continue
                act = options[int(rng.integers(len(options)))]
                a = compiled.activity_index(act)
                g = compiled.agent_index(h)
                lo, hi = float(compiled.lo[a, g]), float(compiled.hi[a, g])
                took = (
                    float(rng.integers(math.ceil(lo), math.floor(hi) + 1))
                    if integer
                    else float(rng.uniform(lo, hi))
                )
                if overrun > 0 and rng.random() < overrun:
                    took = math.ceil(1.5 * hi) if integer else 1.5 * hi
                choices.append((now, h, options, act))
                push(Event(now, h, act, "begin"), "human")
                human_end[h] = (act, now + took)
                changed = True
                state = rebuild(compiled, events, now)
        if rebuild(compiled, events, now).finished:
            return SimulatedRun(
                tuple(events), tuple(decisions), tuple(latencies), True, None, tuple(choices)
            )
        upcoming = [t for _, t in human_end.values()] + [
            t for t in robot_wake.values() if t is not None and t > now
        ]
        if not upcoming:
            return SimulatedRun(
                tuple(events), tuple(decisions), tuple(latencies), False, now, tuple(choices)
            )
        now = max(now, min(upcoming))
    return SimulatedRun(
        tuple(events), tuple(decisions), tuple(latencies), False, now, tuple(choices)
    )
