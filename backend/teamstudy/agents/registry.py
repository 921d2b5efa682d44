"""The registered teammates by ``agent.type``: adding one is adding its package and one line."""

from __future__ import annotations

from teamstudy.agents.explicit.plugin import PLUGIN as EXPLICIT
from teamstudy.agents.chaski.plugin import PLUGIN as CHASKI
from teamstudy.agents.plugin import AgentPlugin
from teamstudy.agents.tasc.plugin import PLUGIN as TASC
from teamstudy.agents.tercio.plugin import PLUGIN as TERCIO

__all__ = ["AGENTS", "agent_plugin"]

AGENTS: dict[str, AgentPlugin] = {p.agent_type: p for p in (
    TASC,
    EXPLICIT,
    CHASKI,
    TERCIO,
)}


def agent_plugin(agent_type: str) -> AgentPlugin:
    """The plug-in of ``agent_type``; raises ValueError naming the known ones for an unknown type."""
    try:
        return AGENTS[agent_type]
    except KeyError:
        raise ValueError(f"unknown agent type {agent_type!r}; known: {', '.join(AGENTS)}") from None
