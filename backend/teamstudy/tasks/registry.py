"""Registered tasks by versioned id."""

from __future__ import annotations

from typing import Any

from teamstudy.tasks.gridworld.task import GridworldTask

__all__ = ["TASKS", "build_task"]

TASKS: dict[str, type[GridworldTask]] = {GridworldTask.task_id: GridworldTask}


def build_task(task_id: str, params: dict[str, Any]) -> GridworldTask:
    """Build a task from its YAML parameters; raises ValueError for an unknown id or bad params."""
    try:
        cls = TASKS[task_id]
    except KeyError:
        raise ValueError(f"unknown task {task_id!r}; known: {', '.join(TASKS)}") from None
    return cls.from_params(params)
