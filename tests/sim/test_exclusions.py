"""150 simulated nav 1 participants, some misbehaving, through the real HTTP API on SQLite and on
PostgreSQL: the cells come out balanced and the exclusion flags match the misbehaviour exactly."""

from __future__ import annotations

import csv
from collections import Counter

from sqlalchemy import select

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.db.models import EntryLog
from teamstudy.services.export import export_all, pseudonym
from teamstudy.sim.runner import simulate

EXPECTED = {
    None: "",
    "straight_line": "straight_lining",
    "fail_attention": "failed_attention_check",
    "incomplete": "incomplete_questionnaire",
    "refresh": "",
    "repeat_worker": "",
}


def test_balanced_cells_and_exact_exclusions(db_url, tmp_path) -> None:
    summary = simulate(REPO_ROOT / "studies" / "tasc-nav1.yaml", participants=150, seed=8, noise=0.1,
                       misbehave=0.2, database_url=db_url)
    behaviours = Counter(p.behaviour for p in summary.participants)
    assert behaviours == {None: 120, "straight_line": 6, "fail_attention": 6, "incomplete": 6,
                          "refresh": 6, "repeat_worker": 6}
    assert all(p.turned_away_again for p in summary.participants if p.behaviour == "repeat_worker")
    key = b"test-key"
    with session_factory(db_url)() as db:
        result = export_all(db, tmp_path / "out", key=key)
        turned_away = db.scalars(select(EntryLog).where(EntryLog.outcome == "turned_away")).all()
    assert result.sessions == 150 and result.excluded == 18
    assert len(turned_away) == 6
    with open(tmp_path / "out" / "participants.csv", newline="") as fh:
        rows = {r["session_id"]: r for r in csv.DictReader(fh)}
    for p in summary.participants:
        row = rows[p.session_id]
        assert row["exclusion_reasons"] == EXPECTED[p.behaviour], (p.behaviour, row["exclusion_reasons"])
        assert row["excluded"] == ("1" if EXPECTED[p.behaviour] else "0")
        assert row["status"] == "completed" and row["simulated"] == "1"
        assert row["worker_id"] == pseudonym(key, p.worker_id) != p.worker_id
    cells = Counter(r["cell"] for r in rows.values())
    assert set(cells) == {"value", "equal", "legibility"}
    assert max(cells.values()) - min(cells.values()) <= 1
    with open(tmp_path / "out" / "survey.csv", newline="") as fh:
        survey = list(csv.DictReader(fh))
    texts = [r["text"] for r in survey if r["text"]]
    assert not any(t.startswith(("=", "+", "-", "@")) for t in texts)
