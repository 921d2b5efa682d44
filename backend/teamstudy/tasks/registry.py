"""Registered tasks by versioned id."""

from __future__ import annotations

from typing import Any, Union

from teamstudy.tasks.gridworld.task import GridworldTask
from teamstudy.tasks.tower.task import TowerTask

__all__ = ["TASKS", "Task", "build_task"]

Task = Union[GridworldTask, TowerTask]
TASKS: dict[str, type[GridworldTask] | type[TowerTask]] = {
    GridworldTask.task_id: GridworldTask,
    TowerTask.task_id: TowerTask,
}


def build_task(task_id: str, params: dict[str, Any]) -> Task:
    """Build a task from its YAML parameters; raises ValueError for an unknown id or bad params."""
    try:
        cls = TASKS[task_id]
    except KeyError:
        raise ValueError(f"unknown task {task_id!r}; known: {', '.join(TASKS)}") from None
    return cls.from_params(params)
