"""The navigation task's registration (see tasks/plugin.py)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from teamstudy.tasks.gridworld.events import MoveEvent, PredictEvent
from teamstudy.tasks.gridworld.params import cost_table_problems
from teamstudy.tasks.gridworld.participant import GridHuman
from teamstudy.tasks.gridworld.play import GridPlay
from teamstudy.tasks.gridworld.task import GridworldTask
from teamstudy.tasks.params import Location
from teamstudy.tasks.analysis_spec import Measure, TaskAnalysis
from teamstudy.tasks.plugin import TaskPlugin
from teamstudy.tasks.gridworld.replay_frame import grid_frame

__all__ = ["PLUGIN"]


def _trial_values(measures: Mapping[str, Any], predictions: Sequence[Any]) -> dict[str, Any]:
    """Nav 2's measures from the predictions: the first correct one (robot moves seen) and the
    confidence changes (the rating went up or down)."""
    first: Any = ""
    changes: Any = ""
    if predictions:
        first = next((p.robot_move for p in predictions if p.correct), "")
        changes = sum(1 for a, b in zip(predictions, predictions[1:]) if a.confidence != b.confidence)
    return {"human_counter_moves": measures.get("counter_moves"), "first_correct_prediction": first,
            "confidence_changes": changes}


def _agent_problems(section: Mapping[str, Any]) -> list[tuple[Location, str]]:
    """TASC on the grid needs its effort table, Pr[E|a] per action or per action kind."""
    if section.get("type") != "tasc":
        return []
    effort = section.get("effort")
    if effort is None:
        return [((), "agent.effort is required for gridworld-v1 (Pr[E|a] per action kind)")]
    return [(("effort", *loc), message) for loc, message in cost_table_problems(effort)]


PLUGIN = TaskPlugin(
    task_id=GridworldTask.task_id,
    task_class=GridworldTask,
    adapter=GridPlay,
    events=(MoveEvent, PredictEvent),
    page="gridworld",
    participant=GridHuman,
    agents=("tasc",),
    dictionary=Path(__file__).with_name("data_dictionary.md"),
    always_exported=True,
    trial_columns=("human_counter_moves", "first_correct_prediction", "confidence_changes"),
    trial_values=_trial_values,
    agent_problems=_agent_problems,
    asks_predictions=True,
    analysis=TaskAnalysis(
        measures=(Measure("path_length", "Path length"), Measure("reward", "Reward"),
                  Measure("task_time_s", "Task time (s)"), Measure("human_counter_moves", "Human counter moves"),
                  Measure("first_correct_prediction", "1st correct prediction (robot moves)"),
                  Measure("confidence_changes", "Confidence changes")),
        paths=True,
    ),
    replay_frame=grid_frame,
)
