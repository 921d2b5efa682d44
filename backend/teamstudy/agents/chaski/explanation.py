"""Chaski's decision as tables: the activity it chose and when it asks again, and each candidate
(begin an activity, or wait until a time) with its lower bound on the participant's idle time."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from teamstudy.agents.explanation import ExplanationTable, cell, key_values

__all__ = ["explain_chaski"]

CANDIDATE_COLUMNS = ("action", "activity", "until", "idle_bound", "feasible", "exact")


def explain_chaski(decision: Mapping[str, Any], details: Mapping[str, Any] | None) -> list[ExplanationTable]:
    """The decision (``activity``, ``begin_ms``, ``ask_again_ms``; what the robot said), then the
    executive's explanation: its time, next decision, whether the plan stays completable, and the
    candidates with their idle bounds (the chosen one marked)."""
    explanation = decision.get("explanation") or {}
    said = {"say": details["say"]} if details and "say" in details else {}
    tables = key_values({**{k: v for k, v in decision.items() if k != "explanation"}, **said}, "Decision")
    tables += key_values({k: explanation.get(k) for k in ("t", "next_decision_at", "completable", "replanned", "error")
                          if k in explanation}, "Executive")
    candidates = explanation.get("candidates") or []
    if candidates:
        choice = explanation.get("choice")
        tables.append(ExplanationTable(
            "Candidates (idle_bound: the participant's idle time, lower bound, s)", CANDIDATE_COLUMNS,
            tuple(tuple(cell(c.get(k)) for k in CANDIDATE_COLUMNS) for c in candidates),
            marked=choice if isinstance(choice, int) and 0 <= choice < len(candidates) else None))
    return tables
