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

from teamstudy.planning.errors import CyclicOrdering, InvalidPlan, MalformedPlanJSON
from teamstudy.planning.stn import json_number

__all__ = [
    "MAX_SECONDS",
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
# The largest magnitude of a bound, in seconds (about 11.6 days). Decisions compare path sums
# against the absolute tolerance stn.TOLERANCE = 1e-9; one unit in the last place of 1e6 is
# 1.2e-10, so larger numbers would make that tolerance meaningless (and 1e308 overflows a sum).
MAX_SECONDS = 1e6


def _check_name(name: object, what: str) -> None:
    if not isinstance(name, str):
        raise InvalidPlan(f"{what} must be a string, not {name!r}")


def _check_names(names: object, what: str) -> None:
    if not isinstance(names, tuple) or not all(isinstance(n, str) for n in names):
        raise InvalidPlan(f"{what} must be a tuple of activity names, not {names!r}")


def _check_bound(x: object, where: str, *, upper: bool, at_least: float = -INF) -> None:
    """Refuse a non-number, NaN, an infinity other than an upper bound's ``inf``, a magnitude
    above ``MAX_SECONDS``, or a value below ``at_least``."""
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InvalidPlan(f"{where} must be a number, not {x!r}")
    if math.isnan(x):
        raise InvalidPlan(f"{where} is NaN")
    if upper and x == INF:
        return
    if math.isinf(x):
        raise InvalidPlan(f"{where} is {x}: only an upper bound may be infinite (null in JSON)")
    if abs(x) > MAX_SECONDS:
        raise InvalidPlan(f"{where} = {x:g} exceeds MAX_SECONDS = {MAX_SECONDS:g}")
    if x < at_least:
        raise InvalidPlan(f"{where} = {x:g} must be >= {at_least:g}")


def _predecessor_cycle(names: list[str], orderings: tuple[Ordering, ...]) -> tuple[str, ...] | None:
    """One cycle of the relation ``before -> after`` of ``orderings`` (those with ``min_gap >= 0``),
    or None.

    Notes
    -----
    Iterative depth-first search, O(A + O).
    """
    succ: dict[str, list[str]] = {n: [] for n in names}
    for o in orderings:
        if o.min_gap >= 0:
            succ[o.before].append(o.after)
    colour = dict.fromkeys(names, 0)  # 0 unvisited, 1 on the stack, 2 done
    for root in names:
        if colour[root]:
            continue
        path, stack = [root], [iter(succ[root])]
        colour[root] = 1
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                colour[path.pop()] = 2
                stack.pop()
            elif colour[nxt] == 1:
                return tuple(path[path.index(nxt):])
            elif colour[nxt] == 0:
                colour[nxt] = 1
                path.append(nxt)
                stack.append(iter(succ[nxt]))
    return None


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

    Numbers. Every bound is a real number of seconds of magnitude at most ``MAX_SECONDS``; NaN
    is refused everywhere. Upper bounds (``hi``, ``max_gap``, ``latest_end``, ``horizon``) may
    also be ``inf`` (no bound); lower bounds (``lo``, ``min_gap``, ``earliest_begin``) must be
    finite. Durations and ``earliest_begin`` are ``>= 0``; ``latest_end`` and ``horizon`` are
    ``>= 0`` (a plan time is never negative). ``min_gap`` may be negative (overlap allowed).
    ``k`` is an ``int``, ``human`` a ``bool``, names are strings and name lists are tuples.

    Orderings. The predecessor relation (``before`` precedes ``after`` when ``min_gap >= 0``;
    the one ``CompiledPlan.predecessors`` uses) must be acyclic. A cycle on which some activity
    must take time (every agent's ``lo > 0``) or some ``min_gap > 0`` is a positive cycle of
    lower bounds: compiling the plan refuses it with ``InconsistentNetwork``, which names the
    cycle's time points (choice: the plan is not refused earlier, so that ``compile_plan``
    stays the one place a contradiction of the bounds is named). A cycle whose lower bounds
    all may be 0 is consistent as a network but nobody could ever begin its first activity:
    the plan refuses it here with ``CyclicOrdering``.

    Raises
    ------
    InvalidPlan
        On a duplicate name, an unknown agent or activity, an empty interval, a negative bound,
        a NaN, an infinite lower bound, a number above ``MAX_SECONDS``, a value of the wrong
        type, or an activity nobody may do; the message names the offending field.
    CyclicOrdering
        If the predecessor relation has a cycle whose lower bounds may all be 0; ``.cycle``
        names its activities.

    Notes
    -----
    Validation is O(A + O + R) for A activities, O orderings and R rules, plus O(A + O) for the
    cycle search.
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
        for a in self.agents:
            _check_name(a.name, "agent name")
            if not isinstance(a.human, bool):
                raise InvalidPlan(f"agent {a.name}: human must be a bool, not {a.human!r}")
        for act in self.activities:
            _check_name(act.name, "activity name")
        agents = [a.name for a in self.agents]
        names = [a.name for a in self.activities]
        if len(set(agents)) != len(agents) or len(set(names)) != len(names):
            raise InvalidPlan("agent and activity names must be unique")
        known_agents, known = set(agents), set(names)
        _check_bound(self.horizon, "horizon", upper=True, at_least=0.0)
        for act in self.activities:
            if not act.durations:
                raise InvalidPlan(f"nobody may do {act.name}")
            if len(set(act.agents)) != len(act.agents):
                raise InvalidPlan(f"{act.name} lists an agent twice")
            for d in act.durations:
                if d.agent not in known_agents:
                    raise InvalidPlan(f"{act.name} names unknown agent {d.agent}")
                where = f"activity {act.name} by {d.agent}"
                _check_bound(d.lo, f"{where}: lo", upper=False, at_least=0.0)
                _check_bound(d.hi, f"{where}: hi", upper=True, at_least=0.0)
                if not d.lo <= d.hi:
                    raise InvalidPlan(f"{where}: need 0 <= lo <= hi")
        for o in self.orderings:
            if o.before not in known or o.after not in known:
                raise InvalidPlan(f"ordering {o} names an unknown activity")
            _check_bound(o.min_gap, f"ordering {o.before}->{o.after}: min_gap", upper=False)
            _check_bound(o.max_gap, f"ordering {o.before}->{o.after}: max_gap", upper=True)
            if o.min_gap > o.max_gap:
                raise InvalidPlan(f"ordering {o}: min_gap > max_gap")
        for dl in self.deadlines:
            if dl.activity not in known:
                raise InvalidPlan(f"deadline {dl} names an unknown activity")
            where = f"deadline of {dl.activity}"
            _check_bound(dl.latest_end, f"{where}: latest_end", upper=True, at_least=0.0)
            _check_bound(dl.earliest_begin, f"{where}: earliest_begin", upper=False, at_least=0.0)
        for occ in self.occupancy:
            _check_names(occ.activities, f"occupancy {occ}")
            if not set(occ.activities) <= known:
                raise InvalidPlan(f"occupancy {occ} names an unknown activity")
        for rule in self.at_most:
            _check_names(rule.counted, f"rule {rule}: counted")
            _check_names(rule.boundaries, f"rule {rule}: boundaries")
            if (
                rule.agent not in known_agents
                or not set(rule.counted) | set(rule.boundaries) <= known
            ):
                raise InvalidPlan(f"rule {rule} names an unknown agent or activity")
            if isinstance(rule.k, bool) or not isinstance(rule.k, int):
                raise InvalidPlan(f"rule {rule}: k must be an int, not {rule.k!r}")
            if rule.k < 0:
                raise InvalidPlan(f"rule {rule}: k must be >= 0")
        may_be_instant = {a.name for a in self.activities if min(d.lo for d in a.durations) == 0}
        cycle = _predecessor_cycle(
            names,
            tuple(o for o in self.orderings if o.min_gap == 0 and o.before in may_be_instant),
        )
        if cycle is not None:
            raise CyclicOrdering(cycle)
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
            "horizon": json_number(self.horizon),
            "agents": [{"name": a.name, "human": a.human} for a in self.agents],
            "activities": [
                {
                    "name": a.name,
                    "durations": [
                        {"agent": d.agent, "lo": d.lo, "hi": json_number(d.hi)} for d in a.durations
                    ],
                }
                for a in self.activities
            ],
            "orderings": [
                {
                    "before": o.before,
                    "after": o.after,
                    "min_gap": o.min_gap,
                    "max_gap": json_number(o.max_gap),
                }
                for o in self.orderings
            ],
            "deadlines": [
                {
                    "activity": d.activity,
                    "latest_end": json_number(d.latest_end),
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
        """The plan ``to_json`` wrote, read strictly.

        Every field must have its JSON type: names are strings, ``human`` is ``true``/``false``
        (not ``"false"``), ``k`` is an integer (not ``0.9``), bounds are numbers (not strings,
        not booleans; ``null`` for an infinite upper bound), lists are lists (an occupancy set
        ``"AB"`` is not ``["A", "B"]``), and no object has a field ``to_json`` does not write (a
        misspelt ``max_gp`` would otherwise drop a constraint). The numeric rules are the
        plan's own (see ``EqualPartnersPlan``): NaN, infinities other than ``null`` upper
        bounds, and magnitudes above ``MAX_SECONDS`` are refused.

        Raises
        ------
        MalformedPlanJSON
            If a field is missing, has the wrong type or an unknown name; ``.where`` is its path
            in the document, e.g. ``activities[0].durations[1].lo``.
        CyclicOrdering
            If the orderings' predecessor relation has a cycle of zero lower bounds.
        InvalidPlan
            For every other rule of the plan (unknown names, empty intervals, NaN, ...).

        Notes
        -----
        O(size of the document).
        """
        doc = _Reader(data, "plan").only(
            "name", "horizon", "agents", "activities", "orderings", "deadlines", "occupancy",
            "at_most",
        )
        agents = [
            Agent(a.string("name"), a.boolean("human", default=False))
            for a in doc.items("agents", fields=("name", "human"))
        ]
        activities = [
            Activity(
                a.string("name"),
                tuple(
                    Duration(d.string("agent"), d.number("lo"), d.upper("hi"))
                    for d in a.items("durations", fields=("agent", "lo", "hi"))
                ),
            )
            for a in doc.items("activities", fields=("name", "durations"))
        ]
        fields: tuple[str, ...] = ("before", "after", "min_gap", "max_gap")
        orderings = [
            Ordering(o.string("before"), o.string("after"), o.number("min_gap", default=0.0),
                     o.upper("max_gap", default=None))
            for o in doc.items("orderings", optional=True, fields=fields)
        ]
        fields = ("activity", "latest_end", "earliest_begin")
        deadlines = [
            Deadline(d.string("activity"), d.upper("latest_end", default=None),
                     d.number("earliest_begin", default=0.0))
            for d in doc.items("deadlines", optional=True, fields=fields)
        ]
        occupancy = [Occupancy(o.strings()) for o in doc.items("occupancy", optional=True)]
        fields = ("agent", "counted", "boundaries", "k")
        at_most = [
            AtMostBetween(r.string("agent"), r.field("counted").strings(),
                          r.field("boundaries").strings(), r.integer("k"))
            for r in doc.items("at_most", optional=True, fields=fields)
        ]
        return cls(
            name=doc.string("name", default="plan"),
            horizon=doc.upper("horizon", default=None),
            agents=tuple(agents),
            activities=tuple(activities),
            orderings=tuple(orderings),
            deadlines=tuple(deadlines),
            occupancy=tuple(occupancy),
            at_most=tuple(at_most),
        )


_MISSING = object()


class _Reader:
    """One value of a plan document and its path there, with typed, located accessors."""

    def __init__(self, value: Any, where: str) -> None:
        self.value = value
        self.where = where

    def _fail(self, reason: str, where: str | None = None) -> MalformedPlanJSON:
        return MalformedPlanJSON(where or self.where, reason)

    def _object(self) -> Mapping[str, Any]:
        if not isinstance(self.value, Mapping):
            raise self._fail(f"must be an object, not {_kind(self.value)}")
        return self.value

    def only(self, *keys: str) -> _Reader:
        """This reader, after refusing a field outside ``keys``."""
        extra = sorted(set(self._object()) - set(keys), key=str)
        if extra:
            raise self._fail(f"unknown field {extra[0]!r} (known: {', '.join(keys)})")
        return self

    def field(self, key: str, default: Any = _MISSING) -> _Reader:
        """The reader of field ``key``; ``default`` when it is absent (else an error)."""
        obj = self._object()
        if key not in obj:
            if default is _MISSING:
                raise self._fail("is missing", f"{self.where}.{key}")
            return _Reader(default, f"{self.where}.{key}")
        return _Reader(obj[key], f"{self.where}.{key}")

    def items(
        self, key: str, *, optional: bool = False, fields: tuple[str, ...] | None = None
    ) -> list[_Reader]:
        """The elements of the list in field ``key`` (absent = empty when ``optional``); with
        ``fields``, each must be an object with no other field."""
        lst = self.field(key, [] if optional else _MISSING)
        if not isinstance(lst.value, list):
            raise lst._fail(f"must be a list, not {_kind(lst.value)}")
        items = [_Reader(v, f"{lst.where}[{i}]") for i, v in enumerate(lst.value)]
        return items if fields is None else [item.only(*fields) for item in items]

    def strings(self) -> tuple[str, ...]:
        """This value as a list of names."""
        if not isinstance(self.value, list):
            raise self._fail(f"must be a list of names, not {_kind(self.value)}")
        for i, v in enumerate(self.value):
            if not isinstance(v, str):
                raise self._fail(f"must be a name (a string), not {_kind(v)}", f"{self.where}[{i}]")
        return tuple(self.value)

    def string(self, key: str, default: Any = _MISSING) -> str:
        """Field ``key`` as a name."""
        f = self.field(key, default)
        if not isinstance(f.value, str):
            raise f._fail(f"must be a string, not {_kind(f.value)}")
        return f.value

    def boolean(self, key: str, default: Any = _MISSING) -> bool:
        """Field ``key`` as ``true`` or ``false``."""
        f = self.field(key, default)
        if not isinstance(f.value, bool):
            raise f._fail(f"must be true or false, not {_kind(f.value)}")
        return f.value

    def integer(self, key: str) -> int:
        """Field ``key`` as a JSON integer (``1.0`` and ``0.9`` are refused alike)."""
        f = self.field(key)
        if isinstance(f.value, bool) or not isinstance(f.value, int):
            raise f._fail(f"must be an integer, not {_kind(f.value)}")
        return f.value

    def number(self, key: str, default: Any = _MISSING) -> float:
        """Field ``key`` as a finite number of magnitude <= ``MAX_SECONDS`` (the plan's other
        range rules, such as ``lo >= 0``, are checked by the dataclasses)."""
        f = self.field(key, default)
        if isinstance(f.value, bool) or not isinstance(f.value, (int, float)):
            raise f._fail(f"must be a number, not {_kind(f.value)}")
        try:
            x = float(f.value)
        except OverflowError:  # an integer beyond float range
            raise f._fail(f"exceeds MAX_SECONDS = {MAX_SECONDS:g}") from None
        if math.isnan(x) or math.isinf(x):  # Python's json reads NaN and Infinity
            raise f._fail(f"must be a finite number (null for no upper bound), not {x}")
        if abs(x) > MAX_SECONDS:
            raise f._fail(f"= {x:g} exceeds MAX_SECONDS = {MAX_SECONDS:g}")
        return x

    def upper(self, key: str, default: Any = _MISSING) -> float:
        """Field ``key`` as an upper bound: a number, or ``null`` for infinity."""
        f = self.field(key, default)
        return INF if f.value is None else self.number(key, default)


def _kind(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, str):
        return f"the string {value[:20]!r}"
    return {bool: "a boolean", int: "an integer", float: "a number", list: "a list",
            dict: "an object"}.get(type(value), type(value).__name__)
