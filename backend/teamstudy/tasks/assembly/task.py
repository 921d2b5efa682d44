"""The assembly task of one study configuration: its spec, its goals and its plans."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

from teamstudy.tasks.assembly.params import AssemblyParams
from teamstudy.tasks.assembly.plan import AssemblyPlan
from teamstudy.tasks.assembly.rules import AssemblySpec
from teamstudy.tasks.task_size import TaskSize

__all__ = ["TASK_ID", "AssemblyTask"]

TASK_ID = "assembly-v1"


class AssemblyTask:
    """Build the structures with a robot that fetches bags (the Chaski study's task).

    ``goal_names`` are the test trials (each played once): two trials of ``all`` the structures;
    ``practice_goal_names`` the goals a practice trial is drawn from: the practice structure alone.
    """

    task_id = TASK_ID
    params_model: ClassVar[type[AssemblyParams]] = AssemblyParams

    def __init__(self, spec: AssemblySpec) -> None:
        self.spec = spec

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> AssemblyTask:
        """Raises pydantic's ValidationError (a ValueError) for bad parameters."""
        return cls(AssemblySpec.from_params(AssemblyParams.model_validate(params)))

    @classmethod
    def estimate_size(cls, params: Mapping[str, Any]) -> TaskSize:
        """Nothing is solved for this task: its size is its activity count."""
        model = AssemblyParams.model_validate(params)
        n = sum(len(s.parts) for s in model.structures) + len(model.bags)
        return TaskSize(what=f"{len(model.structures)} structures and {len(model.bags)} bags",
                        states=n, actions=n, goals=1, where=("structures",))

    @property
    def goal_names(self) -> tuple[str, ...]:
        return ("all", "all")

    @property
    def practice_goal_names(self) -> tuple[str, ...]:
        return (self.spec.practice_structure,)

    def plan(self, goal: str) -> AssemblyPlan:
        return AssemblyPlan(self.spec, goal)
