"""Equal Partners plans (Chaski, section 3.1): activities, who may do them and how long they take.

A plan is data: frozen dataclasses with a JSON form (``to_json`` / ``from_json``) that a study's
configuration snapshot stores and that an outside checker reads. In the JSON an infinite bound is
``null``.

What a plan says:

- ``agents``: names, and which are human.
- ``activities``: each has a begin and an end time point and, per agent that may do it, the
  interval of its duration (eq. 2: the chosen agent decides the interval).
- ``orderings``: ``begin(after) - end(before)`` in ``[min_gap, max_gap]``.
- ``deadlines``: ``end(activity) <= latest_end`` and ``begin(activity) >= earliest_begin``,
  relative to the plan's start.
- ``horizon``: every activity ends within it.
- Occupancy: an agent does one activity at a time (always); each ``occupancy`` set is a set of
  mutually exclusive intervals whoever does them.
- ``at_most``: rules on an agent's own sequence of activities. ``AtMostBetween(agent, counted,
  boundaries, k)``: the agent's activities, in the order it does them, are cut by the members of
  ``boundaries`` that it does; each piece (before the first boundary, between two, after the last)
  holds at most ``k`` activities of ``counted``. The study's rule "the human retrieves at most one
  bag between structures" is ``AtMostBetween("human", bags, boundaries=<the activity that completes
  each structure>, k=1)``: at most one bag before the first structure is complete, at most one
  between the completion of one and of the next. With three structures the human fetches at most
  three bags and the robot at least three, as the paper says.

The plan's start is time 0: no activity begins before it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from teamstudy.planning.errors import InvalidPlan

__all__ = [
    "Activity",
    "Agent",
    "AtMostBetween",
    "Deadline",
    "Duration",
    "EqualPartnersPlan",
    "Occupancy",
    "Ordering",
]

INF = math.inf


def _num(x: float) -> float | None:
    return None if math.isinf(x) else x


def _val(x: float | None, default: float) -> float:
    return default if x is None else float(x)


@dataclass(frozen=True)
class Agent:
    """A team member."""

    name: str
    human: bool = False


@dataclass(frozen=True)
class Duration:
    """How long ``agent`` takes for an activity: ``[lo, hi]`` seconds."""

    agent: str
    lo: float
    hi: float


@dataclass(frozen=True)
class Activity:
    """An activity with one duration interval per agent that may do it."""

    name: str
    durations: tuple[Duration, ...]

    @property
    def agents(self) -> tuple[str, ...]:
        """The agents that may do it."""
        return tuple(d.agent for d in self.durations)

    def bounds(self, agent: str) -> tuple[float, float]:
        """``(lo, hi)`` for ``agent``."""
        for d in self.durations:
            if d.agent == agent:
                return d.lo, d.hi
        raise InvalidPlan(f"{agent} may not do {self.name}")


@dataclass(frozen=True)
class Ordering:
    """``begin(after) - end(before)`` lies in ``[min_gap, max_gap]``."""

    before: str
    after: str
    min_gap: float = 0.0
    max_gap: float = INF


@dataclass(frozen=True)
class Deadline:
    """``earliest_begin <= begin(activity)`` and ``end(activity) <= latest_end`` (plan time)."""

    activity: str
    latest_end: float = INF
    earliest_begin: float = 0.0


@dataclass(frozen=True)
class Occupancy:
    """Mutually exclusive activities: no two of them overlap in time, whoever does them."""

    activities: tuple[str, ...]


@dataclass(frozen=True)
class AtMostBetween:
    """In ``agent``'s own sequence, at most ``k`` of ``counted`` between consecutive ``boundaries``."""

    agent: str
    counted: tuple[str, ...]
    boundaries: tuple[str, ...]
    k: int


