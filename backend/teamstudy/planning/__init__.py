"""Temporal plans and their execution: STNs, dispatch, Equal Partners plans and the Chaski executive.

Modules: ``stn`` (networks, APSP), ``dispatchable`` (minimal dispatchable networks), ``dispatcher``
(dispatching them), ``plan`` (Equal Partners plans and their JSON), ``compiled_plan`` (the shared
network and labels), ``execution`` (a partial execution rebuilt from events),
``completion_search`` (completions and the idle-time bound), ``chaski`` (the executive),
``tsamardinos_dispatch`` (the component-STN baseline), ``paper_plan``, ``plan_generator``,
``team_simulation`` and ``latency_bench``.
"""

from teamstudy.planning.chaski import (
    ChaskiExecutive,
    CommandCheck,
    Decision,
    Unschedulable,
    compile_executive,
)
from teamstudy.planning.errors import IllegalUpdate, InconsistentNetwork, InvalidPlan, PlanningError
from teamstudy.planning.execution import Event
from teamstudy.planning.plan import (
    Activity,
    Agent,
    AtMostBetween,
    Deadline,
    Duration,
    EqualPartnersPlan,
    Occupancy,
    Ordering,
)
from teamstudy.planning.stn import STN, Constraint

__all__ = [
    "STN",
    "Activity",
    "Agent",
    "AtMostBetween",
    "ChaskiExecutive",
    "CommandCheck",
    "Constraint",
    "Deadline",
    "Decision",
    "Duration",
    "EqualPartnersPlan",
    "Event",
    "IllegalUpdate",
    "InconsistentNetwork",
    "InvalidPlan",
    "Occupancy",
    "Ordering",
    "PlanningError",
    "Unschedulable",
    "compile_executive",
]
