"""The kitting task's own export files, from every trial's steps (tasks/plugin.py ``ExportFile``).

``subtasks.csv``: one row per subtask of a trial: its agent, station, who chose its agent, the
scheduled begin and end (s) of the schedule in force when it began (the first schedule's for a
subtask never begun), the actual begin and end (s), and whether a re-sequence preceded it.
``schedules.csv``: every schedule handed to the dispatcher (the allocation's and each
re-sequence's): its reason, the solver's iterations, makespans and time, and the plan as JSON.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any

from teamstudy.tasks.plugin import ExportFile

__all__ = ["SCHEDULES", "SUBTASKS", "subtask_rows"]

SUBTASK_COLUMNS = ("subtask", "kit", "kind", "agent", "station", "chosen_by", "scheduled_begin_s",
                   "scheduled_end_s", "begin_s", "end_s", "deadline_s", "schedule_index")


def _s(x: Any) -> float | None:
    return None if x is None else round(float(x), 3)


def subtask_rows(trial: Mapping[str, Any], steps: Sequence[Mapping[str, Any]]) -> list[list[Any]]:
    """A trial's rows of ``subtasks.csv`` (see the module docstring)."""
    plan: dict[str, Any] | None = None
    first: dict[str, Any] | None = None
    chosen: dict[str, str] = {}
    deadline: float | None = None
    index = -1
    begun: dict[str, dict[str, Any]] = {}
    for step in steps:
        action, decision, details = step["action"], step.get("decision") or {}, step.get("details") or {}
        if action in ("schedule", "resequence") and "plan" in decision:
            plan = decision["plan"]
            index += 1
            first = first or plan
            chosen = decision.get("chosen_by") or chosen
            deadline = decision.get("deadline_s", deadline)
        elif action.startswith("begin:") and plan is not None:
            s = action.partition(":")[2]
            begun[s] = {"agent": details.get("agent", step["actor"]), "station": details.get("station"),
                        "begin": step["t_ms"] / 1000, "end": None, "plan": plan, "index": index}
        elif action.startswith("end:") and action.partition(":")[2] in begun:
            begun[action.partition(":")[2]]["end"] = step["t_ms"] / 1000
    if first is None:
        return []
    assert plan is not None
    dropped = set(plan["dropped_deadlines"])
    rows = []
    for s, agent in first["agent_of"].items():
        r = begun.get(s)
        p = r["plan"] if r else first
        builder = first["agent_of"][s.replace(".fetch", ".build")]
        station = (r and r["station"]) or ({"subject": "build_subject", "assistant": "build_assistant"}
                                          .get(builder) if s.endswith(".build") else None)
        rows.append([s, s.partition(".")[0], s.partition(".")[2], r["agent"] if r else agent, station,
                     chosen.get(s), _s(p["start"][s]), _s(p["finish"][s]), _s(r and r["begin"]),
                     _s(r and r["end"]), None if s.partition(".")[0] in dropped else deadline, r["index"] if r else 0])
    return rows


def schedule_rows(trial: Mapping[str, Any], steps: Sequence[Mapping[str, Any]]) -> list[list[Any]]:
    """A trial's rows of ``schedules.csv``."""
    rows: list[list[Any]] = []
    for step in steps:
        d = step.get("decision") or {}
        if step["action"] in ("schedule", "resequence") and "plan" in d:
            rows.append([len(rows), step["action"], step["t_ms"] / 1000, d.get("authority"), d.get("reason"),
                         d.get("iterations"), json.dumps(d.get("makespans_s")), d.get("solver_s"),
                         d.get("screen_s"), json.dumps(d.get("dropped_deadlines")), json.dumps(d["plan"])])
    return rows


SUBTASKS = ExportFile("subtasks.csv", SUBTASK_COLUMNS, subtask_rows)
SCHEDULES = ExportFile("schedules.csv", ("schedule_index", "kind", "t_s", "authority", "reason", "iterations",
                                         "makespans_s", "solver_s", "screen_s", "dropped_deadlines", "plan"),
                       schedule_rows)
