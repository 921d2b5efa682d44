"""Review and bonus: the roster, the decisions, the bonus rule, and MTurk's review and bonus calls
through botocore's Stubber with the exact request parameters, paid once across reruns."""

from __future__ import annotations

from dataclasses import dataclass, field
from decimal import Decimal
from typing import Any

import boto3
import pytest
from botocore.stub import Stubber

from teamstudy.recruitment.bonus import UnknownMeasure, bonus_amount, measure_total
from teamstudy.recruitment.errors import MTurkError
from teamstudy.recruitment.mturk import list_submissions, pay_bonuses, review, submitted_code
from teamstudy.recruitment.payments import bonus_plans, payment_token
from teamstudy.recruitment.review import decisions
from teamstudy.recruitment.roster import WRONG_CODE, Submission, roster
from teamstudy.study.schema import Bonus, Review

STUDY = "tasc-nav1"


@dataclass(frozen=True)
class Facts:
    session_id: str
    worker_id: str | None
    submission_id: str | None
    completion_code: str
    status: str = "completed"
    reasons: tuple[str, ...] = ()
    trials: tuple[tuple[bool, dict[str, float | None]], ...] = ()


@dataclass
class MemoryLedger:
    rows: dict[str, dict[str, Any]] = field(default_factory=dict)

    def status_of(self, token: str) -> tuple[str, str | None] | None:
        row = self.rows.get(token)
        return None if row is None else (row["status"], row.get("external_id"))

    def begin(self, *, token: str, **fields: Any) -> None:
        assert token not in self.rows
        self.rows[token] = {**fields, "status": "pending"}

    def settle(self, token: str, status: str, *, external_id: str | None = None,
               message: str | None = None) -> None:
        self.rows[token].update(status=status, message=message)
        if external_id is not None:
            self.rows[token]["external_id"] = external_id


def answer(code: str) -> str:
    return ('<?xml version="1.0" encoding="UTF-8"?><QuestionFormAnswers xmlns="http://mechanicalturk'
            '.amazonaws.com/AWSMechanicalTurkDataSchemas/2005-10-01/QuestionFormAnswers.xsd">'
            '<Answer><QuestionIdentifier>assignmentId</QuestionIdentifier><FreeText>A1</FreeText></Answer>'
            f'<Answer><QuestionIdentifier>completionCode</QuestionIdentifier><FreeText>{code}</FreeText>'
            '</Answer></QuestionFormAnswers>')


def sub(sid: str, worker: str, code: str | None, status: str = "Submitted") -> Submission:
    return Submission(id=sid, worker_id=worker, group_id="HIT1", status=status, code=code,
                      submitted_at="", reviewable=status == "Submitted", approved=status == "Approved")


def client() -> Any:
    return boto3.client("mturk", region_name="us-east-1", aws_access_key_id="x", aws_secret_access_key="y")


# Points of three test trials and one practice trial: 10 + 20 + 15 = 45 test points.
TRIALS = ((True, {"reward": 99.0}), (False, {"reward": 10.0}), (False, {"reward": 20.0}),
          (False, {"reward": 15.0}), (False, {"reward": None}))
RULE = Bonus(measure="reward", per_unit="0.02", cap="0.80")


def test_submitted_code_reads_the_completion_form_field() -> None:
    assert submitted_code(answer("AB12CD34")) == "AB12CD34"
    assert submitted_code(answer("")) is None
    assert submitted_code("<not xml") is None and submitted_code(None) is None


