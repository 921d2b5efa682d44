"""What a teammate package registers (``agents/registry.py`` lists them): its ``agent.type``, the
strict model of its YAML section, and how to build one teammate per condition for a task.

A teammate reaches its task only through the protocol the task's play adapter declares (e.g.
``tasks.gridworld.play.GridTeammate``): the registry never checks a teammate against a task by
name; a task plug-in lists the ``agent.type`` values it can play with.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from teamstudy.agents.explanation import ExplanationTable
from teamstudy.tasks.params import Location, TaskParams

__all__ = ["AgentParams", "AgentPlugin", "TeammateFactory"]


class AgentParams(TaskParams):
    """The base of an ``agent:`` section: strict, frozen, finite, no unknown keys (as a task's).

    ``robot_knows_goal``: the robot is told the trial's goal (nav 2) rather than inferring it.
    """

    #: The robot is told the trial's goal (nav 2) rather than inferring it.
    robot_knows_goal: bool = False


#: Builds the teammates of one study configuration: (task, agent section, the conditions that use
#: this agent as {name: condition as a plain mapping}, a cache folder for what is slow to compute,
#: the study's task section as a plain mapping, to name cached work by) -> {name: teammate}.
TeammateFactory = Callable[
    [Any, AgentParams, Mapping[str, Mapping[str, Any]], Path | None, Mapping[str, Any]], dict[str, Any]]


@dataclass(frozen=True)
class AgentPlugin:
    agent_type: str
    config_model: type[AgentParams]
    build: TeammateFactory
    #: Rules tying a condition to this agent (TASC needs ``weights``), given the condition as a mapping.
    condition_problems: Callable[[Mapping[str, Any]], list[tuple[Location, str]]] = lambda condition: []
    #: A robot step's stored (decision, details) as tables for the researcher's replay
    #: (agents/explanation.py); None: one table of the decision's keys and values.
    explain: Callable[[Mapping[str, Any], Mapping[str, Any] | None], list[ExplanationTable]] | None = None
