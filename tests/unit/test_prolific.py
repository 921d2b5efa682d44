"""Prolific list, review and bonus through httpx.MockTransport, on Prolific's real endpoint paths
and bodies; a bonus is paid once, and a pay call whose answer was lost is never resent."""

from __future__ import annotations

import json
from decimal import Decimal
from typing import Any

import httpx
import pytest

from teamstudy.recruitment.errors import ProlificError
from teamstudy.recruitment.payments import bonus_plans, payment_token
from teamstudy.recruitment.prolific import NO_TOKEN, ProlificClient, pay_bonuses, review
from teamstudy.recruitment.review import decisions
from teamstudy.recruitment.roster import WRONG_CODE, roster
from teamstudy.study.schema import Bonus, Review
from tests.unit.test_payments import TRIALS, Facts, MemoryLedger

STUDY = "tasc-nav1"
API = "https://api.prolific.com"
PSTUDY = "64a1b2c3d4e5f6a7b8c9d0e1"


class FakeProlific:
    """Prolific's API as far as these commands use it; records every request."""

    def __init__(self, submissions: list[dict[str, Any]], *, fail_pay: bool | str = False) -> None:
        self.submissions = submissions
        self.requests: list[tuple[str, str, Any]] = []
        self.fail_pay = fail_pay

    def __call__(self, request: httpx.Request) -> httpx.Response:
        assert request.headers["Authorization"] == "Token secret-token"
        body = json.loads(request.content) if request.content else None
        self.requests.append((request.method, request.url.path, body))
        path = request.url.path
        if request.method == "GET" and path == "/api/v1/submissions/":
            if request.url.params.get("page") == "2":
                return httpx.Response(200, json={"results": self.submissions[1:], "_links": {"next": {"href": None}}})
            assert request.url.params["study"] == PSTUDY
            return httpx.Response(200, json={"results": self.submissions[:1], "_links": {
                "next": {"href": f"{API}/api/v1/submissions/?study={PSTUDY}&page=2"}}})
        if path == "/api/v1/submissions/bulk-approve/":
            return httpx.Response(200, json={})
        if path.endswith("/transition/"):
            return httpx.Response(200, json={"id": path.split("/")[4], "status": "REJECTED"})
        if path == "/api/v1/submissions/bonus-payments/":
            return httpx.Response(201, json={"id": "bulk1", "study": body["study_id"], "total_amount": 114.0})
        if path == "/api/v1/bulk-bonus-payments/bulk1/pay/":
            if self.fail_pay == "lost":
                raise httpx.ReadTimeout("timed out", request=request)
            if self.fail_pay:
                return httpx.Response(400, json={"error": "Insufficient balance"})
            return httpx.Response(202, json={})
        return httpx.Response(404, json={"error": f"no such endpoint {path}"})


def prolific(fake: FakeProlific) -> ProlificClient:
    return ProlificClient("secret-token", base_url=API, transport=httpx.MockTransport(fake))


def submission(sid: str, pid: str, code: str | None, status: str = "AWAITING REVIEW") -> dict[str, Any]:
    return {"id": sid, "participant_id": pid, "status": status, "study_code": code,
            "started_at": "2026-12-16T10:00:00Z", "completed_at": "2026-12-16T10:12:00Z"}


SESSIONS = [Facts("s1", "P1", "S1", "TEAMSTUDY", trials=TRIALS),
            Facts("s2", "P2", "S2", "TEAMSTUDY", reasons=("failed_attention_check",), trials=TRIALS),
            Facts("s3", "P3", "S3", "TEAMSTUDY", trials=((False, {"reward": 12.0}),))]


def test_without_a_token_nothing_is_sent() -> None:
    with pytest.raises(ProlificError, match="^no Prolific token: set PROLIFIC_TOKEN") as info:
        ProlificClient(None)
    assert str(info.value) == NO_TOKEN


def test_list_follows_the_next_link_and_reads_the_study_code() -> None:
    fake = FakeProlific([submission("S1", "P1", "TEAMSTUDY"), submission("S2", "P2", "OTHER", "APPROVED")])
    subs = prolific(fake).submissions(PSTUDY)
    assert [(s.id, s.worker_id, s.code, s.reviewable, s.approved) for s in subs] == [
        ("S1", "P1", "TEAMSTUDY", True, False), ("S2", "P2", "OTHER", False, True)]
    assert [r[:2] for r in fake.requests] == [("GET", "/api/v1/submissions/")] * 2
    rows = roster(subs, SESSIONS[:2], expected_code="TEAMSTUDY")
    assert [(r.code_ok, r.reasons) for r in rows] == [(True, ()), (False, (WRONG_CODE, "failed_attention_check"))]


