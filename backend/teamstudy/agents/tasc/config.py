"""The ``agent:`` section of a TASC study: the effort table, the MDP solver, the goal knowledge."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from teamstudy.agents.plugin import AgentParams
from teamstudy.tasks.params import TaskParams

__all__ = ["SolverConfig", "TascConfig"]

Probability = Annotated[float, Field(ge=0, le=1)]


class SolverConfig(TaskParams):
    method: Literal["value_iteration", "policy_iteration"] = "value_iteration"
    discount: float = Field(0.9, gt=0, lt=1)
    epsilon: float = Field(0.01, gt=0)
    max_iter: int = Field(1000, gt=0)


class TascConfig(AgentParams):
    type: Literal["tasc"] = "tasc"
    # Pr[E|a] per action or per kind (gridworld); the tower computes it from sizes and distances.
    effort: dict[str, Probability] | None = None
    solver: SolverConfig = SolverConfig.model_validate({})
