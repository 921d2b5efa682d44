"""The Chaski executive (Shah et al. 2011, section 3.3): which activity the robot starts, and when.

Compiled form. ``compile_executive(plan)`` compiles the plan once (``compiled_plan``): the hull
network shared by every assignment and ordering, its minimal network, the per-agent duration
labels with the impossible ones pruned, the occupancy sets and rules as arrays, and a proof that a
complete execution exists. The scheduling policy of an assignment and ordering is that network
with the labels and ordering edges of its choices; the executive materialises only the choices
already made (the events) and searches the rest at decision time, depth first and cheapest first,
so that it never enumerates the component STNs (``tsamardinos_dispatch`` does, for comparison).

A decision, at every update and at every time the executive asked to be called back:

1. Rebuild the partial execution from the plan and the events (``execution.rebuild``: the
   compiled minimal network plus the facts, by two star updates); nothing else is kept between
   calls. Relaxations after overruns are reported as ``replanned``.
2. Candidates for the robot:
   - robot busy: ``end`` its activity now (if its end's window has opened) and ``wait``;
   - robot free: ``begin`` each activity it may do whose begin window holds ``now`` and that is
     *enabled* (no time point that has not happened is forced at or before its begin: the robot
     never begins a part whose bag is still travelling, even with a zero gap), and ``wait``.
   ``wait`` means: the robot begins (or ends) nothing before ``t_wait``, the next time something
   can change without an update (the earliest end of an activity in progress, the opening of a
   begin window; ``now + quantum`` if there is none, or if the robot's own end is already due);
   it is asked to decide again then (``next_decision_at``).
3. For each candidate, a completion search (``completion_search``): is there a completion that
   starts with it (deadlock-freedom; a candidate without one is never chosen), and the smallest
   human idle-time lower bound over those completions. The bound (defined exactly in
   ``completion_search``): in the STN of a completion, for a human and any stretch from the end
   of one of their activities (or from now) to the begin of a later one (or to the end of the
   task), the least length of the stretch minus the most the human can work inside it; the best
   sum over non-overlapping stretches, over the humans. When the search is exact (it finished
   within its budget) the bound never exceeds the human's idle time (not building, not
   retrieving, task unfinished) from now on, whatever the durations; a search cut short
   (``exact: false``) may report more than the true minimum.
4. Choose the feasible candidate with the smallest bound. Ties go to acting over waiting (a robot
   that can help without cost helps), then to the begin whose activity serves the activity ordered
   after it whose other prerequisites are furthest along (fewest of them not begun: the bag for
   the structure the human is building before the bag for one not begun), then to one the robot
   is sure to end in time: at its upper duration bound, no later than that successor can begin in
   the candidate's best completion (the bound is optimistic about every duration, the robot's
   own included; among equal bounds the robot takes what its own slowness cannot make the human
   wait for, and leaves what is needed sooner to a faster teammate), then to the one whose
   successor begins earliest in the candidate's best completion, then to plan order.

Properties. Correct: the robot only begins an activity whose begin window holds ``now`` and ends
one inside its duration interval in the network of the events, and every chosen step keeps a
completion that satisfies the plan. Deadlock-free: every step the robot takes has a completion
(the human may still make completion impossible, e.g. by overrunning a deadline; the executive
then says so and relaxes what was overrun). Least-commitment: a decision fixes only what happens
at ``now``; the witness completion is an explanation, not a commitment, and is discarded.

Equal Partners assumption (section 3): each teammate acts so that the plan can still be completed.
The executive guarantees it for the robot's steps; a human step that closes every way out is the
human's, and later decisions say ``completable: false``.

Latency: the rebuild is two star updates of the compiled minimal network, O(G n^2), when nothing
overran (Floyd-Warshall otherwise); then one search per candidate of at most ``budget`` nodes
(300 by default; a search cut short reports ``exact: false``), each node one O(n^2) min-plus
update written into a matrix reused per depth. On the paper's plan the first leaf of each search
already has the smallest bound in practice, so a decision costs a few milliseconds. On generated
plans of 50 to 200 activities the searches run out of their budget, so a decision costs about
``candidates x budget`` node updates (about 0.3 s at 50 activities, 1-5 s at 200 on a busy
2-core machine). The speed-up kept every answer: ``tests/unit/planning/test_recorded_decisions``
replays runs recorded before it. Cutting that cost further means changing what is searched
(e.g. sharing the incumbent bound across candidates), which changes the explanations.

Robot durations: the robot ends an activity as soon as its window allows (``wait`` until its
earliest end, then ``end``), because a later end can only delay what depends on it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from teamstudy.planning.compiled_plan import (
    START,
    CompiledPlan,
    begin_point,
    compile_plan,
    end_point,
    rule_counts_after,
)
from teamstudy.planning.completion_search import Completion, add_edges, search_completion
from teamstudy.planning.errors import IllegalUpdate, PlanningError
from teamstudy.planning.execution import Event, ExecutionState, rebuild
from teamstudy.planning.plan import EqualPartnersPlan
from teamstudy.planning.stn import INF, TOLERANCE, json_number

__all__ = [
    "Candidate",
    "ChaskiExecutive",
    "CommandCheck",
    "Decision",
    "Unschedulable",
    "choose",
    "compile_executive",
    "legal_begins",
]


class Unschedulable(PlanningError):
    """No complete execution of the plan exists, or none was found within the search budget (the
    message says which)."""


@dataclass(frozen=True)
class Candidate:
    """One option of a decision, with its idle-time lower bound (``inf`` if it has no completion)."""

    action: Literal["begin", "end", "wait"]
    activity: str | None
    idle_bound: float
    feasible: bool
    exact: bool
    urgency: tuple[float, float, float] = (INF, INF, INF)
    nodes: int = 0
    until: float | None = None

    @classmethod
    def from_search(
        cls,
        action: Literal["begin", "end", "wait"],
        activity: str | None,
        found: Completion,
        *,
        urgency: tuple[float, float, float] = (INF, INF, INF),
        until: float | None = None,
    ) -> Candidate:
        """The candidate with what its completion search found."""
        return cls(
            action,
            activity,
            found.idle_bound,
            found.feasible,
            found.exact,
            urgency,
            found.nodes,
            until,
        )

    def to_json(self) -> dict[str, Any]:
        """The candidate as a JSON-serializable dict (``until``: the end of a ``wait``)."""
        return {
            "action": self.action,
            "activity": self.activity,
            "until": json_number(self.until),
            "idle_bound": json_number(self.idle_bound),
            "feasible": self.feasible,
            "exact": self.exact,
        }


@dataclass(frozen=True)
class Decision:
    """What the robot does at ``t``, why, and when it must decide next.

    Attributes
    ----------
    action : {"begin", "end", "wait"}
    activity : str or None
    next_decision_at : float or None
        Call ``decide`` again at this time at the latest (``None``: only a new update can give the
        robot something to do). After ``begin`` or ``end``, record the event and decide again.
    candidates : tuple of Candidate
    choice : int
        Index of the chosen candidate.
    replanned : tuple of dict
        Bounds relaxed because the events overran them.
    """

    t: float
    agent: str
    action: Literal["begin", "end", "wait"]
    activity: str | None
    next_decision_at: float | None
    candidates: tuple[Candidate, ...]
    choice: int
    replanned: tuple[dict[str, Any], ...] = ()
    completable: bool = True

    def event(self) -> Event | None:
        """The event this decision makes (``None`` for ``wait``)."""
        if self.action == "wait" or self.activity is None:
            return None
        return Event(self.t, self.agent, self.activity, self.action)

    def to_json(self) -> dict[str, Any]:
        """The decision and its explanation as a JSON-serializable dict."""
        return {
            "t": self.t,
            "agent": self.agent,
            "action": self.action,
            "activity": self.activity,
            "next_decision_at": json_number(self.next_decision_at),
            "candidates": [c.to_json() for c in self.candidates],
            "choice": self.choice,
            "replanned": list(self.replanned),
            "completable": self.completable,
        }


def choose(
    compiled: CompiledPlan,
    robot: str,
    now: float,
    cands: list[Candidate],
    wake: float,
    replanned: tuple[dict[str, Any], ...] = (),
) -> Decision:
    """The decision among ``cands`` (the last is ``wait``), by the module docstring's rule.

    The feasible candidate with the smallest bound; ties to acting over waiting, then to the
    smallest urgency, then to plan order. With no feasible candidate the robot waits and the
    decision says the execution is not ``completable``.
    """
    order = {name: i for i, name in enumerate(compiled.activities)}
    feasible = [i for i, cand in enumerate(cands) if cand.feasible]
    choice = len(cands) - 1
    if feasible:
        choice = min(
            feasible,
            key=lambda i: (
                round(cands[i].idle_bound, 9),
                cands[i].action == "wait",
                cands[i].urgency,
                order.get(cands[i].activity or "", len(order)),
            ),
        )
    chosen = cands[choice]
    next_at: float | None
    if chosen.action == "begin":
        a = compiled.activity_index(chosen.activity or "")
        next_at = now + float(compiled.lo[a, compiled.agent_index(robot)])
    elif chosen.action == "end":
        next_at = now
    else:
        next_at = None if math.isinf(wake) else wake
    return Decision(
        t=now,
        agent=robot,
        action=chosen.action,
        activity=chosen.activity,
        next_decision_at=next_at,
        candidates=tuple(cands),
        choice=choice,
        replanned=replanned,
        completable=bool(feasible),
    )


@dataclass(frozen=True)
class CommandCheck:
    """Whether a commanded robot activity may begin now, and why not."""

    allowed: bool
    reason: str


def _begin_is_live(state: ExecutionState, agent: int, activity: int) -> bool:
    """``agent`` may begin ``activity`` at ``now``: its window holds ``now`` and it is *enabled*.

    Enabled (as in dispatch): no time point that has not happened is forced at or before the
    begin (``D[begin, p] <= 0``). Beginning now would otherwise force that point to happen now too,
    and another agent's end is not the robot's to force. A point forced *simultaneous* with the
    begin (``D[p, begin] <= 0`` too, e.g. a ``[0, 0]`` gap) does not block it unless its activity
    must end before this one begins (a predecessor, transitively): simultaneity is not precedence,
    and of two points at the same instant one has to be executed first.
    """
    c = state.compiled
    if not c.eligible[activity, agent]:
        return False
    b = begin_point(activity)
    lo, hi = state.window(b)
    if not lo <= state.now + TOLERANCE <= hi + 2 * TOLERANCE:
        return False
    pending = state.pending_points
    pending = pending[(pending != b) & (pending != end_point(activity))]
    d = state.network
    forced = pending[d[b, pending] <= TOLERANCE]
    if not len(forced):
        return True
    before = c.required_before(activity)
    for p in forced.tolist():
        if d[p, b] > TOLERANCE or (p - 1) // 2 in before:
            return False
    return True


def legal_begins(
    state: ExecutionState, agent: str, *, completable: bool = False, budget: int = 2000
) -> list[str]:
    """Activities ``agent`` may begin at ``state.now``.

    Parameters
    ----------
    completable : bool
        Also require that a completion exists afterwards (what a cooperative teammate checks).

    Returns
    -------
    list of str
        In plan order. Empty while the agent is busy.
    """
    c = state.compiled
    g = c.agent_index(agent)
    if state.in_progress(g) >= 0:
        return []
    out = []
    for a in map(int, state.unbegun):
        if not _begin_is_live(state, g, a) or not _first_step_ok(state, g, a):
            continue
        if (
            completable
            and not search_completion(state, first=(g, a), minimize=False, budget=budget).feasible
        ):
            continue
        out.append(c.activities[a])
    return out


def _first_step_ok(state: ExecutionState, g: int, a: int) -> bool:
    """The begin alone is consistent with the network, the occupancy sets and the rules."""
    c = state.compiled
    if rule_counts_after(c.rules, state.rule_counts, g, a) is None:
        return False
    for occ in c.occupancy:
        if a in occ and any(state.agent_of[o] >= 0 and math.isnan(state.ended_at[o]) for o in occ):
            return False
    b, e = begin_point(a), end_point(a)
    edges = [
        (START, b, state.now),
        (b, START, -state.now),
        (b, e, float(c.hi[a, g])),
        (e, b, -float(c.lo[a, g])),
    ]
    return add_edges(state.network, edges) is not None


@dataclass(frozen=True)
class ChaskiExecutive:
    """The executive over a compiled plan (see the module docstring).

    Parameters
    ----------
    compiled : CompiledPlan
    quantum : float
        Longest a ``wait`` lasts before the robot decides again (plan time units).
    budget : int
        Search nodes per candidate.
    """

    compiled: CompiledPlan
    quantum: float = 1.0
    budget: int = 300
    _succ: tuple[tuple[int, ...], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        c = self.compiled
        succ: list[list[int]] = [[] for _ in range(c.n_activities)]
        for o in c.plan.orderings:
            succ[c.activity_index(o.before)].append(c.activity_index(o.after))
        object.__setattr__(self, "_succ", tuple(tuple(s) for s in succ))

    def state(self, events: Iterable[Event], now: float) -> ExecutionState:
        """The partial execution after ``events`` at ``now`` (``execution.rebuild``)."""
        return rebuild(self.compiled, events, now)

    def _urgency(self, state: ExecutionState, r: int, a: int, found: Completion) -> tuple[float, float, float]:
        """How soon what ``a`` enables is wanted, and whether robot ``r`` is sure to deliver it in
        time: the least, over the activities ``b`` ordered after ``a``, of (the number of ``b``'s
        other predecessors nobody has begun; 0 if ``r`` beginning ``a`` now and taking its upper
        bound ends it no later than ``b``'s earliest begin in the candidate's witness, else 1;
        that earliest begin). See rule 4 of the module docstring."""
        if found.network is None or not self._succ[a]:
            return (INF, INF, INF)
        preds = self.compiled.predecessors
        latest_end = state.now + float(self.compiled.hi[a, r])

        def urgency_for(b: int) -> tuple[float, float, float]:
            wanted = float(-found.network[begin_point(b), START])
            return (float(sum(1 for p in preds[b] if p != a and state.agent_of[p] < 0)),
                    0.0 if latest_end <= wanted + TOLERANCE else 1.0, wanted)

        return min(urgency_for(b) for b in self._succ[a])

    def _wake_time(self, state: ExecutionState, r: int) -> float:
        """The next time something can change without an update, else ``now + quantum``."""
        now = state.now
        times = []
        for g in range(len(self.compiled.agents)):
            x = state.in_progress(g)
            if x >= 0:
                lo = state.window(end_point(x))[0]
                if lo > now + TOLERANCE:
                    times.append(lo)
        for a in state.unbegun:
            if self.compiled.eligible[a, r]:
                lo = state.window(begin_point(a))[0]
                if lo > now + TOLERANCE:
                    times.append(lo)
        return min(times) if times else now + self.quantum

    def decide(self, events: Sequence[Event], now: float, robot: str) -> Decision:
        """Decide what ``robot`` does at ``now`` after ``events``.

        Parameters
        ----------
        events : sequence of Event
            Every update so far, in time order (the robot's own included).
        now : float
            Plan time.
        robot : str
            The agent this executive controls.

        Returns
        -------
        Decision
            With every candidate's idle-time bound; ``completable`` is ``False`` if no candidate has
            a completion (then the robot waits).

        Raises
        ------
        IllegalUpdate
            If the events break the plan.

        Notes
        -----
        ``execution.rebuild`` (O(G n^2) without overruns) over the n = 2A + 2 time points, then
        one bounded search per candidate (O(budget n^2) each).
        """
        state = self.state(events, now)
        c = self.compiled
        r = c.agent_index(robot)
        if c.human[r]:
            raise PlanningError(f"{robot} is human: the executive decides only for a robot")
        x = state.in_progress(r)
        cands: list[Candidate] = []
        wake = self._wake_time(state, r)
        if x >= 0:
            e = end_point(x)
            lo_e, hi_e = state.window(e)
            if lo_e <= now + TOLERANCE:
                pin = [(START, e, now), (e, START, -now)]
                found = search_completion(state, edges=pin, budget=self.budget)
                cands.append(Candidate.from_search("end", c.activities[x], found))
                wake = now + self.quantum
                if hi_e > now + TOLERANCE:
                    wake = min(wake, hi_e)
            else:
                wake = lo_e
            found = search_completion(state, edges=[(e, START, -wake)], budget=self.budget)
            cands.append(Candidate.from_search("wait", None, found, until=wake))
        else:
            for a in map(int, state.unbegun):
                if not _begin_is_live(state, r, a):
                    continue
                found = search_completion(state, first=(r, a), budget=self.budget)
                urgency = self._urgency(state, r, a, found)
                cands.append(
                    Candidate.from_search("begin", c.activities[a], found, urgency=urgency)
                )
            found = search_completion(state, not_before={r: wake}, budget=self.budget)
            cands.append(Candidate.from_search("wait", None, found, until=wake))
            if not any(c.eligible[a, r] for a in state.unbegun):
                wake = INF
        return choose(c, robot, now, cands, wake, state.relaxed)

    def check_command(
        self, events: Sequence[Event], now: float, robot: str, activity: str
    ) -> CommandCheck:
        """May ``robot`` begin ``activity`` now, as commanded (the explicit-command baseline)?

        Returns
        -------
        CommandCheck
            ``allowed`` iff the robot is free, may do it, it is enabled and its begin window holds
            ``now``, the rules allow it, and a completion exists afterwards.
        """
        c = self.compiled
        try:
            state = self.state(events, now)
        except IllegalUpdate as exc:
            return CommandCheck(False, str(exc))
        r, a = c.agent_index(robot), c.activity_index(activity)
        if state.in_progress(r) >= 0:
            return CommandCheck(False, f"{robot} is doing {c.activities[state.in_progress(r)]}")
        if state.agent_of[a] >= 0:
            return CommandCheck(False, f"{activity} was already begun")
        if not c.eligible[a, r]:
            return CommandCheck(False, f"{robot} may not do {activity}")
        if not _begin_is_live(state, r, a) or not _first_step_ok(state, r, a):
            return CommandCheck(
                False, f"{activity} cannot begin now (its window, an ordering or a rule)"
            )
        found = search_completion(state, first=(r, a), minimize=False, budget=self.budget)
        if not found.feasible:
            return CommandCheck(
                False, f"no way to finish the plan if {robot} begins {activity} now"
            )
        return CommandCheck(True, "allowed")


def compile_executive(
    plan: EqualPartnersPlan, *, quantum: float = 1.0, budget: int = 300
) -> ChaskiExecutive:
    """Compile ``plan`` once for the executive.

    Raises
    ------
    InconsistentNetwork
        If the plan's temporal constraints contradict each other.
    Unschedulable
        If no complete execution exists (or none was found within ``budget`` nodes).

    Notes
    -----
    ``compile_plan`` plus one feasibility search from the empty execution.
    """
    compiled = compile_plan(plan)
    start = rebuild(compiled, [], 0.0)
    found = search_completion(start, minimize=False, budget=max(budget, 10_000))
    if not found.feasible:
        if found.exact:
            raise Unschedulable(f"{plan.name}: no complete execution exists")
        raise Unschedulable(
            f"{plan.name}: no complete execution found within {found.nodes} search nodes "
            "(the budget ran out; one may still exist)"
        )
    return ChaskiExecutive(compiled, quantum=quantum, budget=budget)