def test_review_bulk_approves_and_rejects_with_a_message_and_category() -> None:
    fake = FakeProlific([submission("S1", "P1", "TEAMSTUDY"), submission("S2", "P2", "TEAMSTUDY"),
                         submission("S3", "P3", "NOPE")])
    client = prolific(fake)
    rules = Review(reject_for=["failed_attention_check", "wrong_completion_code"])
    rows = roster(client.submissions(PSTUDY), SESSIONS, expected_code="TEAMSTUDY")
    ledger = MemoryLedger()
    out = review(client, decisions(rows, rules), rules, ledger, study_id=STUDY)
    assert [(o.submission_id, o.action, o.status) for o in out] == [
        ("S1", "approve", "done"), ("S2", "reject", "done"), ("S3", "reject", "done")]
    assert fake.requests[2:] == [
        ("POST", "/api/v1/submissions/bulk-approve/", {"submission_ids": ["S1"]}),
        ("POST", "/api/v1/submissions/S2/transition/",
         {"action": "REJECT", "message": rules.reject_feedback, "rejection_category": "FAILED_CHECK"}),
        ("POST", "/api/v1/submissions/S3/transition/",
         {"action": "REJECT", "message": rules.reject_feedback, "rejection_category": "BAD_CODE"}),
    ]
    assert len(rules.reject_feedback) >= 100  # Prolific's minimum
    fake.requests.clear()
    assert [o.status for o in review(client, decisions(rows, rules), rules, ledger, study_id=STUDY)] == ["already"] * 3
    assert fake.requests == []


def approved_rows(fake: FakeProlific) -> Any:
    return roster(prolific(fake).submissions(PSTUDY), SESSIONS, expected_code="TEAMSTUDY")


RULE = Bonus(measure="reward", per_unit="0.02", cap="0.80")
APPROVED = [submission("S1", "P1", "TEAMSTUDY", "APPROVED"), submission("S2", "P2", "TEAMSTUDY", "APPROVED"),
            submission("S3", "P3", "TEAMSTUDY", "APPROVED")]


def test_bonus_sets_up_then_pays_once() -> None:
    fake = FakeProlific(APPROVED)
    plans = bonus_plans(approved_rows(fake), RULE, Review())
    # 45 test points x 0.02 = 0.90, capped at 0.80; 12 points x 0.02 = 0.24.
    assert [(p.submission.worker_id, p.amount) for p in plans] == [
        ("P1", Decimal("0.80")), ("P2", Decimal("0.80")), ("P3", Decimal("0.24"))]
    ledger = MemoryLedger()
    fake.requests.clear()
    out = pay_bonuses(prolific(fake), plans, RULE, ledger, study_id=STUDY)
    assert fake.requests == [
        ("POST", "/api/v1/submissions/bonus-payments/",
         {"study_id": PSTUDY, "csv_bonuses": "P1,0.80\nP2,0.80\nP3,0.24\n"}),
        ("POST", "/api/v1/bulk-bonus-payments/bulk1/pay/", None),
    ]
    assert [(o.worker_id, o.status, o.detail) for o in out] == [
        ("P1", "paid", "0.80"), ("P2", "paid", "0.80"), ("P3", "paid", "0.24")]
    row = ledger.rows[payment_token(STUDY, "prolific", False, "S1", "bonus")]
    assert (row["status"], row["external_id"], row["amount"]) == ("paid", "bulk1", "0.80")
    fake.requests.clear()
    assert [o.status for o in pay_bonuses(prolific(fake), plans, RULE, ledger, study_id=STUDY)] == ["already"] * 3
    assert fake.requests == []


def test_a_refused_pay_is_retried_on_the_same_bulk_bonus() -> None:
    fake = FakeProlific(APPROVED, fail_pay=True)
    plans = bonus_plans(approved_rows(fake), RULE, Review())
    ledger = MemoryLedger()
    out = pay_bonuses(prolific(fake), plans, RULE, ledger, study_id=STUDY)
    assert {o.status for o in out} == {"failed"} and "Insufficient balance" in out[0].detail
    fake.fail_pay, fake.requests = False, []
    out = pay_bonuses(prolific(fake), plans, RULE, ledger, study_id=STUDY)
    assert fake.requests == [("POST", "/api/v1/bulk-bonus-payments/bulk1/pay/", None)]  # no new set-up
    assert {o.status for o in out} == {"paid"}


def test_a_pay_whose_answer_was_lost_is_never_sent_again() -> None:
    fake = FakeProlific(APPROVED, fail_pay="lost")
    plans = bonus_plans(approved_rows(fake), RULE, Review())
    ledger = MemoryLedger()
    with pytest.raises(ProlificError, match="^the request to Prolific failed \\(the bonus payment\\): timed out"):
        pay_bonuses(prolific(fake), plans, RULE, ledger, study_id=STUDY)
    fake.fail_pay, fake.requests = False, []
    out = pay_bonuses(prolific(fake), plans, RULE, ledger, study_id=STUDY)
    assert fake.requests == []
    assert {o.status for o in out} == {"unknown"} and "check it on Prolific" in out[0].detail


def test_a_refused_token_is_one_line() -> None:
    client = ProlificClient("wrong", base_url=API, transport=httpx.MockTransport(
        lambda r: httpx.Response(401, json={"detail": "Invalid token."})))
    with pytest.raises(ProlificError, match="^Prolific refused the token \\(401\\): check PROLIFIC_TOKEN$"):
        client.submissions(PSTUDY)
