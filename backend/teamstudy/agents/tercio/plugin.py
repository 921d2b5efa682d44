"""The Tercio co-leader's registration (see agents/plugin.py): ``agent: {type: tercio, authority: ...}``,
the authority given per condition."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from teamstudy.agents.tercio.explanation import explain_tercio
from teamstudy.agents.plugin import AgentParams, AgentPlugin
from teamstudy.agents.tercio.co_leader import TercioCoLeader

__all__ = ["PLUGIN", "TercioConfig"]


class TercioConfig(AgentParams):
    """``agent: {type: tercio, authority: manual | semi | autonomous, iterations: 25,
    node_limit: 100}``."""

    #: ``tercio``: Tercio allocates and sequences the team's work.
    type: Literal["tercio"] = "tercio"
    #: Who allocates: the participant (``manual``), the participant their own share (``semi``) or
    #: Tercio (``autonomous``).
    authority: Literal["manual", "semi", "autonomous"] = "autonomous"
    #: Tercio's allocation iterations per schedule.
    iterations: int = Field(25, ge=1, le=100)
    #: HiGHS's node limit per allocation MILP; co_leader.py says why there is one, and why it is
    #: not a time limit.
    node_limit: int = Field(100, ge=1, le=1_000_000)


def build_tercio(task: Any, config: AgentParams, conditions: Mapping[str, Mapping[str, Any]],
                 cache_dir: Path | None, task_section: Mapping[str, Any]) -> dict[str, TercioCoLeader]:
    assert isinstance(config, TercioConfig)
    # Each condition names its own section (its authority), so each is built from it.
    return {name: TercioCoLeader(config.authority, config.iterations, config.node_limit) for name in conditions}


PLUGIN = AgentPlugin(agent_type="tercio", config_model=TercioConfig, build=build_tercio,
                     explain=explain_tercio)
