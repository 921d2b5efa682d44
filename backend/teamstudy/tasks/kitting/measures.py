"""A kitting trial's measures (pure), from its stored state (play.py).

- ``assembly_s``: the last end minus the first begin of any subtask (the paper's assembly time);
- ``rescheduling_s``: the time on the allocation screen (phase ``allocate`` until the
  ``allocate`` event; none in autonomous and training) plus the solver's wall time;
- ``idle_s`` and ``idle_intervals_ms``: the participant's idle time, from the moment the
  schedule is dispatched to the end of their last subtask, when none of theirs is running (ours:
  the paper reports idle time without defining its window; after their last subtask the
  participant has nothing left to wait for);
- ``subject_share``: the participant's share of the team's expected work in the trial's
  allocation, beside ``autonomous_share``, the share the autonomous allocation of the same
  problem gives them (Fig. 8);
- ``co_leader_fetches_subject`` / ``co_leader_fetches_assistant``: the co-leader's fetches by
  the builder of the kit (Fig. 9).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["idle_intervals", "trial_measures"]


def idle_intervals(busy: list[tuple[int, int]], start: int, end: int) -> list[tuple[int, int]]:
    """The parts of ``[start, end]`` that no ``busy`` interval covers (ms), in order."""
    out = []
    t = start
    for b, e in sorted(busy):
        if b > t:
            out.append((t, min(b, end)))
        t = max(t, e)
        if t >= end:
            break
    if t < end:
        out.append((t, end))
    return [(a, b) for a, b in out if b > a]


def trial_measures(data: Mapping[str, Any]) -> dict[str, Any]:
    """The measures of a trial's state (see the module docstring); None where nothing happened."""
    runs = data.get("runs") or {}
    ended = [r for r in runs.values() if r.get("end_ms") is not None]
    assembly = (max(r["end_ms"] for r in ended) - min(r["begin_ms"] for r in runs.values())) / 1000 if ended else None
    mine = [(r["begin_ms"], r["end_ms"] if r.get("end_ms") is not None else r["begin_ms"])
            for r in runs.values() if r["agent"] == "subject"]
    start = data.get("dispatch_ms")
    idle = idle_intervals(mine, start, max(e for _, e in mine)) if mine and start is not None else []
    builder = {s.partition(".")[0]: a for s, a in (data.get("plan") or {}).get("agent_of", {}).items()
               if s.endswith(".build")}
    fetched_for = [builder.get(s.partition(".")[0]) for s, r in runs.items()
                   if r["agent"] == "co-leader" and s.endswith(".fetch")]
    screen, solver = data.get("screen_s"), data.get("solver_s")
    return {
        "authority": data.get("authority"),
        "assembly_s": assembly,
        "rescheduling_s": None if solver is None else (screen or 0.0) + solver,
        "screen_s": screen,
        "solver_s": solver,
        "idle_s": sum(b - a for a, b in idle) / 1000,
        "idle_intervals_ms": [list(i) for i in idle],
        "subject_share": data.get("subject_share"),
        "autonomous_share": data.get("autonomous_share"),
        "subject_subtasks": sum(1 for a in (data.get("plan") or {}).get("agent_of", {}).values() if a == "subject"),
        "co_leader_fetches_subject": fetched_for.count("subject"),
        "co_leader_fetches_assistant": fetched_for.count("assistant"),
        "resequences": int(data.get("resequences", 0)),
        "resequence_s": float(data.get("resequence_s", 0.0)),
        "solver_iterations": data.get("iterations"),
        "planned_makespan_s": data.get("planned_makespan_s"),
    }
