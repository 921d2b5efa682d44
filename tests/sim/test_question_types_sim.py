"""Simulated participants answer every question type and take the quiz (issue 11 §3): 10 of the
example study question-types.yaml, two misbehaving, through the real HTTP API. Every answer the
server stored is one it takes (an option's value, a number in its bounds, a text within its
length); the careful pass the quiz at once, the misbehaving fail once (their first question wrong)
and pass the second time, and quiz.csv carries every attempt."""

from __future__ import annotations

import csv
from collections import Counter

from sqlalchemy import select

from teamstudy.db.engine import session_factory
from teamstudy.db.models import QuizAttempt, Response, StudySession
from teamstudy.services.export import export_all
from teamstudy.sim.runner import simulate
from tests.utils import EXAMPLES


def test_simulated_participants_answer_every_type_and_the_quiz(db_url, tmp_path) -> None:
    summary = simulate(EXAMPLES / "question-types.yaml", participants=10, seed=3, misbehave=0.2,
                       database_url=db_url)
    behaviours = {p.session_id: p.behaviour for p in summary.participants}
    assert Counter(behaviours.values()) == {None: 8, "straight_line": 1, "fail_attention": 1}
    with session_factory(db_url)() as db:
        sessions = db.scalars(select(StudySession)).all()
        assert sorted(s.status for s in sessions) == ["completed"] * 10
        attempts = db.scalars(select(QuizAttempt).order_by(QuizAttempt.session_id, QuizAttempt.attempt)).all()
        answers = db.scalars(select(Response)).all()
    tries = Counter(a.session_id for a in attempts)
    for sid, behaviour in behaviours.items():
        assert tries[sid] == (1 if behaviour is None else 2)
    assert {tuple(a.wrong) for a in attempts if not a.passed} == {("quiz_goal",)}
    assert all(a.passed for a in attempts if tries[a.session_id] == a.attempt)
    by_item: dict[str, list] = {}
    for r in answers:
        by_item.setdefault(r.item_id, []).append((r.value, r.text))
    assert {v for v, _ in by_item["helped"]} <= {0, 1, 2} and len(by_item["helped"]) == 10
    assert all(t and set(t.split(",")) <= {"1", "2", "3"} for _, t in by_item["noticed"])
    assert all(1 <= v <= 50 for v, _ in by_item["rounds"])
    assert all(0 <= float(t) <= 60 for _, t in by_item["minutes"])
    assert all(len(t) <= 20 for _, t in by_item["one_word"]) and len(by_item["one_word"]) == 10
    assert all(len(t) <= 300 for _, t in by_item["comments"])
    with session_factory(db_url)() as db:
        export_all(db, tmp_path)
    with open(tmp_path / "quiz.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3 * (8 + 2 * 2)  # three questions per attempt
    assert sum(r["correct"] == "0" for r in rows) == 2
