"""The assembly task's registration (see tasks/plugin.py)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from teamstudy.tasks.assembly.events import BeginEvent, CommandEvent, EndEvent, PlaceEvent
from teamstudy.tasks.assembly.export import ACTIVITIES, IDLE
from teamstudy.tasks.assembly.participant import AssemblyHuman
from teamstudy.tasks.assembly.play import AssemblyPlay
from teamstudy.tasks.assembly.plan import compile_plan, equal_partners_plan, plan_goals
from teamstudy.tasks.assembly.task import AssemblyTask
from teamstudy.tasks.analysis_spec import GanttSource, Measure, TaskAnalysis
from teamstudy.tasks.plugin import TaskPlugin
from teamstudy.tasks.assembly.replay_frame import assembly_frame

__all__ = ["PLUGIN"]

COLUMNS = ("completion_s", "idle_s", "robot_retrievals", "commands", "bound_violations")


def _trial_values(measures: Mapping[str, Any], predictions: Sequence[Any]) -> dict[str, Any]:
    return {c: measures.get(c) for c in COLUMNS}


def _snapshot_extras(params: Mapping[str, Any]) -> dict[str, Any]:
    """The compiled plan of every goal a session plays (the export alone checks robot activities)."""
    spec = AssemblyTask.from_params(params).spec
    return {"assembly_plans": {goal: compile_plan(spec, goal) for goal in plan_goals(spec)},
            "equal_partners_plans": {goal: equal_partners_plan(spec, goal).to_json() for goal in plan_goals(spec)}}


PLUGIN = TaskPlugin(
    task_id=AssemblyTask.task_id,
    task_class=AssemblyTask,
    adapter=AssemblyPlay,
    events=(BeginEvent, EndEvent, CommandEvent, PlaceEvent),
    page="assembly",
    participant=AssemblyHuman,
    agents=("chaski", "explicit"),
    dictionary=Path(__file__).with_name("data_dictionary.md"),
    trial_columns=COLUMNS,
    trial_values=_trial_values,
    snapshot_extras=_snapshot_extras,
    extra_exports=(ACTIVITIES, IDLE),
    analysis=TaskAnalysis(
        measures=(Measure("idle_s", "Human idle time (s)", per_trial=True),
                  Measure("completion_s", "Completion time (s)", per_trial=True)),
        gantt=GanttSource("activities.csv", agent="agent", activity="activity", begin="begin_t_ms",
                          end="end_t_ms", to_seconds=0.001),
    ),
    replay_frame=assembly_frame,
)