@dataclass(frozen=True)
class EqualPartnersPlan:
    """An Equal Partners plan (see the module docstring).

    Raises
    ------
    InvalidPlan
        On a duplicate name, an unknown agent or activity, an empty interval, a negative bound,
        or an activity nobody may do.
    """

    agents: tuple[Agent, ...]
    activities: tuple[Activity, ...]
    orderings: tuple[Ordering, ...] = ()
    deadlines: tuple[Deadline, ...] = ()
    occupancy: tuple[Occupancy, ...] = ()
    at_most: tuple[AtMostBetween, ...] = ()
    horizon: float = INF
    name: str = "plan"
    _index: Mapping[str, int] = field(init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        agents = [a.name for a in self.agents]
        names = [a.name for a in self.activities]
        if len(set(agents)) != len(agents) or len(set(names)) != len(names):
            raise InvalidPlan("agent and activity names must be unique")
        known_agents, known = set(agents), set(names)
        for act in self.activities:
            if not act.durations:
                raise InvalidPlan(f"nobody may do {act.name}")
            if len(set(act.agents)) != len(act.agents):
                raise InvalidPlan(f"{act.name} lists an agent twice")
            for d in act.durations:
                if d.agent not in known_agents:
                    raise InvalidPlan(f"{act.name} names unknown agent {d.agent}")
                if not 0 <= d.lo <= d.hi:
                    raise InvalidPlan(f"{act.name} by {d.agent}: need 0 <= lo <= hi")
        for o in self.orderings:
            if o.before not in known or o.after not in known:
                raise InvalidPlan(f"ordering {o} names an unknown activity")
            if o.min_gap > o.max_gap:
                raise InvalidPlan(f"ordering {o}: min_gap > max_gap")
        for dl in self.deadlines:
            if dl.activity not in known:
                raise InvalidPlan(f"deadline {dl} names an unknown activity")
        for occ in self.occupancy:
            if not set(occ.activities) <= known:
                raise InvalidPlan(f"occupancy {occ} names an unknown activity")
        for rule in self.at_most:
            if (
                rule.agent not in known_agents
                or not set(rule.counted) | set(rule.boundaries) <= known
            ):
                raise InvalidPlan(f"rule {rule} names an unknown agent or activity")
            if rule.k < 0:
                raise InvalidPlan(f"rule {rule}: k must be >= 0")
        object.__setattr__(self, "_index", {n: i for i, n in enumerate(names)})

    def activity(self, name: str) -> Activity:
        """The activity called ``name``."""
        try:
            return self.activities[self._index[name]]
        except KeyError:
            raise InvalidPlan(f"no activity {name}") from None

    @property
    def humans(self) -> tuple[str, ...]:
        """Names of the human agents."""
        return tuple(a.name for a in self.agents if a.human)

    def to_json(self) -> dict[str, Any]:
        """The plan as a JSON-serializable dict (infinite bounds are ``None``)."""
        return {
            "name": self.name,
            "horizon": _num(self.horizon),
            "agents": [{"name": a.name, "human": a.human} for a in self.agents],
            "activities": [
                {
                    "name": a.name,
                    "durations": [
                        {"agent": d.agent, "lo": d.lo, "hi": _num(d.hi)} for d in a.durations
                    ],
                }
                for a in self.activities
            ],
            "orderings": [
                {
                    "before": o.before,
                    "after": o.after,
                    "min_gap": o.min_gap,
                    "max_gap": _num(o.max_gap),
                }
                for o in self.orderings
            ],
            "deadlines": [
                {
                    "activity": d.activity,
                    "latest_end": _num(d.latest_end),
                    "earliest_begin": d.earliest_begin,
                }
                for d in self.deadlines
            ],
            "occupancy": [list(o.activities) for o in self.occupancy],
            "at_most": [
                {
                    "agent": r.agent,
                    "counted": list(r.counted),
                    "boundaries": list(r.boundaries),
                    "k": r.k,
                }
                for r in self.at_most
            ],
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> EqualPartnersPlan:
        """The plan ``to_json`` wrote.

        Raises
        ------
        InvalidPlan
            If a field is missing or malformed.
        """
        try:
            return cls(
                name=str(data.get("name", "plan")),
                horizon=_val(data.get("horizon"), INF),
                agents=tuple(Agent(a["name"], bool(a.get("human", False))) for a in data["agents"]),
                activities=tuple(
                    Activity(
                        a["name"],
                        tuple(
                            Duration(d["agent"], float(d["lo"]), _val(d["hi"], INF))
                            for d in a["durations"]
                        ),
                    )
                    for a in data["activities"]
                ),
                orderings=tuple(
                    Ordering(
                        o["before"],
                        o["after"],
                        float(o.get("min_gap", 0.0)),
                        _val(o.get("max_gap"), INF),
                    )
                    for o in data.get("orderings", ())
                ),
                deadlines=tuple(
                    Deadline(
                        d["activity"],
                        _val(d.get("latest_end"), INF),
                        float(d.get("earliest_begin", 0.0)),
                    )
                    for d in data.get("deadlines", ())
                ),
                occupancy=tuple(Occupancy(tuple(o)) for o in data.get("occupancy", ())),
                at_most=tuple(
                    AtMostBetween(
                        r["agent"], tuple(r["counted"]), tuple(r["boundaries"]), int(r["k"])
                    )
                    for r in data.get("at_most", ())
                ),
            )
        except (KeyError, TypeError, ValueError) as exc:
            if isinstance(exc, InvalidPlan):
                raise
            raise InvalidPlan(f"malformed plan JSON: {exc!r}") from exc
