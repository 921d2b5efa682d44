"""The pydantic schema of a study YAML file.

Only what the navigation studies need so far; the study-manager issue extends it (page sequence,
surveys, exclusions, recruitment).
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

__all__ = ["AgentConfig", "Condition", "SolverConfig", "StudyConfig", "TaskConfig", "WeightsConfig"]

WEIGHT_SUM_TOLERANCE = 0.01
SLUG = r"^[a-z0-9][a-z0-9_-]*$"


class StrictModel(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class WeightsConfig(StrictModel):
    value: float = Field(ge=0, le=1)
    effort: float = Field(ge=0, le=1)
    legibility: float = Field(ge=0, le=1)

    @model_validator(mode="after")
    def _sum_to_one(self) -> WeightsConfig:
        total = self.value + self.effort + self.legibility
        if abs(total - 1.0) > WEIGHT_SUM_TOLERANCE:
            raise ValueError(f"weights must sum to 1 (got {total:g})")
        return self


class Condition(StrictModel):
    name: str = Field(pattern=SLUG)
    label: str = ""
    weights: WeightsConfig


class SolverConfig(StrictModel):
    method: Literal["value_iteration", "policy_iteration"] = "value_iteration"
    discount: float = Field(0.9, gt=0, lt=1)
    epsilon: float = Field(0.01, gt=0)
    max_iter: int = Field(1000, gt=0)


class AgentConfig(StrictModel):
    type: Literal["tasc"] = "tasc"
    # Pr[E|a] per action or per kind (gridworld); the tower computes it from sizes and distances.
    effort: dict[str, float] | None = None
    solver: SolverConfig = SolverConfig()
    robot_knows_goal: bool = False


class TaskConfig(StrictModel):
    type: Literal["gridworld-v1", "tower-v1"]
    params: dict[str, Any]
    participant_knows_goal: bool = True


class TrialsConfig(StrictModel):
    goal_order: Literal["random", "yaml"] = "random"
    # Practice trials at the start of a session, with the first condition and random goals; their
    # data are kept and marked ``practice``.
    practice_trials: int = Field(0, ge=0, le=10)


class StudyConfig(StrictModel):
    id: str = Field(pattern=SLUG)
    title: str
    description: str = ""
    instructions: list[str] = []
    design: Literal["between", "within"]
    task: TaskConfig
    agent: AgentConfig
    conditions: list[Condition] = Field(min_length=1)
    trials: TrialsConfig = TrialsConfig()
    notes: list[str] = []

    @field_validator("conditions")
    @classmethod
    def _unique_names(cls, conditions: list[Condition]) -> list[Condition]:
        names = [c.name for c in conditions]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ValueError(f"condition names must be unique (repeated: {', '.join(dupes)})")
        return conditions

    @model_validator(mode="after")
    def _effort_where_needed(self) -> StudyConfig:
        if self.task.type == "gridworld-v1" and self.agent.effort is None:
            raise ValueError("agent.effort is required for gridworld-v1 (Pr[E|a] per action kind)")
        if self.task.type == "tower-v1" and self.agent.effort is not None:
            raise ValueError("agent.effort is not used by tower-v1: effort comes from block sizes and distances")
        return self

    def condition(self, name: str) -> Condition:
        for c in self.conditions:
            if c.name == name:
                return c
        raise KeyError(name)
