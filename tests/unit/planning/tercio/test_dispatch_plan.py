"""The schedule as dispatched during a trial, and re-sequencing it (planning/tercio/dispatch_plan.py),
on a hand-made two-kit problem."""

from __future__ import annotations

import pytest

from teamstudy.planning.dispatchable import minimal_dispatchable_network
from teamstudy.planning.tercio import Duration, Precedence, Station, Task, TercioProblem
from teamstudy.planning.tercio.dispatch_plan import DispatchPlan, resequence


def _problem() -> TercioProblem:
    # One worker w does everything: fetch 5 s [4, 6], build 3 s [2, 4]; D = 20 s; one station;
    # kit 1 built before kit 2 is fetched.
    durations = tuple(Duration("w", f"t{i}.{k}", e, lo, hi) for i in (1, 2)
                      for k, (e, lo, hi) in (("fetch", (5, 4, 6)), ("build", (3, 2, 4))))
    return TercioProblem(agents=("w",), tasks=(Task("t1", 20.0), Task("t2", 20.0)), durations=durations,
                         stations=(Station("s", ("t1", "t2")),), precedences=(Precedence("t1.build", "t2.fetch"),))


def _chain(problem: TercioProblem) -> DispatchPlan:
    order = ("t1.fetch", "t1.build", "t2.fetch", "t2.build")
    return DispatchPlan(problem, ("w",) * 4, (0.0, 5.0, 8.0, 13.0), (5.0, 8.0, 13.0, 16.0), (order,),
                        (("t1.fetch", "t2.fetch"),))


def test_a_late_build_is_resequenced_with_its_upper_bound_dropped() -> None:
    p = _problem()
    # t1.fetch took 0-5 s; t1.build began at 5 s and runs at 20 s, past its upper bound (9 s).
    new = resequence(_chain(p), done={"t1.fetch": (0.0, 5.0)}, running={"t1.build": 5.0}, now=20.0)
    assert new.agent_of == ("w",) * 4
    assert new.open_upper == ("t1.build",)
    assert dict(new.fixed) == {"t1.fetch:start": 0.0, "t1.fetch:finish": 5.0, "t1.build:start": 5.0}
    # t1.build is expected to end now (20 s); t2 follows: fetch 20-25, build 25-28.
    assert new.start == (0.0, 5.0, 20.0, 25.0) and new.finish == (5.0, 20.0, 25.0, 28.0)
    # Kit 1: 20 - 0 = 20 s is not within D less the ms margin: its deadline is dropped; kit 2's kept.
    assert new.dropped_deadlines == ("t1",)
    assert new.not_before == 20.0
    net = minimal_dispatchable_network(new.stn(unit=1000.0))   # consistent, in whole ms
    i = net.points.index
    assert -net.apsp[i("t2.fetch:start"), i("origin")] == 20_000.0      # no earlier than now
    assert DispatchPlan.from_json(p, new.to_json()) == new


def test_the_network_of_a_plan_keeps_facts_and_rounds_to_whole_ms() -> None:
    p = _problem()
    plan = DispatchPlan(p, ("w",) * 4, (0.0, 5.0, 8.0, 13.0), (5.0, 8.0, 13.0, 16.0),
                        (("t1.fetch", "t1.build", "t2.fetch", "t2.build"),), (("t1.fetch", "t2.fetch"),),
                        not_before=0.0, fixed=(("t1.fetch:start", 0.0), ("t1.fetch:finish", 3.5)))
    stn = plan.stn(unit=1000.0)
    cons = {(c.source, c.target): (c.lo, c.hi) for c in stn.constraints}
    # A fact faster than its lower bound (3.5 s < 4 s) is kept: no constraint between two facts.
    assert ("t1.fetch:start", "t1.fetch:finish") not in cons
    assert cons[("origin", "t1.fetch:finish")] == (3500.0, 3500.0)
    assert cons[("t1.build:start", "t1.build:finish")] == (2000.0, 4000.0)
    assert cons[("t1.fetch:start", "t1.build:finish")] == (0.0, 20_000.0)   # D
    assert cons[("t1.build:finish", "t2.fetch:start")] == (0.0, float("inf"))  # eq. 11 (and the order)
