"""The sessions a researcher pays, and the ``payments`` table that records each payment action.

The recruitment package talks to MTurk and Prolific but never to the database; this module gives
it our sessions (with exclusion reasons and trial measures) and a ledger backed by ``payments``.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping
from dataclasses import dataclass

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.core.clock import utcnow
from teamstudy.db.models import Payment
from teamstudy.services.records import load_records
from teamstudy.services.trial_play import measures_of

__all__ = ["DbLedger", "PayableSession", "SUBMISSION_PARAM", "payable_sessions"]

#: The entry parameter that names a session's submission on each platform: MTurk's assignment,
#: Prolific's submission (its SESSION_ID).
SUBMISSION_PARAM = {"mturk": "assignmentId", "prolific": "SESSION_ID"}
#: The entry parameter that names the HIT or the Prolific study.
GROUP_PARAM = {"mturk": "hitId", "prolific": "STUDY_ID"}


@dataclass(frozen=True)
class PayableSession:
    """One real session of a platform, as review and bonus see it (recruitment/roster.py)."""

    session_id: str
    worker_id: str | None
    submission_id: str | None
    group_id: str | None
    completion_code: str
    status: str
    reasons: tuple[str, ...]
    trials: tuple[tuple[bool, Mapping[str, float | None]], ...]
    # MTurk: whether the session came from the worker sandbox (its turkSubmitTo); None when the
    # entry did not say (and on Prolific).
    sandbox: bool | None = None


def _number(value: object) -> float | None:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def payable_sessions(db: Session, study_id: str, platform: str) -> list[PayableSession]:
    """The study's real (never simulated) sessions entered from ``platform``, oldest first, each
    with its exclusion reasons and its trials' numeric measures (``task_time_s`` included)."""
    records = load_records(db, study_id=study_id, simulated=False)
    trials_of: dict[str, list[tuple[bool, Mapping[str, float | None]]]] = defaultdict(list)
    for t in records.trials:
        values = {k: _number(v) for k, v in measures_of(t).items() if k != "status"}
        values["task_time_s"] = None if t.task_time_ms is None else t.task_time_ms / 1000.0
        trials_of[t.session_id].append((t.practice, values))
    out = []
    for s in records.sessions.values():
        if s.platform != platform:
            continue
        params = s.entry_params or {}
        out.append(PayableSession(
            session_id=s.id, worker_id=s.worker_id, submission_id=params.get(SUBMISSION_PARAM[platform]),
            group_id=params.get(GROUP_PARAM[platform]), completion_code=s.completion_code,
            status=s.status, reasons=tuple(records.reasons[s.id]), trials=tuple(trials_of[s.id]),
            sandbox=("workersandbox" in params["turkSubmitTo"]) if params.get("turkSubmitTo") else None))
    return out


class DbLedger:
    """The recruitment ledger (recruitment/payments.py) in the ``payments`` table; every write is
    committed at once, so that what was sent to a platform survives the run that sent it."""

    def __init__(self, db: Session) -> None:
        self.db = db

    def status_of(self, token: str) -> tuple[str, str | None] | None:
        row = self.db.scalar(select(Payment).where(Payment.token == token))
        return None if row is None else (row.status, row.external_id)

    def begin(self, *, token: str, study_id: str, session_id: str | None, platform: str,
              sandbox: bool, action: str, worker_id: str, assignment_id: str,
              amount: str | None, reason: str) -> None:
        now = utcnow()
        self.db.add(Payment(token=token, study_id=study_id, session_id=session_id, platform=platform,
                            sandbox=sandbox, action=action, worker_id=worker_id,
                            assignment_id=assignment_id, amount=amount, reason=reason[:1100],
                            status="pending", created_at=now, updated_at=now))
        self.db.commit()

    def settle(self, token: str, status: str, *, external_id: str | None = None,
               message: str | None = None) -> None:
        row = self.db.scalar(select(Payment).where(Payment.token == token))
        if row is None:
            raise KeyError(token)
        row.status = status
        if external_id is not None:
            row.external_id = external_id
        row.message = None if message is None else message[:1000]
        row.updated_at = utcnow()
        self.db.commit()
