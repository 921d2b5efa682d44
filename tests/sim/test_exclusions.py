"""75 simulated nav 1 participants, some misbehaving, through the real HTTP API on SQLite and on
PostgreSQL: the cells come out balanced and the exclusion flags match the misbehaviour exactly.

Nav 1's questionnaire is required (the default), so a participant who leaves items blank is
refused and prompted, answers them, and is not excluded; the incomplete_questionnaire rule is
exercised on a copy of the study whose questionnaire says ``required: false``."""

from __future__ import annotations

import csv
from collections import Counter

from sqlalchemy import select

import re

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.db.models import EntryLog
from teamstudy.services.export import export_all, pseudonym
from teamstudy.sim.runner import simulate

EXPECTED = {
    None: "",
    "straight_line": "straight_lining",
    "fail_attention": "failed_attention_check",
    "incomplete": "",  # prompted by the server, it answered the blanks
    "refresh": "",
    "repeat_worker": "",
}


def test_balanced_cells_and_exact_exclusions(db_url, tmp_path) -> None:
    summary = simulate(REPO_ROOT / "studies" / "tasc-nav1.yaml", participants=75, seed=8, noise=0.1,
                       misbehave=0.2, database_url=db_url)
    behaviours = Counter(p.behaviour for p in summary.participants)
    assert behaviours == {None: 60, "straight_line": 3, "fail_attention": 3, "incomplete": 3,
                          "refresh": 3, "repeat_worker": 3}
    assert all(p.turned_away_again for p in summary.participants if p.behaviour == "repeat_worker")
    # Each incomplete participant was refused once per questionnaire, the two blanks named.
    for p in summary.participants:
        if p.behaviour == "incomplete":
            assert p.prompts == ["Please answer every statement before you continue. Not answered yet "
                                 "(2): “The robot perceived accurately which goal I was driving to.”, "
                                 "“The robot did not understand what I was trying to accomplish.”"]
        else:
            assert p.prompts == []
    key = b"test-key"
    with session_factory(db_url)() as db:
        result = export_all(db, tmp_path / "out", key=key)
        turned_away = db.scalars(select(EntryLog).where(EntryLog.outcome == "turned_away")).all()
    assert result.sessions == 75 and result.excluded == 6
    assert len(turned_away) == 3
    with open(tmp_path / "out" / "participants.csv", newline="") as fh:
        rows = {r["session_id"]: r for r in csv.DictReader(fh)}
    for p in summary.participants:
        row = rows[p.session_id]
        assert row["exclusion_reasons"] == EXPECTED[p.behaviour], (p.behaviour, row["exclusion_reasons"])
        assert row["excluded"] == ("1" if EXPECTED[p.behaviour] else "0")
        assert row["status"] == "completed" and row["simulated"] == "1"
        assert row["worker_id"] == pseudonym(key, p.worker_id) != p.worker_id
    # Assignment balances included participants (an excluded completion frees its place).
    cells = Counter(r["cell"] for r in rows.values() if r["excluded"] == "0")
    assert set(cells) == {"value", "equal", "legibility"}
    assert max(cells.values()) - min(cells.values()) <= 1
    with open(tmp_path / "out" / "survey.csv", newline="") as fh:
        survey = list(csv.DictReader(fh))
    texts = [r["text"] for r in survey if r["text"]]
    assert not any(t.startswith(("=", "+", "-", "@")) for t in texts)


def test_blank_optional_items_pass_and_are_flagged_incomplete(db_url, tmp_path) -> None:
    """The same study with ``questionnaire.required: false``: blanks are accepted, and flagged."""
    text = (REPO_ROOT / "studies" / "tasc-nav1.yaml").read_text()
    optional = re.sub(r"^questionnaire:\n", "questionnaire:\n  required: false\n", text, flags=re.M)
    assert optional != text
    (tmp_path / "study").mkdir()
    study = tmp_path / "study" / "tasc-nav1.yaml"
    study.write_text(optional)
    summary = simulate(study, participants=10, seed=3, noise=0.1, misbehave=0.5, database_url=db_url)
    assert Counter(p.behaviour for p in summary.participants)["incomplete"] == 1
    with session_factory(db_url)() as db:
        export_all(db, tmp_path / "out", key=b"k")
    with open(tmp_path / "out" / "participants.csv", newline="") as fh:
        rows = {r["session_id"]: r for r in csv.DictReader(fh)}
    for p in summary.participants:
        assert p.prompts == []
        wanted = "incomplete_questionnaire" if p.behaviour == "incomplete" else EXPECTED[p.behaviour]
        assert rows[p.session_id]["exclusion_reasons"] == wanted, p.behaviour
    with open(tmp_path / "out" / "survey.csv", newline="") as fh:
        answered = {r["item_id"] for r in csv.DictReader(fh)
                    if r["row_type"] == "item" and r["page"] == "questionnaire"
                    and r["session_id"] == next(p.session_id for p in summary.participants if p.behaviour == "incomplete")}
    assert "mr1" not in answered and "mr2" not in answered and "mr3" in answered