def test_roster_matches_by_assignment_then_worker_and_checks_the_code() -> None:
    sessions = [Facts("s1", "W1", "A1", "AAAA1111"), Facts("s2", "W2", None, "BBBB2222", reasons=("straight_lining",)),
                Facts("s3", "W3", "A3", "CCCC3333", status="active", reasons=("not_completed",))]
    rows = roster([sub("A1", "W1", " aaaa1111 "), sub("A2", "W2", "WRONG"), sub("A9", "W9", "ZZZZ")], sessions)
    assert [(r.submission.id if r.submission else None, r.session.session_id if r.session else None,
             r.code_ok, r.reasons) for r in rows] == [
        ("A1", "s1", True, ()),
        ("A2", "s2", False, (WRONG_CODE, "straight_lining")),
        ("A9", None, False, (WRONG_CODE,)),
        (None, "s3", False, ("not_completed",)),
    ]
    # Prolific: one code for the study, whatever the session was shown.
    prolific = roster([sub("P1", "W1", "TEAMSTUDY")], sessions[:1], expected_code="TEAMSTUDY")
    assert prolific[0].code_ok and prolific[0].reasons == ()


def test_review_approves_by_default_and_rejects_only_for_the_reasons_named() -> None:
    sessions = [Facts("s1", "W1", "A1", "C1"), Facts("s2", "W2", "A2", "C2", reasons=("failed_attention_check",)),
                Facts("s3", "W3", "A3", "C3"), Facts("s4", "W4", "A4", "C4")]
    rows = roster([sub("A1", "W1", "C1"), sub("A2", "W2", "C2"), sub("A3", "W3", "nope"),
                   sub("A4", "W4", "C4", status="Approved")], sessions)
    assert [(d.submission.id, d.action, d.grounds) for d in decisions(rows, Review())] == [
        ("A1", "approve", ()), ("A2", "approve", ()), ("A3", "approve", ())]
    strict = Review(reject_for=["wrong_completion_code", "failed_attention_check"])
    assert [(d.submission.id, d.action, d.grounds) for d in decisions(rows, strict)] == [
        ("A1", "approve", ()), ("A2", "reject", ("failed_attention_check",)),
        ("A3", "reject", (WRONG_CODE,))]


@pytest.mark.parametrize(("rule", "expected"), [
    (RULE, Decimal("0.80")),                                              # 0.02 x 45 = 0.90, capped at 0.80
    (Bonus(measure="reward", per_unit="0.01", cap="5"), Decimal("0.45")),  # 0.01 x 45
    (Bonus(measure="reward", per_unit="0.01", cap="5", trials="all"), Decimal("1.44")),  # 144 points
    (Bonus(measure="reward", per_unit="0.01", cap="5", aggregate="mean"), Decimal("0.15")),  # 45 / 3
    (Bonus(measure="reward", per_unit="0.003", cap="5"), Decimal("0.13")),  # 0.135 rounded down
    (Bonus(measure="reward", per_unit="-0.01", base="1.00", cap="5"), Decimal("0.55")),  # 1 - 0.45
    (Bonus(measure="reward", per_unit="-0.1", base="1", min="0.25", cap="5"), Decimal("0.25")),  # floor
])
def test_bonus_amount(rule: Bonus, expected: Decimal) -> None:
    assert bonus_amount(rule, TRIALS) == expected


def test_bonus_rule_names_a_real_measure_and_is_bounded() -> None:
    assert measure_total(RULE, TRIALS) == Decimal(45)
    with pytest.raises(UnknownMeasure, match="'points' is not a measure of this study's trials \\(known: reward\\)"):
        bonus_amount(Bonus(measure="points", per_unit="0.01", cap="1"), TRIALS)
    with pytest.raises(ValueError, match="more than its cap"):
        Bonus(measure="reward", per_unit="0.01", min="2", cap="1")
    with pytest.raises(ValueError, match="more than 0"):
        Bonus(measure="reward", per_unit="0.01", cap="0")
    with pytest.raises(ValueError):
        Bonus(measure="__import__('os')", per_unit="0.01", cap="1")  # a name, never code
    with pytest.raises(ValueError):
        Bonus(measure="reward", per_unit="1e3", cap="1")


