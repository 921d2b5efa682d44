"""The registered task plug-ins by versioned id: adding a task is adding its package and one line
to PLUGINS. The layers above reach tasks only through this registry."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from teamstudy.tasks.assembly.plugin import PLUGIN as ASSEMBLY
from teamstudy.tasks.gridworld.plugin import PLUGIN as GRIDWORLD
from teamstudy.tasks.kitting.plugin import PLUGIN as KITTING
from teamstudy.tasks.params import TaskParams
from teamstudy.tasks.plugin import PlayableTask, TaskPlugin
from teamstudy.tasks.play import TaskEvent
from teamstudy.tasks.task_size import TaskSize
from teamstudy.tasks.tower.plugin import PLUGIN as TOWER

__all__ = ["PLUGINS", "Task", "build_task", "event_models", "estimate_size", "params_model", "plugin"]

PLUGINS: dict[str, TaskPlugin] = {p.task_id: p for p in (
    GRIDWORLD,
    TOWER,
    ASSEMBLY,
    KITTING,
)}

#: A built task (each plug-in's ``task_class``); the layers above use it through the plug-in.
Task = PlayableTask


def plugin(task_id: str) -> TaskPlugin:
    """The plug-in of ``task_id``; raises ValueError naming the known ones for an unknown id."""
    try:
        return PLUGINS[task_id]
    except KeyError:
        raise ValueError(f"unknown task {task_id!r}; known: {', '.join(PLUGINS)}") from None


def params_model(task_id: str) -> type[TaskParams]:
    """The strict pydantic model of a task's ``params``; raises ValueError for an unknown id."""
    return plugin(task_id).task_class.params_model  # type: ignore[no-any-return]


def estimate_size(task_id: str, params: Mapping[str, Any]) -> TaskSize:
    """The size of the task ``params`` configure, without building it (see task_size)."""
    return plugin(task_id).task_class.estimate_size(params)  # type: ignore[no-any-return]


def build_task(task_id: str, params: Mapping[str, Any]) -> Task:
    """Build a task from its YAML parameters; raises ValueError for an unknown id or bad params."""
    return plugin(task_id).task_class.from_params(params)


def event_models() -> tuple[type[TaskEvent], ...]:
    """Every registered task's event models; their ``type`` names and class names (the API schema's
    names) are unique across tasks."""
    models = tuple(e for p in PLUGINS.values() for e in p.events)
    for what, names in (("event type", [e.event_type() for e in models]),
                        ("event class name (the API schema's name)", [e.__name__ for e in models])):
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise RuntimeError(f"two task plug-ins register the {what}(s) {', '.join(repeated)}")
    return models
