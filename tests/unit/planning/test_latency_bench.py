"""The latency bench returns a row per plan and dispatcher (no timing is asserted)."""

from teamstudy.planning import latency_bench
from teamstudy.planning.latency_bench import LatencyRow, latency_lines, latency_rows
from teamstudy.planning.plan_generator import random_plan


def test_quick_bench_rows(monkeypatch) -> None:
    # Keep it small: the paper's plan and one generated plan, Chaski only.
    monkeypatch.setattr(
        latency_bench,
        "_plans",
        lambda quick: [latency_bench.paper_plan(), random_plan(0, n_activities=8)],
    )
    seen = []
    rows = latency_rows(quick=True, baseline=False, progress=seen.append)
    assert seen == rows
    assert [(r.plan, r.dispatcher) for r in rows] == [
        ("chaski-paper", "chaski"),
        ("random-0-8x2", "chaski"),
    ]
    paper = rows[0]
    assert paper.activities == 14 and paper.agents == 2 and paper.decisions > 10
    assert 0.0 <= paper.within_250ms <= 1.0 and paper.median_ms <= paper.p99_ms
    lines = latency_lines(rows)
    assert lines[0].split()[:4] == ["plan", "acts", "agents", "dispatcher"]
    assert len(lines) == 2 + len(rows)
    assert isinstance(rows[1], LatencyRow)
