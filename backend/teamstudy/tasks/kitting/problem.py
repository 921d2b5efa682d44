"""Tercio's problem of a kitting trial, from the task's parameters and the participant's training.

Times are seconds on the trial's clock (scaled): the co-leader's and the assistant's durations
and the deadline D are plan seconds x ``time_scale``; the participant's are their own, measured
in the training trial (expected = the measured duration of that very subtask; lower = expected x
``subject_lower_factor``, 0.75: "25% faster", as the paper; upper = expected x
``subject_upper_factor``, 1.5: ours, as the paper instance's). Without a training trial (a session
that has none) the participant's defaults are ``subject_fetch`` / ``subject_build`` x time_scale.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from teamstudy.planning.tercio import Duration, Precedence, Station, Task, TercioProblem
from teamstudy.tasks.kitting.params import DurationParams
from teamstudy.tasks.kitting.rules import AGENTS, ASSISTANT, CO_LEADER, SUBJECT, kind_of
from teamstudy.tasks.kitting.task import TRAINING, KittingTask

__all__ = ["kitting_problem", "training_durations"]


def _scaled(agent: str, subtask: str, d: DurationParams, scale: float) -> Duration:
    return Duration(agent, subtask, d.expected * scale, d.lower * scale, d.upper * scale)


def training_durations(earlier: Sequence[Mapping[str, Any]]) -> dict[str, float] | None:
    """The participant's duration (s) of each subtask in the session's latest finished training
    trial (``TrialPlay.earlier``'s rows), or None when there is none."""
    for row in reversed(list(earlier)):
        state = row.get("state") or {}
        if row.get("goal") == TRAINING and state.get("done"):
            return {s: (r["end_ms"] - r["begin_ms"]) / 1000 for s, r in state["runs"].items()
                    if r["agent"] == SUBJECT and r.get("end_ms") is not None}
    return None


def kitting_problem(task: KittingTask, subject_s: Mapping[str, float] | None = None) -> TercioProblem:
    """The problem of eqs. 1-11 for a trial.

    Parameters
    ----------
    task
    subject_s
        The participant's measured duration of each subtask (``training_durations``); a subtask
        missing from it takes the default.

    Returns
    -------
    TercioProblem
        Agents ``subject, co-leader, assistant``; kits as tasks with deadline D; the stations;
        the listed precedences (eq. 11).
    """
    p = task.params
    scale = p.time_scale
    durations = []
    for s in task.subtasks:
        kind = kind_of(s)
        measured = (subject_s or {}).get(s)
        if measured is not None and measured > 0:
            durations.append(Duration(SUBJECT, s, measured, measured * p.subject_lower_factor,
                                      measured * p.subject_upper_factor))
        else:
            durations.append(_scaled(SUBJECT, s, p.subject_fetch if kind == "fetch" else p.subject_build, scale))
        if kind == "fetch":
            durations.append(_scaled(CO_LEADER, s, p.co_leader_fetch, scale))
        durations.append(_scaled(ASSISTANT, s, p.assistant_fetch if kind == "fetch" else p.assistant_build, scale))
    return TercioProblem(
        agents=AGENTS,
        tasks=tuple(Task(k.name, p.deadline_s * scale) for k in p.kits),
        durations=tuple(durations),
        stations=tuple(Station(st.name, tuple(k.name for k in p.kits if k.station == st.name)) for st in p.stations),
        precedences=tuple(Precedence(x.before, x.after) for x in p.precedences),
        note="kitting-v1 trial problem (scaled seconds)",
    )
