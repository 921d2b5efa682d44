"""Paying once: the ledger every approval, rejection and bonus is written to before and after
the platform is called, the token that names each action, and the bonus plan.

A bonus row is written ``pending`` before the platform is called and ``paid`` after it answers.
A rerun finds the row and never pays again: on MTurk a row left ``pending`` (the run stopped
while waiting for the answer) is checked against MTurk's own list of the assignment's bonuses
and resent, if need be, with the same UniqueRequestToken, which MTurk refuses to pay twice; on
Prolific, whose pay call is not idempotent, a row left ``paying`` is never sent again and is
reported for the researcher to check on Prolific.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass
from decimal import Decimal
from typing import Protocol

from teamstudy.recruitment.bonus import bonus_amount, measure_total
from teamstudy.recruitment.review import decide
from teamstudy.recruitment.roster import RosterRow, Submission
from teamstudy.study.schema import Bonus, Review

__all__ = ["BonusPlan", "Ledger", "Outcome", "bonus_plans", "open_action", "payment_token"]


class Ledger(Protocol):
    """Where payment actions are recorded (services/payment_records.py keeps them in the
    ``payments`` table); each write is committed before the platform is called."""

    def status_of(self, token: str) -> tuple[str, str | None] | None:
        """(status, external id) of the action named by ``token``, or None if never begun."""

    def begin(self, *, token: str, study_id: str, session_id: str | None, platform: str,
              sandbox: bool, action: str, worker_id: str, assignment_id: str,
              amount: str | None, reason: str) -> None:
        """Record an action as ``pending`` before the platform is called."""

    def settle(self, token: str, status: str, *, external_id: str | None = None,
               message: str | None = None) -> None:
        """Record what became of an action."""


def payment_token(study_id: str, platform: str, sandbox: bool, submission_id: str, kind: str) -> str:
    """The one name of an action (``kind`` review or bonus) on a submission: 40 hex digits after
    ``ts-``, within MTurk's 64-character UniqueRequestToken. The sandbox has its own tokens, so a
    sandbox rehearsal never blocks the real payment."""
    where = "sandbox" if sandbox else "production"
    digest = hashlib.sha256(f"{study_id}|{platform}|{where}|{submission_id}|{kind}".encode()).hexdigest()
    return f"ts-{digest[:40]}"


def open_action(ledger: Ledger, *, study_id: str, platform: str, sandbox: bool, submission: Submission,
                session_id: str | None, kind: str, action: str, amount: str | None = None,
                reason: str = "") -> tuple[str, tuple[str, str | None] | None]:
    """The action's token and what an earlier run left of it; a first action is recorded
    ``pending`` here, before the platform is called.

    Returns
    -------
    (token, earlier)
        ``earlier`` is None for a first action, else (status, external id) as an earlier run left it.
    """
    token = payment_token(study_id, platform, sandbox, submission.id, kind)
    earlier = ledger.status_of(token)
    if earlier is None:
        ledger.begin(token=token, study_id=study_id, session_id=session_id, platform=platform,
                     sandbox=sandbox, action=action, worker_id=submission.worker_id,
                     assignment_id=submission.id, amount=amount, reason=reason)
    return token, earlier


@dataclass(frozen=True)
class BonusPlan:
    """A bonus to pay: the submission, our session, the measure's total and the amount."""

    submission: Submission
    session_id: str
    total: Decimal
    amount: Decimal


@dataclass(frozen=True)
class Outcome:
    """What a review or bonus run did with one submission, for the CLI's report."""

    submission_id: str
    worker_id: str
    action: str
    status: str  # done, paid, already, failed, unknown
    detail: str = ""


def bonus_plans(rows: Sequence[RosterRow], rule: Bonus, review: Review, *,
                assume_reviewed: bool = False) -> list[BonusPlan]:
    """The bonuses to pay: to each approved submission of one of our sessions (review first, so
    that a wrong code or a rejection reason gets none), an amount above 0 from the rule.

    ``assume_reviewed`` (a dry run) counts a submission waiting for review as approved when
    review would approve it.

    Raises
    ------
    UnknownMeasure
        From bonus_amount, when no trial records the rule's measure.
    """
    plans = []
    for row in rows:
        sub, session = row.submission, row.session
        if sub is None or session is None:
            continue
        decision = decide(row, review)
        if not (sub.approved or assume_reviewed and decision is not None and decision.action == "approve"):
            continue
        amount = bonus_amount(rule, session.trials)
        if amount > 0:
            plans.append(BonusPlan(sub, session.session_id, measure_total(rule, session.trials), amount))
    return plans
