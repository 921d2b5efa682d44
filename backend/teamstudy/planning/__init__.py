"""Temporal plans and their execution: STNs, dispatch, Equal Partners plans and the Chaski executive."""

from teamstudy.planning.chaski import ChaskiExecutive, Decision, compile_executive
from teamstudy.planning.errors import InconsistentNetwork, PlanningError
from teamstudy.planning.execution import Event
from teamstudy.planning.plan import EqualPartnersPlan

__all__ = [
    "ChaskiExecutive",
    "Decision",
    "EqualPartnersPlan",
    "Event",
    "InconsistentNetwork",
    "PlanningError",
    "compile_executive",
]
