"""A finished assembly trial's measures, from its executed activities.

Human idle time (the data dictionary says exactly this): the time the participant is neither
building nor retrieving while the task is unfinished, i.e. the parts of [trial start, the end of the
last build] that no activity of the participant's covers. The paper's analysts counted the time a
participant "spent watching the actions of the robot, while not manipulating building materials";
on a page, not being in a build or a retrieval is that time.

Notes
-----
O(n log n) in the number of activities (a sort of the intervals).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from teamstudy.tasks.assembly.rules import Executed

__all__ = ["TrialMeasures", "completion_ms", "idle_intervals", "trial_measures"]


def completion_ms(executed: Sequence[Executed]) -> int | None:
    """The end of the last build (ms since the trial's start), or None when no build ended."""
    ends = [e.end_ms for e in executed if e.activity.startswith("build:") and e.end_ms is not None]
    return max(ends) if ends else None


def idle_intervals(executed: Sequence[Executed], until_ms: int) -> list[tuple[int, int]]:
    """The intervals of [0, until_ms] that no activity of the human's covers, in order; an
    activity still under way covers up to ``until_ms``."""
    spans = sorted((e.begin_ms, until_ms if e.end_ms is None else e.end_ms)
                   for e in executed if e.agent == "human")
    gaps: list[tuple[int, int]] = []
    t = 0
    for begin, end in spans:
        if begin > t:
            gaps.append((t, min(begin, until_ms)))
        t = max(t, end)
        if t >= until_ms:
            break
    if t < until_ms:
        gaps.append((t, until_ms))
    return [(a, b) for a, b in gaps if b > a]


@dataclass(frozen=True)
class TrialMeasures:
    completion_ms: int
    idle_ms: int
    idle: tuple[tuple[int, int], ...]
    robot_retrievals: int
    human_retrievals: int
    commands: int
    bound_violations: int


def trial_measures(executed: Sequence[Executed], commands: int, bound_violations: int,
                   until_ms: int) -> TrialMeasures:
    """The measures of a trial; ``until_ms`` stands in for the completion when no build ended
    (an unfinished trial's idle time runs up to it)."""
    done = completion_ms(executed)
    end = until_ms if done is None else done
    idle = idle_intervals(executed, end)
    fetched = [e for e in executed if e.activity.startswith("fetch:") and e.end_ms is not None]
    return TrialMeasures(
        completion_ms=end, idle_ms=sum(b - a for a, b in idle), idle=tuple(idle),
        robot_retrievals=sum(1 for e in fetched if e.agent == "robot"),
        human_retrievals=sum(1 for e in fetched if e.agent == "human"),
        commands=commands, bound_violations=bound_violations,
    )
