"""Reviewing and paying a Prolific study through Prolific's API (httpx).

Endpoints (https://docs.prolific.com/api-reference): ``GET /api/v1/submissions/?study=ID``
(paged by ``_links.next``), ``POST /api/v1/submissions/bulk-approve/`` (by submission ids),
``POST /api/v1/submissions/{id}/transition/`` (a rejection, with its message and category),
``POST /api/v1/submissions/bonus-payments/`` (sets up a bulk bonus: pays nothing) and
``POST /api/v1/bulk-bonus-payments/{id}/pay/`` (pays it; not idempotent, so it is sent at most
once per bulk bonus: see recruitment/payments.py).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from typing import Any

import httpx

from teamstudy.recruitment.errors import ProlificError
from teamstudy.recruitment.payments import BonusPlan, Ledger, Outcome, open_action
from teamstudy.recruitment.review import Decision
from teamstudy.recruitment.roster import Submission
from teamstudy.study.schema import Bonus, Review

__all__ = ["NO_TOKEN", "REJECTION_CATEGORY", "ProlificClient", "ProlificRefused", "pay_bonuses", "review"]

NO_TOKEN = ("no Prolific token: set PROLIFIC_TOKEN (in the environment or .env) to an API token "
            "from Prolific's Settings > API tokens")
#: Prolific's rejection category for each reason review may reject for (OTHER for the rest).
REJECTION_CATEGORY = {
    "wrong_completion_code": "BAD_CODE", "failed_attention_check": "FAILED_CHECK",
    "straight_lining": "LOW_EFFORT", "incomplete_questionnaire": "FAILED_INSTRUCTIONS",
    "not_completed": "NO_DATA",
}


class ProlificRefused(ProlificError):
    """Prolific answered with an error: the request was not carried out."""


class ProlificClient:
    """Prolific's API with a researcher's token; every failure is a one-line ProlificError.

    Parameters
    ----------
    token
        The API token (settings ``PROLIFIC_TOKEN``).
    base_url
        Prolific's API (settings ``PROLIFIC_API_URL``).
    transport
        An httpx transport (tests give an ``httpx.MockTransport``).

    Raises
    ------
    ProlificError
        When there is no token.
    """

    def __init__(self, token: str | None, *, base_url: str = "https://api.prolific.com",
                 transport: httpx.BaseTransport | None = None, timeout: float = 30.0) -> None:
        if not token:
            raise ProlificError(NO_TOKEN)
        self.http = httpx.Client(base_url=base_url, transport=transport, timeout=timeout,
                                 headers={"Authorization": f"Token {token}"})

    def _send(self, method: str, url: str, what: str, **kwargs: Any) -> Any:
        try:
            response = self.http.request(method, url, **kwargs)
        except httpx.HTTPError as exc:
            raise ProlificError(f"the request to Prolific failed ({what}): {' '.join(str(exc).split()) or type(exc).__name__}") from exc
        if response.status_code == 401:
            raise ProlificRefused("Prolific refused the token (401): check PROLIFIC_TOKEN")
        if response.status_code >= 400:
            detail = " ".join(response.text.split())[:300]
            raise ProlificRefused(f"Prolific refused {what} ({response.status_code}): {detail}")
        return response.json() if response.content else {}

    def submissions(self, study_id: str) -> list[Submission]:
        """Every submission of a Prolific study, page by page."""
        out = []
        url: str | None = "/api/v1/submissions/"
        params: dict[str, str] | None = {"study": study_id}
        while url:
            page = self._send("GET", url, f"the submissions of {study_id}", params=params)
            for s in page.get("results", []):
                status = str(s.get("status", ""))
                out.append(Submission(
                    id=s["id"], worker_id=s["participant_id"], group_id=study_id, status=status,
                    code=s.get("study_code"), submitted_at=str(s.get("completed_at") or ""),
                    reviewable=status == "AWAITING REVIEW", approved=status == "APPROVED"))
            url = ((page.get("_links") or {}).get("next") or {}).get("href")
            params = None  # the next link carries its own query
        return out

    def approve(self, submission_ids: Sequence[str]) -> None:
        self._send("POST", "/api/v1/submissions/bulk-approve/", "the approvals",
                   json={"submission_ids": list(submission_ids)})

    def reject(self, submission_id: str, message: str, category: str) -> None:
        self._send("POST", f"/api/v1/submissions/{submission_id}/transition/", "the rejection",
                   json={"action": "REJECT", "message": message, "rejection_category": category})

    def set_up_bonuses(self, study_id: str, amounts: Sequence[tuple[str, str]]) -> str:
        """Set up a bulk bonus (participant id, amount in the study's currency); returns its id."""
        csv = "".join(f"{pid},{amount}\n" for pid, amount in amounts)
        answer = self._send("POST", "/api/v1/submissions/bonus-payments/", "the bonus set-up",
                            json={"study_id": study_id, "csv_bonuses": csv})
        return str(answer["id"])

    def pay(self, bulk_id: str) -> None:
        self._send("POST", f"/api/v1/bulk-bonus-payments/{bulk_id}/pay/", "the bonus payment")


def review(client: ProlificClient, decisions: Sequence[Decision], rules: Review, ledger: Ledger, *,
           study_id: str) -> list[Outcome]:
    """Approve (one bulk approval) and reject (one transition each) the decided submissions,
    recorded in the ledger before and after; a submission already done is skipped.

    Raises
    ------
    ProlificError
        When Prolific cannot be reached or refuses the bulk approval.
    """
    out: list[Outcome] = []
    todo = []
    for d in decisions:
        token, state = open_action(ledger, study_id=study_id, platform="prolific", sandbox=False,
                                   submission=d.submission, session_id=d.session_id, kind="review",
                                   action=d.action, reason=";".join(d.grounds))
        if state is not None and state[0] == "done":
            out.append(Outcome(d.submission.id, d.submission.worker_id, d.action, "already"))
            continue
        todo.append((d, token))
    approvals = [(d, t) for d, t in todo if d.action == "approve"]
    if approvals:
        client.approve([d.submission.id for d, _ in approvals])
        for d, token in approvals:
            ledger.settle(token, "done")
            out.append(Outcome(d.submission.id, d.submission.worker_id, "approve", "done"))
    for d, token in todo:
        if d.action != "reject":
            continue
        category = REJECTION_CATEGORY.get(d.grounds[0], "OTHER") if d.grounds else "OTHER"
        try:
            client.reject(d.submission.id, rules.reject_feedback, category)
        except ProlificRefused as exc:
            ledger.settle(token, "failed", message=str(exc))
            out.append(Outcome(d.submission.id, d.submission.worker_id, "reject", "failed", str(exc)))
            continue
        ledger.settle(token, "done")
        out.append(Outcome(d.submission.id, d.submission.worker_id, "reject", "done", ";".join(d.grounds)))
    return out


def pay_bonuses(client: ProlificClient, plans: Sequence[BonusPlan], rule: Bonus, ledger: Ledger, *,
                study_id: str) -> list[Outcome]:
    """Pay the planned bonuses once, one bulk bonus per Prolific study.

    Each bonus's row goes ``pending`` (before the set-up, which pays nothing), ``set_up`` (with
    the bulk bonus's id), ``paying`` (just before the pay call) and ``paid``. A rerun pays again
    only what never reached ``paying``: a row left ``paying`` (the run stopped before Prolific
    answered) is reported ``unknown`` and never resent, as Prolific's pay call is not idempotent.

    Raises
    ------
    ProlificError
        When Prolific cannot be reached or refuses the set-up.
    """
    out: list[Outcome] = []
    pending: dict[str, list[tuple[BonusPlan, str]]] = defaultdict(list)  # by Prolific study
    set_up: dict[str, list[tuple[BonusPlan, str]]] = defaultdict(list)  # by bulk bonus id
    for plan in plans:
        sub = plan.submission
        token, earlier = open_action(ledger, study_id=study_id, platform="prolific", sandbox=False,
                                     submission=sub, session_id=plan.session_id, kind="bonus",
                                     action="bonus", amount=str(plan.amount), reason=rule.reason)
        status, bulk = earlier or ("pending", None)
        if status == "paid":
            out.append(Outcome(sub.id, sub.worker_id, "bonus", "already", str(plan.amount)))
        elif status == "paying":
            out.append(Outcome(sub.id, sub.worker_id, "bonus", "unknown",
                               f"an earlier run stopped while paying bulk bonus {bulk}: check it on "
                               "Prolific; it is not sent again"))
        elif status == "set_up" and bulk:
            set_up[bulk].append((plan, token))
        else:  # pending or failed: a set-up pays nothing, so a new one is safe
            pending[sub.group_id].append((plan, token))
    for prolific_study, items in pending.items():
        bulk = client.set_up_bonuses(prolific_study, [(p.submission.worker_id, str(p.amount)) for p, _ in items])
        for _, token in items:
            ledger.settle(token, "set_up", external_id=bulk)
        set_up[bulk].extend(items)
    for bulk, items in set_up.items():
        for _, token in items:
            ledger.settle(token, "paying", external_id=bulk)
        try:
            client.pay(bulk)
        except ProlificRefused as exc:  # Prolific answered no: nothing was paid
            for plan, token in items:
                ledger.settle(token, "set_up", external_id=bulk, message=str(exc))
                out.append(Outcome(plan.submission.id, plan.submission.worker_id, "bonus", "failed", str(exc)))
            continue
        for plan, token in items:
            ledger.settle(token, "paid", external_id=bulk)
            out.append(Outcome(plan.submission.id, plan.submission.worker_id, "bonus", "paid", str(plan.amount)))
    return out
