"""The explicit robot's registration (see agents/plugin.py): no settings, one robot per condition."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from teamstudy.agents.explicit.robot import ExplicitRobot
from teamstudy.agents.plugin import AgentParams, AgentPlugin

__all__ = ["PLUGIN", "ExplicitConfig"]


class ExplicitConfig(AgentParams):
    """``agent: {type: explicit}``: nothing to set."""

    #: ``explicit``: the robot only serves the participant's commands.
    type: Literal["explicit"] = "explicit"


def build_explicit(task: Any, config: AgentParams, conditions: Mapping[str, Mapping[str, Any]],
                   cache_dir: Path | None, task_section: Mapping[str, Any]) -> dict[str, ExplicitRobot]:
    return {name: ExplicitRobot() for name in conditions}


PLUGIN = AgentPlugin(agent_type="explicit", config_model=ExplicitConfig, build=build_explicit)
