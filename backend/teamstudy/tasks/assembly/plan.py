"""The Equal Partners plan of an assembly trial (the paper's section 3.1), compiled from the task.

The plan is what a teammate reasons on and what the export keeps (the configuration snapshot's
``compiled.assembly_plans``), so that every robot activity can be checked from the export alone:

- ``activities``: each activity, with the agents that may do it and each one's scaled bounds in
  ms (eq. 2: the agent decides the interval);
- ``orderings``: ``{"before": a, "after": b}`` means a's end comes no later than b's begin
  (bottom-up building, the bags a part needs, rule 4);
- ``occupancy``: per agent, the activities that may not overlap in time (rules 1 and 3);
- ``human_fetch_gaps``: rule 2 as we read it (see rules.py);
- ``one_structure_at_a_time``: the reading of rule 2 that makes "between structures" a time.

This is our own JSON form (``format: assembly-plan-v1``); it moves to the planning layer's plan
JSON when that lands, and this module is the one place that builds it.

Notes
-----
Linear in the number of activities.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

from teamstudy.planning.plan import Activity, Agent, AtMostBetween, Duration, EqualPartnersPlan, Ordering

from teamstudy.tasks.assembly.rules import AssemblySpec, activity_agents, goal_structures

__all__ = ["PLAN_FORMAT", "AssemblyPlan", "compile_plan", "equal_partners_plan", "plan_goals"]

PLAN_FORMAT = "assembly-plan-v1"


@dataclass(frozen=True)
class AssemblyPlan:
    """One trial's plan: the task and the goal (``all`` or one structure's name)."""

    spec: AssemblySpec
    goal: str

    @property
    def activities(self) -> tuple[str, ...]:
        structures = goal_structures(self.spec, self.goal)
        builds = [p.activity for s in structures for p in s.parts]
        bags = [f"fetch:{b}" for s in structures for p in s.parts for b in p.bags]
        return tuple(builds + bags)

    def to_json(self) -> dict[str, Any]:
        return compile_plan(self.spec, self.goal)

    def equal_partners(self) -> EqualPartnersPlan:
        """The plan in the planning layer's terms (seconds since the trial's start), for a
        teammate that executes plans (Chaski); built once per plan."""
        return _equal_partners(self.spec, self.goal)


def equal_partners_plan(spec: AssemblySpec, goal: str) -> EqualPartnersPlan:
    """The trial's Equal Partners plan (planning/plan.py), durations in seconds (the scaled ms
    / 1000): each activity with the agents that may do it and their bounds (eq. 2), the orderings
    (bottom up, a part after its bags, rule 4), and rule 2 as ``AtMostBetween``: in the human's
    own sequence at most ``human_bags_between_structures`` bags before each structure is complete.

    The task's rules are stricter than this plan in one respect: the participant builds one
    structure at a time and fetches only when none is under way (rules.py). A plan-executing
    teammate therefore reasons on a superset of what the participant may do: its bound on the
    human's idle time stays a lower bound, and a choice the rules refuse is dropped by the play
    adapter and the teammate asked again.
    """
    return _equal_partners(spec, goal)


@cache
def _equal_partners(spec: AssemblySpec, goal: str) -> EqualPartnersPlan:
    data = compile_plan(spec, goal)
    activities = tuple(
        Activity(a["id"], tuple(Duration(who, lo / 1000, hi / 1000) for who, (lo, hi) in a["agents"].items()))
        for a in data["activities"])
    orderings = tuple(Ordering(o["before"], o["after"]) for o in data["orderings"])
    structures = goal_structures(spec, goal)
    fetches = tuple(a["id"] for a in data["activities"] if a["id"].startswith("fetch:"))
    rule = AtMostBetween("human", fetches, tuple(s.parts[-1].activity for s in structures),
                         spec.human_bags_between_structures)
    return EqualPartnersPlan(agents=(Agent("human", human=True), Agent("robot")), activities=activities,
                             orderings=orderings, at_most=(rule,) if fetches else (), name=f"assembly {goal}")


def compile_plan(spec: AssemblySpec, goal: str) -> dict[str, Any]:
    """The plan of ``goal`` as JSON (see the module's docstring)."""
    structures = goal_structures(spec, goal)
    names = {s.name for s in structures}
    plan = AssemblyPlan(spec, goal)
    activities = []
    for a in plan.activities:
        agents = activity_agents(spec, a)
        activities.append({"id": a, "agents": {who: list(spec.bounds(who, a)) for who in agents}})
    orderings: list[dict[str, str]] = []
    for s in structures:
        for lower, upper in zip(s.parts, s.parts[1:]):
            orderings.append({"before": lower.activity, "after": upper.activity, "why": "bottom up"})
        for p in s.parts:
            for bag in p.bags:
                orderings.append({"before": f"fetch:{bag}", "after": p.activity, "why": "its bag at the table"})
        for other in s.after:
            if other in names:
                orderings.append({"before": spec.structure(other).parts[-1].activity,
                                  "after": s.parts[0].activity, "why": "rule 4"})
    occupancy = {who: [a["id"] for a in activities if who in a["agents"]] for who in ("human", "robot")}
    return {
        "format": PLAN_FORMAT,
        "goal": goal,
        "time_scale": spec.time_scale,
        "activities": activities,
        "orderings": orderings,
        "occupancy": occupancy,
        "human_fetch_gaps": {"per_gap": spec.human_bags_between_structures,
                             "gap": "no structure under way (before the first, between two)"},
        "one_structure_at_a_time": True,
        "structures": [{"name": s.name, "parts": [p.activity for p in s.parts]} for s in structures],
        "rules": [
            "1. each agent carries one bag at a time (one activity at a time per agent)",
            "2. the human retrieves at most one bag between structures",
            "3. an announced activity is followed through (a begun activity is ended, nothing else begins meanwhile)",
            "4. structures listed in a structure's 'after' are finished before it begins",
        ],
    }


def plan_goals(spec: AssemblySpec) -> tuple[str, ...]:
    """Every goal a session of this task plays: ``all`` (the test trials) and the practice structure."""
    return ("all", spec.practice_structure)
