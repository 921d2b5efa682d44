"""Chaski's registration (see agents/plugin.py): ``agent: {type: chaski}``, one robot per condition."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from teamstudy.agents.chaski.teammate import ChaskiTeammate
from teamstudy.agents.chaski.explanation import explain_chaski
from teamstudy.agents.plugin import AgentParams, AgentPlugin

__all__ = ["PLUGIN", "ChaskiConfig"]


class ChaskiConfig(AgentParams):
    """``agent: {type: chaski}``; ``search_budget``: completion-search nodes per candidate."""

    #: ``chaski``: Chaski chooses the robot's activities to minimize the participant's idle time.
    type: Literal["chaski"] = "chaski"
    #: Completion-search nodes per candidate activity.
    search_budget: int = Field(300, ge=10, le=100_000)


def build_chaski(task: Any, config: AgentParams, conditions: Mapping[str, Mapping[str, Any]],
                 cache_dir: Path | None, task_section: Mapping[str, Any]) -> dict[str, ChaskiTeammate]:
    assert isinstance(config, ChaskiConfig)
    return {name: ChaskiTeammate(config.search_budget) for name in conditions}


PLUGIN = AgentPlugin(agent_type="chaski", config_model=ChaskiConfig, build=build_chaski,
                     explain=explain_chaski)
