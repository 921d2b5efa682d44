"""The kitting task of one study configuration: its parameters, subtasks and goals."""

from __future__ import annotations

from collections.abc import Mapping
from functools import cached_property
from typing import Any, ClassVar

from teamstudy.tasks.kitting.params import KitParams, KittingParams
from teamstudy.tasks.kitting.rules import KINDS, kit_of, kind_of, manipulations, subtask_name
from teamstudy.tasks.task_size import TaskSize

__all__ = ["ASSEMBLY", "TASK_ID", "TRAINING", "KittingTask"]

TASK_ID = "kitting-v1"
#: The test trials' goal: the team fetches and builds every kit.
ASSEMBLY = "assembly"
#: The practice trial's goal: the participant fetches and builds every kit alone, measuring their
#: own durations (the paper's training round).
TRAINING = "training"


class KittingTask:
    """Fetch and build part kits with a co-leader and an assistant (the Tercio study's task).

    ``goal_names``: one test trial per condition (``assembly``); ``practice_goal_names``: the
    training trial.
    """

    task_id = TASK_ID
    params_model: ClassVar[type[KittingParams]] = KittingParams

    def __init__(self, params: KittingParams) -> None:
        self.params = params

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> KittingTask:
        """Raises pydantic's ValidationError (a ValueError) for bad parameters."""
        return cls(KittingParams.model_validate(params))

    @classmethod
    def estimate_size(cls, params: Mapping[str, Any]) -> TaskSize:
        """Tercio's problem grows with the kits: its size is the subtask count."""
        model = KittingParams.model_validate(params)
        n = 2 * len(model.kits)
        return TaskSize(what=f"{len(model.kits)} kits", states=n, actions=n, goals=1, where=("kits",))

    @property
    def goal_names(self) -> tuple[str, ...]:
        return (ASSEMBLY,)

    @property
    def practice_goal_names(self) -> tuple[str, ...]:
        return (TRAINING,)

    @cached_property
    def subtasks(self) -> tuple[str, ...]:
        """Every subtask, ``k1.fetch, k1.build, k2.fetch, ...`` (Tercio's order)."""
        return tuple(subtask_name(k.name, kind) for k in self.params.kits for kind in KINDS)

    @cached_property
    def _kits(self) -> dict[str, KitParams]:
        return {k.name: k for k in self.params.kits}

    def kit(self, subtask_or_kit: str) -> KitParams:
        """The kit of a subtask (or of its name); raises KeyError for an unknown one."""
        return self._kits[kit_of(subtask_or_kit)]

    def manipulations(self, subtask: str) -> tuple[str, ...]:
        """The manipulations of ``subtask`` (rules.manipulations); KeyError for an unknown one."""
        if subtask not in self.subtasks:
            raise KeyError(subtask)
        kit = self.kit(subtask)
        return manipulations(kind_of(subtask), [p.name for p in kit.parts], [p.name for p in kit.pieces])

    def station_of(self, subtask: str) -> str | None:
        """The inspection station of a fetch; None for a build (it happens at its builder's)."""
        return self.kit(subtask).station if kind_of(subtask) == "fetch" else None
