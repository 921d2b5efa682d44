"""Our sessions as review and bonus see them, the payments table as the ledger (a bonus paid once
across runs, on SQLite and PostgreSQL), and the export's payments.csv, entries.csv and completion
codes."""

from __future__ import annotations

import csv
from datetime import datetime
from decimal import Decimal

import boto3
from botocore.stub import Stubber
from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import Payment, StudySession, Trial
from teamstudy.recruitment.mturk import pay_bonuses
from teamstudy.recruitment.payments import bonus_plans, payment_token
from teamstudy.recruitment.roster import Submission, roster
from teamstudy.services.export import ENTRY_COLUMNS, PAYMENT_COLUMNS, export_all, pseudonym
from teamstudy.services.payment_records import DbLedger, payable_sessions
from teamstudy.study.schema import Bonus, Review

RULE = Bonus(measure="reward", per_unit="0.01", cap="2.00")


def two_workers(client, db_url) -> tuple[str, str]:
    """W1 (completed, test rewards 40 + 35, a practice 90) and W2 (still playing) on HIT1; then W1
    tries again with another assignment and is turned away."""
    ids = []
    for worker, assignment in (("W1", "A1"), ("W2", "A2")):
        r = client.post("/api/studies/tasc-nav1/sessions", json={
            "worker_id": worker, "platform": "mturk", "assignment_id": assignment, "hit_id": "HIT1"})
        assert r.status_code == 201, r.text
        ids.append(r.json()["session_id"])
    again = client.post("/api/studies/tasc-nav1/sessions", json={
        "worker_id": "W1", "platform": "mturk", "assignment_id": "A9", "hit_id": "HIT1"})
    assert again.status_code == 403
    with session_factory(db_url)() as db:
        s1 = db.get(StudySession, ids[0])
        s1.status = "completed"
        trials = db.scalars(select(Trial).where(Trial.session_id == ids[0]).order_by(Trial.trial_index)).all()
        practice = [t for t in trials if t.practice]
        test = [t for t in trials if not t.practice]
        practice[0].reward = 90.0
        test[0].reward, test[1].reward = 40.0, 35.0
        db.commit()
    return ids[0], ids[1]


def test_payable_sessions_carry_ids_codes_reasons_and_measures(client, db_url) -> None:
    s1, s2 = two_workers(client, db_url)
    with session_factory(db_url)() as db:
        sessions = {s.session_id: s for s in payable_sessions(db, "tasc-nav1", "mturk")}
        codes = {s.id: s.completion_code for s in db.scalars(select(StudySession))}
    assert sessions.keys() == {s1, s2}
    one, two = sessions[s1], sessions[s2]
    assert (one.worker_id, one.submission_id, one.group_id, one.status) == ("W1", "A1", "HIT1", "completed")
    assert one.completion_code == codes[s1] and len(codes[s1]) == 8
    assert "not_completed" in two.reasons and "not_completed" not in one.reasons
    rewards = [(practice, m["reward"]) for practice, m in one.trials if m["reward"] is not None]
    assert sorted(rewards) == [(False, 35.0), (False, 40.0), (True, 90.0)]
    with session_factory(db_url)() as db:
        assert payable_sessions(db, "tasc-nav1", "prolific") == []


def test_a_bonus_is_recorded_and_paid_once_across_runs(client, db_url, tmp_path) -> None:
    s1, _ = two_workers(client, db_url)
    mturk = boto3.client("mturk", region_name="us-east-1", aws_access_key_id="x", aws_secret_access_key="y")
    with session_factory(db_url)() as db:
        sessions = payable_sessions(db, "tasc-nav1", "mturk")
        code = next(s.completion_code for s in sessions if s.session_id == s1)
        submissions = [Submission("A1", "W1", "HIT1", "Approved", code, "", reviewable=False, approved=True)]
        plans = bonus_plans(roster(submissions, sessions), RULE, Review())
        assert [(p.session_id, p.total, p.amount) for p in plans] == [(s1, Decimal(75), Decimal("0.75"))]
        token = payment_token("tasc-nav1", "mturk", False, "A1", "bonus")
        for run in range(2):  # the second run sends nothing
            with Stubber(mturk) as stub:
                if run == 0:
                    stub.add_response("send_bonus", {}, {
                        "WorkerId": "W1", "BonusAmount": "0.75", "AssignmentId": "A1",
                        "Reason": RULE.reason, "UniqueRequestToken": token})
                out = pay_bonuses(mturk, plans, RULE, DbLedger(db), study_id="tasc-nav1", sandbox=False)
                stub.assert_no_pending_responses()
            assert [o.status for o in out] == ["paid" if run == 0 else "already"]
        rows = db.scalars(select(Payment)).all()
        assert [(r.token, r.session_id, r.action, r.amount, r.status) for r in rows] == [
            (token, s1, "bonus", "0.75", "paid")]
        export_all(db, tmp_path, study_id="tasc-nav1", key=b"k")
    with open(tmp_path / "payments.csv", newline="", encoding="utf-8") as fh:
        payments = list(csv.DictReader(fh))
    assert list(payments[0]) == PAYMENT_COLUMNS
    p = payments[0]
    assert (p["session_id"], p["platform"], p["sandbox"], p["action"], p["amount"], p["status"]) == (
        s1, "mturk", "0", "bonus", "0.75", "paid")
    assert p["worker_id"] == pseudonym(b"k", "W1") and p["submission_id"] == pseudonym(b"k", "A1")
    # The times as every other file writes them (services/export.py's _iso).
    assert datetime.fromisoformat(p["updated_at"]) >= datetime.fromisoformat(p["created_at"])
    with open(tmp_path / "participants.csv", newline="", encoding="utf-8") as fh:
        people = {r["session_id"]: r for r in csv.DictReader(fh)}
    assert people[s1]["completion_code"] == code
    assert p["participant_id"] == people[s1]["participant_id"]
    with open(tmp_path / "entries.csv", newline="", encoding="utf-8") as fh:
        entries = list(csv.DictReader(fh))
    assert list(entries[0]) == ENTRY_COLUMNS
    assert [(e["outcome"], e["session_id"], e["platform"], e["worker_id"], e["assignment_id"])
            for e in entries] == [("refused_without_resume_key", s1, "mturk", pseudonym(b"k", "W1"),
                                   pseudonym(b"k", "A9"))]


def test_a_sandbox_entry_is_known_as_one(client, db_url) -> None:
    from fastapi.testclient import TestClient

    for worker, origin in (("WS", "https://workersandbox.mturk.com"), ("WP", "https://www.mturk.com")):
        r = TestClient(client.app).post("/s/tasc-nav1/start", follow_redirects=False, data={
            "workerId": worker, "assignmentId": f"A-{worker}", "hitId": "H", "turkSubmitTo": origin})
        assert r.status_code in (302, 303), r.text
    with session_factory(db_url)() as db:
        assert {s.worker_id: s.sandbox for s in payable_sessions(db, "tasc-nav1", "mturk")} == {
            "WS": True, "WP": False}
