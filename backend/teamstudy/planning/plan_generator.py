"""Seeded random Equal Partners plans, for the tests and the latency bench.

A plan of ``n_activities`` activities and ``n_agents`` agents (the first human, the rest robots):
each activity may be done by a random non-empty set of agents, with whole-second bounds per agent
(humans faster on the activities both may do, as in the paper); orderings form a random DAG over
the activity list (each activity follows each earlier one with probability ``density``, or at most
``max_predecessors`` of them); optionally a human-only rule ``AtMostBetween`` and a deadline on
the last activity with ``slack`` times a serial estimate of the plan's length. Nothing guarantees
that a drawn plan has a complete execution: ``chaski.compile_executive`` raises on one that has
none, and callers draw the next seed.
"""

from __future__ import annotations

import numpy as np

from teamstudy.planning.plan import (
    Activity,
    Agent,
    AtMostBetween,
    Deadline,
    Duration,
    EqualPartnersPlan,
    Ordering,
)

__all__ = ["random_plan"]


def random_plan(
    seed: int,
    *,
    n_activities: int = 8,
    n_agents: int = 2,
    density: float = 0.25,
    max_predecessors: int = 2,
    shared: float = 0.5,
    with_rule: bool = True,
    slack: float | None = 1.0,
) -> EqualPartnersPlan:
    """A random plan (see the module docstring).

    Parameters
    ----------
    seed : int
    n_activities, n_agents : int
    density : float
        Probability of each ordering edge to an earlier activity.
    max_predecessors : int
        Most ordering edges into one activity.
    shared : float
        Probability that an activity may be done by more than one agent.
    with_rule : bool
        Add ``AtMostBetween(human, shared activities, boundaries, k=1)``.
    slack : float or None
        Deadline of the last activity, as a multiple of a serial estimate; ``None``: no deadline.

    Returns
    -------
    EqualPartnersPlan
    """
    rng = np.random.default_rng(seed)
    agents = tuple(Agent("human" if i == 0 else f"robot{i}", human=i == 0) for i in range(n_agents))
    acts = []
    human_only, both = [], []
    serial = 0.0
    for i in range(n_activities):
        if n_agents > 1 and rng.random() < shared:
            k = int(rng.integers(2, n_agents + 1))
            who = sorted(rng.choice(n_agents, size=k, replace=False).tolist())
        else:
            who = [int(rng.integers(n_agents))]
        durs = []
        base = int(rng.integers(2, 10))
        for g in who:
            factor = 1 if g == 0 else int(rng.integers(1, 4))
            lo = base * factor
            hi = lo + int(rng.integers(0, 2 * base + 1))
            durs.append(Duration(agents[g].name, float(lo), float(hi)))
        name = f"a{i}"
        acts.append(Activity(name, tuple(durs)))
        serial += max(d.hi for d in durs)
        if who == [0]:
            human_only.append(name)
        elif 0 in who:
            both.append(name)
    orderings = []
    for j in range(1, n_activities):
        earlier = [i for i in range(j) if rng.random() < density]
        rng.shuffle(earlier)
        for i in earlier[:max_predecessors]:
            gap = float(rng.integers(0, 3)) if rng.random() < 0.3 else 0.0
            orderings.append(Ordering(f"a{i}", f"a{j}", gap))
    rules: tuple[AtMostBetween, ...] = ()
    if with_rule and both and human_only:
        rules = (AtMostBetween("human", tuple(both), tuple(human_only), 1),)
    deadlines: tuple[Deadline, ...] = ()
    if slack is not None:
        deadlines = (Deadline(f"a{n_activities - 1}", latest_end=float(np.ceil(slack * serial))),)
    return EqualPartnersPlan(
        agents=agents,
        activities=tuple(acts),
        orderings=tuple(orderings),
        deadlines=deadlines,
        at_most=rules,
        name=f"random-{seed}-{n_activities}x{n_agents}",
    )
