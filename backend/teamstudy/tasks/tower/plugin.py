"""The tower task's registration (see tasks/plugin.py)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from teamstudy.tasks.params import Location
from teamstudy.tasks.analysis_spec import Measure, TaskAnalysis
from teamstudy.tasks.plugin import TaskPlugin
from teamstudy.tasks.tower.replay_frame import tower_frame
from teamstudy.tasks.tower.events import DropEvent, PressEvent
from teamstudy.tasks.tower.participant import TowerHuman
from teamstudy.tasks.tower.play import TowerPlay
from teamstudy.tasks.tower.task import TowerTask

__all__ = ["PLUGIN"]


def _trial_values(measures: Mapping[str, Any], predictions: Sequence[Any]) -> dict[str, Any]:
    return {"exhaustion_pct": measures.get("exhaustion"), "restarts": measures.get("restarts")}


def _agent_problems(section: Mapping[str, Any]) -> list[tuple[Location, str]]:
    if section.get("effort") is not None:
        return [(("effort",), "agent.effort is not used by tower-v1: effort comes from block sizes and distances")]
    return []


PLUGIN = TaskPlugin(
    task_id=TowerTask.task_id,
    task_class=TowerTask,
    adapter=TowerPlay,
    events=(PressEvent, DropEvent),
    page="tower",
    participant=TowerHuman,
    agents=("tasc",),
    dictionary=Path(__file__).with_name("data_dictionary.md"),
    always_exported=True,
    trial_columns=("exhaustion_pct", "restarts"),
    trial_values=_trial_values,
    agent_problems=_agent_problems,
    analysis=TaskAnalysis(
        measures=(Measure("reward", "Reward"), Measure("task_time_s", "Task time (s)"),
                  Measure("human_moves", "Human actions"),
                  Measure("robot_moves", "Robot actions"), Measure("exhaustion_pct", "Exhaustion (%)")),
        meter="exhaustion_after", meter_label="Exhaustion (%)",
    ),
    replay_frame=tower_frame,
)
