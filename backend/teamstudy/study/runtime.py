"""A study configuration made runnable: its task, each goal's solved MDP, a TASC agent per condition."""

from __future__ import annotations

from functools import cached_property
from typing import Any

import numpy as np

from teamstudy.agents.tasc import TascAgent, Weights
from teamstudy.mdp import Solution, policy_iteration, value_iteration
from teamstudy.study.schema import StudyConfig
from teamstudy.tasks.gridworld.task import GridworldTask, expand_costs
from teamstudy.tasks.registry import build_task

__all__ = ["StudyRuntime", "solve_goals"]


def solve_goals(task: GridworldTask, config: StudyConfig) -> dict[str, Solution]:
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


class StudyRuntime:
    """Everything a running session of one configuration needs, built once and shared."""

    def __init__(self, config: StudyConfig) -> None:
        self.config = config
        self.task: GridworldTask = build_task(config.task.type, config.task.params)
        self.solutions = solve_goals(self.task, config)
        self.goal_values = np.stack([self.solutions[g].values for g in self.task.goal_names])

    @classmethod
    def from_snapshot(cls, data: dict[str, Any]) -> StudyRuntime:
        return cls(StudyConfig.model_validate(data))

    @cached_property
    def effort_table(self) -> dict[str, float]:
        return expand_costs(self.config.agent.effort)

    @cached_property
    def agents(self) -> dict[str, TascAgent]:
        return {
            c.name: TascAgent(
                self.task,
                self.goal_values,
                Weights(c.weights.value, c.weights.effort, c.weights.legibility),
                self.effort_table,
            )
            for c in self.config.conditions
        }
