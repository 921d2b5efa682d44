"""The kitting task's registration (see tasks/plugin.py)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from teamstudy.tasks.kitting.events import AllocateEvent, BeginSubtaskEvent, EndSubtaskEvent, ManipulateEvent
from teamstudy.tasks.kitting.export import SCHEDULES, SUBTASKS
from teamstudy.tasks.kitting.participant import KittingParticipant
from teamstudy.tasks.kitting.play import KittingPlay
from teamstudy.tasks.kitting.task import KittingTask
from teamstudy.tasks.analysis_spec import CountContrast, GanttSource, Measure, ShareReference, TaskAnalysis
from teamstudy.tasks.plugin import TaskPlugin
from teamstudy.tasks.kitting.replay_frame import kitting_frame

__all__ = ["COLUMNS", "PLUGIN"]

COLUMNS = ("authority", "assembly_s", "rescheduling_s", "screen_s", "solver_s", "idle_s", "subject_share",
           "autonomous_share", "subject_subtasks", "co_leader_fetches_subject", "co_leader_fetches_assistant",
           "resequences")


def _trial_values(measures: Mapping[str, Any], predictions: Sequence[Any]) -> dict[str, Any]:
    return {c: measures.get(c) for c in COLUMNS}


PLUGIN = TaskPlugin(
    task_id=KittingTask.task_id,
    task_class=KittingTask,
    adapter=KittingPlay,
    events=(AllocateEvent, BeginSubtaskEvent, ManipulateEvent, EndSubtaskEvent),
    page="kitting",
    participant=KittingParticipant,
    agents=("tercio",),
    dictionary=Path(__file__).with_name("data_dictionary.md"),
    trial_columns=COLUMNS,
    trial_values=_trial_values,
    extra_exports=(SUBTASKS, SCHEDULES),
    analysis=TaskAnalysis(
        measures=(Measure("assembly_s", "Assembly time (s)"), Measure("rescheduling_s", "Rescheduling time (s)"),
                  Measure("idle_s", "Subject idle time (s)")),
        counts=(CountContrast("co_leader_fetches_assistant", "co_leader_fetches_subject",
                              "Trials in which the co-leader fetched more kits for the assistant than for the subject"),),
        shares=(ShareReference("subject_share", "autonomous_share",
                               "Work the subject was assigned, % difference from the autonomous allocation"),),
        gantt=GanttSource("subtasks.csv", agent="agent", activity="subtask", begin="begin_s", end="end_s",
                          to_seconds=1.0),
    ),
    replay_frame=kitting_frame,
)