def test_list_submissions_pages_through_the_hit() -> None:
    c = client()
    statuses = ["Submitted", "Approved", "Rejected"]
    with Stubber(c) as stub:
        stub.add_response("list_assignments_for_hit", {
            "Assignments": [{"AssignmentId": "A1", "WorkerId": "W1", "HITId": "HIT1", "AssignmentStatus": "Submitted",
                             "Answer": answer("C1")}], "NextToken": "page2"},
            {"HITId": "HIT1", "MaxResults": 100, "AssignmentStatuses": statuses})
        stub.add_response("list_assignments_for_hit", {
            "Assignments": [{"AssignmentId": "A2", "WorkerId": "W2", "HITId": "HIT1", "AssignmentStatus": "Approved",
                             "Answer": answer("C2")}]},
            {"HITId": "HIT1", "MaxResults": 100, "AssignmentStatuses": statuses, "NextToken": "page2"})
        subs = list_submissions(c, ["HIT1"])
        stub.assert_no_pending_responses()
    assert [(s.id, s.worker_id, s.code, s.reviewable, s.approved) for s in subs] == [
        ("A1", "W1", "C1", True, False), ("A2", "W2", "C2", False, True)]


def test_review_sends_approve_and_reject_once() -> None:
    rules = Review(reject_for=["wrong_completion_code"])
    rows = roster([sub("A1", "W1", "C1"), sub("A2", "W2", "bad")],
                  [Facts("s1", "W1", "A1", "C1"), Facts("s2", "W2", "A2", "C2")])
    plan = decisions(rows, rules)
    ledger, c = MemoryLedger(), client()
    with Stubber(c) as stub:
        stub.add_response("approve_assignment", {},
                          {"AssignmentId": "A1", "RequesterFeedback": rules.approve_feedback})
        stub.add_response("reject_assignment", {},
                          {"AssignmentId": "A2", "RequesterFeedback": rules.reject_feedback})
        out = review(c, plan, rules, ledger, study_id=STUDY, sandbox=True)
        stub.assert_no_pending_responses()
    assert [(o.submission_id, o.action, o.status) for o in out] == [("A1", "approve", "done"), ("A2", "reject", "done")]
    token = payment_token(STUDY, "mturk", True, "A2", "review")
    assert ledger.rows[token]["action"] == "reject" and ledger.rows[token]["reason"] == WRONG_CODE
    with Stubber(c) as stub:  # a rerun sends nothing (no response queued: any call would fail)
        again = review(c, plan, rules, ledger, study_id=STUDY, sandbox=True)
    assert [o.status for o in again] == ["already", "already"]


def test_bonus_is_paid_once_with_a_unique_token_per_participant() -> None:
    rows = roster([sub("A1", "W1", "C1", status="Approved"), sub("A2", "W2", "C2", status="Approved"),
                   sub("A3", "W3", "C3")],  # A3 not yet approved: no bonus
                  [Facts("s1", "W1", "A1", "C1", trials=TRIALS),
                   Facts("s2", "W2", "A2", "C2", trials=((False, {"reward": 12.0}),)),
                   Facts("s3", "W3", "A3", "C3", trials=TRIALS)])
    plans = bonus_plans(rows, RULE, Review())
    assert [(p.submission.id, p.amount) for p in plans] == [("A1", Decimal("0.80")), ("A2", Decimal("0.24"))]
    t1, t2 = (payment_token(STUDY, "mturk", False, a, "bonus") for a in ("A1", "A2"))
    assert len(t1) == 43 and t1 != t2 and t1 != payment_token(STUDY, "mturk", True, "A1", "bonus")
    ledger, c = MemoryLedger(), client()
    with Stubber(c) as stub:
        stub.add_response("send_bonus", {}, {"WorkerId": "W1", "BonusAmount": "0.80", "AssignmentId": "A1",
                                             "Reason": RULE.reason, "UniqueRequestToken": t1})
        stub.add_client_error("send_bonus", "ServiceFault", "Insufficient funds", expected_params={
            "WorkerId": "W2", "BonusAmount": "0.24", "AssignmentId": "A2", "Reason": RULE.reason,
            "UniqueRequestToken": t2})
        out = pay_bonuses(c, plans, RULE, ledger, study_id=STUDY, sandbox=False)
        stub.assert_no_pending_responses()
    assert [(o.submission_id, o.status) for o in out] == [("A1", "paid"), ("A2", "failed")]
    assert ledger.rows[t1]["status"] == "paid" and ledger.rows[t1]["amount"] == "0.80"
    # The rerun: A1 is never sent again; A2 (refused) is looked up, then resent with its token.
    with Stubber(c) as stub:
        stub.add_response("list_bonus_payments", {"BonusPayments": []}, {"AssignmentId": "A2"})
        stub.add_response("send_bonus", {}, {"WorkerId": "W2", "BonusAmount": "0.24", "AssignmentId": "A2",
                                             "Reason": RULE.reason, "UniqueRequestToken": t2})
        again = pay_bonuses(c, plans, RULE, ledger, study_id=STUDY, sandbox=False)
        stub.assert_no_pending_responses()
    assert [(o.submission_id, o.status) for o in again] == [("A1", "already"), ("A2", "paid")]


