"""Tercio's decision as tables: the allocation (who does each subtask, and who chose it) and the
schedule (each subtask's start and finish, s), beside the run's figures (authority, makespans)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from teamstudy.agents.explanation import ExplanationTable, cell, key_values

__all__ = ["explain_tercio"]


def explain_tercio(decision: Mapping[str, Any], details: Mapping[str, Any] | None) -> list[ExplanationTable]:
    """The figures of the run (every key but the plan and the per-subtask maps), then one row per
    subtask in start order: agent, chosen by, start, finish."""
    plan = decision.get("plan") or {}
    per_task = ("plan", "chosen_by", "picks")
    tables = key_values(decision, "Allocation run", skip=per_task)
    agent_of: Mapping[str, Any] = plan.get("agent_of") or {}
    start: Mapping[str, Any] = plan.get("start") or {}
    finish: Mapping[str, Any] = plan.get("finish") or {}
    chosen_by: Mapping[str, Any] = decision.get("chosen_by") or {}
    tasks = sorted(agent_of, key=lambda t: (start.get(t) is None, start.get(t) or 0.0, t))
    if tasks:
        tables.append(ExplanationTable(
            "Allocation and schedule", ("subtask", "agent", "chosen by", "start (s)", "finish (s)"),
            tuple((t, cell(agent_of[t]), cell(chosen_by.get(t)), start.get(t), finish.get(t)) for t in tasks)))
    tables += key_values({k: plan[k] for k in ("not_before", "fixed", "dropped_deadlines", "open_upper") if k in plan},
                         "Plan")
    return tables
