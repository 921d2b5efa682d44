"""TASC's decision as tables: what it believed, what it predicted the participant would do, and
each candidate action's legibility, effort, value and score (the chosen one marked)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from teamstudy.agents.explanation import ExplanationTable, cell

__all__ = ["explain_tasc"]


def explain_tasc(decision: Mapping[str, Any], details: Mapping[str, Any] | None) -> list[ExplanationTable]:
    """The belief over goals (with the goal the robot pursued), the predicted human action and the
    chosen action, then one row per candidate (in the stored, fixed action order).

    Raises
    ------
    KeyError
        If the decision lacks ``candidates`` (not a TASC decision).
    """
    belief = decision.get("belief") or {}
    summary = ExplanationTable("Decision", ("", "value"), (
        ("robot's goal", cell(decision.get("robot_goal"))),
        ("predicted human action", cell(decision.get("predicted_human_action"))),
        ("chosen action", cell(decision.get("chosen"))),
    ))
    goals = tuple(belief)
    beliefs = ExplanationTable("Belief over goals", ("goal", "probability"),
                               tuple((g, belief[g]) for g in goals),
                               marked=goals.index(decision["robot_goal"]) if decision.get("robot_goal") in goals else None)
    names = tuple(decision["candidates"])
    candidates = ExplanationTable(
        "Candidate actions", ("action", "legibility", "effort", "value", "score"),
        tuple((a, *(decision["candidates"][a].get(k) for k in ("legibility", "effort", "value", "score")))
              for a in names),
        marked=names.index(decision["chosen"]) if decision.get("chosen") in names else None)
    return [summary, beliefs, candidates]