def test_a_bonus_left_pending_by_a_lost_answer_is_found_not_paid_again() -> None:
    from botocore.exceptions import EndpointConnectionError

    rows = roster([sub("A1", "W1", "C1", status="Approved")], [Facts("s1", "W1", "A1", "C1", trials=TRIALS)])
    plans = bonus_plans(rows, RULE, Review())
    ledger, c = MemoryLedger(), client()
    token = payment_token(STUDY, "mturk", False, "A1", "bonus")

    def unreachable(**_: Any) -> Any:
        raise EndpointConnectionError(endpoint_url="https://mturk-requester.us-east-1.amazonaws.com")

    c.send_bonus = unreachable  # type: ignore[method-assign]
    with pytest.raises(MTurkError, match="^the request to MTurk failed: Could not connect to the endpoint URL"):
        pay_bonuses(c, plans, RULE, ledger, study_id=STUDY, sandbox=False)
    assert ledger.rows[token]["status"] == "pending"
    c = client()
    with Stubber(c) as stub:  # MTurk did pay it: recorded, not sent again
        stub.add_response("list_bonus_payments", {"BonusPayments": [
            {"WorkerId": "W1", "BonusAmount": "0.80", "AssignmentId": "A1", "Reason": RULE.reason}]},
            {"AssignmentId": "A1"})
        out = pay_bonuses(c, plans, RULE, ledger, study_id=STUDY, sandbox=False)
        stub.assert_no_pending_responses()
    assert [o.status for o in out] == ["already"] and ledger.rows[token]["status"] == "paid"


def test_a_resent_token_mturk_has_seen_counts_as_paid() -> None:
    rows = roster([sub("A1", "W1", "C1", status="Approved")], [Facts("s1", "W1", "A1", "C1", trials=TRIALS)])
    plans = bonus_plans(rows, RULE, Review())
    ledger, c = MemoryLedger(), client()
    token = payment_token(STUDY, "mturk", False, "A1", "bonus")
    ledger.begin(token=token, action="bonus")  # an earlier run stopped after sending
    with Stubber(c) as stub:
        stub.add_response("list_bonus_payments", {"BonusPayments": []}, {"AssignmentId": "A1"})
        stub.add_client_error("send_bonus", "RequestError",
                              "The UniqueRequestToken you specified has already been used.")
        out = pay_bonuses(c, plans, RULE, ledger, study_id=STUDY, sandbox=False)
    assert [o.status for o in out] == ["already"] and ledger.rows[token]["status"] == "paid"


def test_dry_run_plans_bonuses_for_those_review_would_approve() -> None:
    rows = roster([sub("A1", "W1", "C1"), sub("A2", "W2", None)],
                  [Facts("s1", "W1", "A1", "C1", trials=TRIALS), Facts("s2", "W2", "A2", "C2", trials=TRIALS)])
    strict = Review(reject_for=["wrong_completion_code"])
    assert [p.submission.id for p in bonus_plans(rows, RULE, strict, assume_reviewed=True)] == ["A1"]
    assert bonus_plans(rows, RULE, strict) == []
