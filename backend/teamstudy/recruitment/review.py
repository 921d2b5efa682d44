"""Approve or reject a submission from its completion code and the study's exclusion rules."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from teamstudy.recruitment.roster import RosterRow, Submission
from teamstudy.study.schema import Review

__all__ = ["Decision", "decide", "decisions"]


@dataclass(frozen=True)
class Decision:
    """What review does with one submission, and why (the reasons the study rejects for)."""

    submission: Submission
    session_id: str | None
    action: Literal["approve", "reject"]
    grounds: tuple[str, ...]


def decide(row: RosterRow, rules: Review) -> Decision | None:
    """The decision on a row: reject when one of its reasons is in ``rules.reject_for``, approve
    otherwise; None when there is nothing to review (no submission, or already reviewed)."""
    if row.submission is None or not row.submission.reviewable:
        return None
    grounds = tuple(r for r in row.reasons if r in rules.reject_for)
    session_id = row.session.session_id if row.session else None
    return Decision(row.submission, session_id, "reject" if grounds else "approve", grounds)


def decisions(rows: Sequence[RosterRow], rules: Review) -> list[Decision]:
    """The decisions on every reviewable submission, in roster order."""
    return [d for d in (decide(r, rules) for r in rows) if d is not None]
