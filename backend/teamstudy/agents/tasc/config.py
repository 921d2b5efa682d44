"""The ``agent:`` section of a TASC study: the effort table, the MDP solver, the goal knowledge."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from teamstudy.agents.plugin import AgentParams
from teamstudy.tasks.params import TaskParams

__all__ = ["SolverConfig", "TascConfig"]

Probability = Annotated[float, Field(ge=0, le=1)]


class SolverConfig(TaskParams):
    #: The MDP solver of each goal's values.
    method: Literal["value_iteration", "policy_iteration"] = "value_iteration"
    #: The discount factor gamma.
    discount: float = Field(0.9, gt=0, lt=1)
    #: The solver's convergence threshold.
    epsilon: float = Field(0.01, gt=0)
    #: The solver's most iterations.
    max_iter: int = Field(1000, gt=0)


class TascConfig(AgentParams):
    #: ``tasc``: TASC weighs legibility, effort and value (each condition's ``weights``).
    type: Literal["tasc"] = "tasc"
    # Pr[E|a] per action or per kind (gridworld); the tower computes it from sizes and distances.
    effort: dict[str, Probability] | None = None
    #: How the per-goal MDPs are solved.
    solver: SolverConfig = SolverConfig.model_validate({})
