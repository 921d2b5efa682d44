"""A platform's submissions beside our sessions: who submitted, with which code, and why a
session would be excluded."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

__all__ = ["RosterRow", "SessionFacts", "Submission", "WRONG_CODE", "roster"]

#: The review reason of a submission whose completion code is not its session's (or that has no
#: session of ours at all).
WRONG_CODE = "wrong_completion_code"


class SessionFacts(Protocol):
    """What review and bonus need of one of our sessions (services/payment_records.py)."""

    @property
    def session_id(self) -> str: ...
    @property
    def worker_id(self) -> str | None: ...
    @property
    def submission_id(self) -> str | None:
        """MTurk's assignmentId or Prolific's SESSION_ID, as the session was entered with."""
    @property
    def completion_code(self) -> str: ...
    @property
    def status(self) -> str: ...
    @property
    def reasons(self) -> Sequence[str]: ...
    @property
    def trials(self) -> Sequence[tuple[bool, Mapping[str, float | None]]]:
        """(practice, measures) of each trial, in order."""


@dataclass(frozen=True)
class Submission:
    """One assignment (MTurk) or submission (Prolific) as the platform lists it."""

    id: str
    worker_id: str
    group_id: str  # the HIT, or the Prolific study
    status: str  # the platform's own word: Submitted, Approved, AWAITING REVIEW, ...
    code: str | None  # the completion code the worker entered
    submitted_at: str
    reviewable: bool  # waiting for the researcher's approval or rejection
    approved: bool = False


@dataclass(frozen=True)
class RosterRow:
    """A submission and our session of it (either may be missing), with the review reasons."""

    submission: Submission | None
    session: SessionFacts | None
    code_ok: bool
    reasons: tuple[str, ...]


def _same_code(entered: str | None, expected: str | None) -> bool:
    if not entered or not expected:
        return False
    return entered.strip().upper() == expected.strip().upper()


def roster(submissions: Sequence[Submission], sessions: Sequence[SessionFacts], *,
           expected_code: str | None = None) -> list[RosterRow]:
    """Each submission beside its session, then the sessions no submission names.

    A submission is matched by its id (the assignment or submission id the session was entered
    with), else by the worker's latest session. Its code is right when it equals, ignoring case
    and surrounding spaces, ``expected_code`` (Prolific's one code for the study) or else the
    session's own code (MTurk's code per session). A wrong code, or no session at all, adds the
    reason ``wrong_completion_code`` to the session's exclusion reasons.
    """
    by_id = {s.submission_id: s for s in sessions if s.submission_id}
    by_worker = {s.worker_id: s for s in sessions if s.worker_id}  # the latest wins
    used: set[str] = set()
    rows: list[RosterRow] = []
    for sub in submissions:
        session = by_id.get(sub.id) or by_worker.get(sub.worker_id)
        if session is not None:
            used.add(session.session_id)
        expected = expected_code or (session.completion_code if session else None)
        ok = session is not None and _same_code(sub.code, expected)
        reasons = tuple(session.reasons) if session else ()
        rows.append(RosterRow(sub, session, ok, reasons if ok else (WRONG_CODE, *reasons)))
    for s in sessions:
        if s.session_id not in used:
            rows.append(RosterRow(None, s, False, tuple(s.reasons)))
    return rows
