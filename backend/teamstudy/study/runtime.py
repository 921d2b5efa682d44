"""A study configuration made runnable: its task, its teammates by condition, its play adapter.

Everything here comes through the registries (tasks/registry.py, agents/registry.py): the study
layer names no task and no teammate.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from teamstudy.agents.registry import agent_plugin
from teamstudy.study.assignment import level_of
from teamstudy.study.level_view import level_config
from teamstudy.study.schema import StudyConfig
from teamstudy.tasks.play import PlayAdapter, PlaySetup
from teamstudy.tasks.plugin import TaskPlugin
from teamstudy.tasks.registry import Task, plugin

__all__ = ["StudyRuntime"]


class StudyRuntime:
    """Everything a running session of one configuration needs, built once and shared.

    ``agents`` holds each condition's teammate; ``adapter`` plays the task's trials with them
    (``adapter_for(condition)``: a condition with its own ``task_params`` plays its own task).
    Teammates that are slow to build (TASC solves every goal's MDP) cache their work in
    ``cache_dir``, so that a restart does not compute it again.
    """

    def __init__(self, config: StudyConfig, cache_dir: Path | None = None) -> None:
        self.config = config
        self.plugin: TaskPlugin = plugin(config.task.type)
        self.setup = PlaySetup(
            participant_knows_goal=config.task.participant_knows_goal,
            predict_robot_goal=config.predict_robot_goal,
        )
        # One task per distinct set of parameters: the study's, and each condition's own
        # (``conditions[].task_params``); each with the teammates of its conditions and its adapter.
        groups: dict[str, list[Any]] = {}
        for c in config.conditions:
            groups.setdefault(json.dumps(config.task_params_for(c.name), sort_keys=True), []).append(c)
        self.agents: dict[str, Any] = {}
        self._tasks: dict[str, Task] = {}
        self._adapters: dict[str, PlayAdapter] = {}
        study_params = json.dumps(config.task.params, sort_keys=True)
        for key, members in groups.items():
            task = self.plugin.task_class.from_params(json.loads(key))
            task_section = {**config.task.model_dump(mode="json"), "params": json.loads(key)}
            agents = self._teammates(task, members, cache_dir, task_section)
            self.agents.update(agents)
            adapter = self.plugin.adapter(task, agents, self.setup)
            if key == study_params:
                self.task, self.adapter = task, adapter
            else:  # only the conditions with their own parameters are kept apart
                for c in members:
                    self._tasks[c.name], self._adapters[c.name] = task, adapter
        if not hasattr(self, "task"):  # every condition has its own parameters
            self.task = self.plugin.task_class.from_params(config.task.params)
            self.adapter = self._adapters[config.conditions[0].name]
        self._by_level: dict[str | None, StudyConfig] = {None: config}

    def _teammates(self, task: Task, members: list[Any], cache_dir: Path | None,
                   task_section: dict[str, Any]) -> dict[str, Any]:
        """The teammates of the conditions ``members`` (which share ``task``), by condition."""
        by_agent: dict[int, tuple[Any, dict[str, dict[str, Any]]]] = {}
        for c in members:
            section = self.config.agent_for(c)
            by_agent.setdefault(id(section), (section, {}))[1][c.name] = c.model_dump(mode="json")
        agents: dict[str, Any] = {}
        for section, conditions in by_agent.values():
            build = agent_plugin(section.type).build
            agents.update(build(task, section, conditions, cache_dir, task_section))
        return agents

    def task_for(self, condition: str | None) -> Task:
        """The task ``condition`` plays (its own parameters, or the study's); the study's for None."""
        return self._tasks.get(condition, self.task) if condition is not None else self.task

    def adapter_for(self, condition: str | None) -> PlayAdapter:
        """The play adapter of ``condition``'s task and teammates; the study's for None."""
        return self._adapters.get(condition, self.adapter) if condition is not None else self.adapter

    def config_for(self, level: str | None) -> StudyConfig:
        """The configuration as the participants of ``level`` (of the between_factor) read it:
        their wording, their items (study/level_view.py); ``config`` itself for None. Computed
        once per level (a dict write is atomic, and a recomputation gives an equal result)."""
        mine = self._by_level.get(level)
        if mine is None:
            mine = self._by_level[level] = level_config(self.config, level)
        return mine

    def config_for_cell(self, cell: str) -> StudyConfig:
        """The configuration a session of the stored ``cell`` reads (its level's, see config_for)."""
        return self.config_for(level_of(cell))

    @classmethod
    def from_snapshot(cls, data: dict[str, Any], cache_dir: Path | None = None) -> StudyRuntime:
        return cls(StudyConfig.from_snapshot(data), cache_dir)
