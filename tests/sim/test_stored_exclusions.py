"""The exclusion verdict stored when a session completes (what assignment counts against
``per_cell``) is the one the export recomputes, for misbehaving simulated participants."""

from __future__ import annotations

from collections import Counter

from sqlalchemy import select

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.db.models import StudySession
from teamstudy.services.records import load_records
from teamstudy.sim.runner import simulate


def test_the_stored_verdict_is_the_exported_one(db_url) -> None:
    summary = simulate(REPO_ROOT / "studies" / "tasc-nav1.yaml", participants=12, seed=5, noise=0.1,
                       misbehave=0.5, database_url=db_url)
    behaviours = Counter(p.behaviour for p in summary.participants)
    assert behaviours == {None: 6, "straight_line": 2, "fail_attention": 1, "incomplete": 1, "refresh": 1,
                          "repeat_worker": 1}
    with session_factory(db_url)() as db:
        recomputed = load_records(db, study_id="tasc-nav1").reasons
        stored = {s.id: (s.included, s.exclusion_reasons) for s in db.scalars(select(StudySession))}
    assert len(stored) == 12
    assert stored == {sid: (not reasons, reasons) for sid, reasons in recomputed.items()}
    reasons = Counter(r for _, rs in stored.values() for r in rs)
    assert reasons == {"straight_lining": 2, "failed_attention_check": 1}
