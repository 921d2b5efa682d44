"""A study configuration made runnable: its task, each goal's solved MDP, a TASC agent per condition.

Solutions are cached on disk (``cache_dir``), named by the hash of the task and solver settings,
so that a restart does not solve again.
"""

from __future__ import annotations

import os
import tempfile
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from teamstudy.agents.tasc import TascAgent, Weights
from teamstudy.mdp import Solution, policy_iteration, value_iteration
from teamstudy.study.loader import config_hash
from teamstudy.study.schema import StudyConfig
from teamstudy.tasks.gridworld.task import expand_costs
from teamstudy.tasks.registry import Task, build_task

__all__ = ["StudyRuntime", "solve_goals"]


def solve_goals(task: Task, config: StudyConfig) -> dict[str, Solution]:
    """Solve every goal's MDP with the study's solver settings."""
    solver = config.agent.solver
    out = {}
    for goal, mdp in task.goal_mdps.items():
        if solver.method == "value_iteration":
            out[goal] = value_iteration(
                mdp, gamma=solver.discount, epsilon=solver.epsilon, max_iter=solver.max_iter
            )
        else:
            out[goal] = policy_iteration(mdp, gamma=solver.discount, max_iter=solver.max_iter)
    return out


def _solution_key(config: StudyConfig) -> str:
    return config_hash({
        "task": config.task.model_dump(mode="json"),
        "solver": config.agent.solver.model_dump(mode="json"),
        "format": 1,
    })


def _load_cached(path: Path, goals: tuple[str, ...]) -> dict[str, Solution] | None:
    try:
        with np.load(path) as data:
            return {
                g: Solution(data[f"values_{i}"], data[f"policy_{i}"], int(data[f"iterations_{i}"]),
                            str(data[f"stopped_{i}"]))  # type: ignore[arg-type]
                for i, g in enumerate(goals)
            }
    except (OSError, KeyError, ValueError):
        return None


def _store(path: Path, goals: tuple[str, ...], solutions: dict[str, Solution]) -> None:
    arrays: dict[str, Any] = {}
    for i, g in enumerate(goals):
        s = solutions[g]
        arrays.update({f"values_{i}": s.values, f"policy_{i}": s.policy,
                       f"iterations_{i}": s.iterations, f"stopped_{i}": s.stopped_by})
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz")
    os.close(fd)
    np.savez(tmp, **arrays)
    os.replace(tmp, path)  # atomic: a reader never sees half a file


class StudyRuntime:
    """Everything a running session of one configuration needs, built once and shared."""

    def __init__(self, config: StudyConfig, cache_dir: Path | None = None) -> None:
        self.config = config
        self.task: Task = build_task(config.task.type, config.task.params)
        goals = self.task.goal_names
        cached = None
        path = cache_dir / f"solutions-{_solution_key(config)}.npz" if cache_dir else None
        if path is not None and path.exists():
            cached = _load_cached(path, goals)
        if cached is None:
            cached = solve_goals(self.task, config)
            if path is not None:
                _store(path, goals, cached)
        self.solutions = cached
        self.goal_values = np.stack([self.solutions[g].values for g in goals])

    @classmethod
    def from_snapshot(cls, data: dict[str, Any], cache_dir: Path | None = None) -> StudyRuntime:
        return cls(StudyConfig.from_snapshot(data), cache_dir)

    @property
    def is_tower(self) -> bool:
        return self.config.task.type == "tower-v1"

    @cached_property
    def effort_table(self) -> dict[str, float]:
        if self.config.agent.effort is None:
            return dict(self.task.effort_table)  # type: ignore[union-attr]
        return expand_costs(self.config.agent.effort)

    @cached_property
    def agents(self) -> dict[str, TascAgent]:
        return {
            c.name: TascAgent(
                self.task,  # type: ignore[arg-type]
                self.goal_values,
                Weights(c.weights.value, c.weights.effort, c.weights.legibility),
                self.effort_table,
            )
            for c in self.config.conditions
        }
