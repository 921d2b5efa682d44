"""Registered tasks by versioned id, with what the study layer asks of each before building it."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Union

from teamstudy.tasks.gridworld.task import GridworldTask
from teamstudy.tasks.params import TaskParams
from teamstudy.tasks.task_size import TaskSize
from teamstudy.tasks.tower.task import TowerTask

__all__ = ["TASKS", "Task", "build_task", "estimate_size", "params_model"]

Task = Union[GridworldTask, TowerTask]
TASKS: dict[str, type[GridworldTask] | type[TowerTask]] = {
    GridworldTask.task_id: GridworldTask,
    TowerTask.task_id: TowerTask,
}


def _task_class(task_id: str) -> type[GridworldTask] | type[TowerTask]:
    try:
        return TASKS[task_id]
    except KeyError:
        raise ValueError(f"unknown task {task_id!r}; known: {', '.join(TASKS)}") from None


def params_model(task_id: str) -> type[TaskParams]:
    """The strict pydantic model of a task's ``params``; raises ValueError for an unknown id."""
    return _task_class(task_id).params_model


def estimate_size(task_id: str, params: Mapping[str, Any]) -> TaskSize:
    """The size of the task ``params`` configure, without building it (see task_size)."""
    return _task_class(task_id).estimate_size(params)


def build_task(task_id: str, params: Mapping[str, Any]) -> Task:
    """Build a task from its YAML parameters; raises ValueError for an unknown id or bad params."""
    return _task_class(task_id).from_params(params)
