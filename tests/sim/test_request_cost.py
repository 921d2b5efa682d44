"""``sim.request_cost`` (the bench's request-path rows): each request of one participant is
counted under its route kind, and its server CPU is measured, not sampled."""

from __future__ import annotations

from teamstudy.sim.request_cost import request_costs
from tests.conftest import REPO_ROOT


def test_one_participant_of_nav1_is_counted_request_by_request() -> None:
    costs = {c.kind: c for c in request_costs(REPO_ROOT / "studies" / "tasc-nav1.yaml", participants=1)}
    # Nav 1's plan: consent, instructions, practice_over, questionnaire and demographics are the
    # form pages; one practice trial and the four goals are the trials (study/page_plan.py).
    assert set(costs) == {"create", "page", "start", "move"}
    assert costs["create"].count == 1
    assert costs["page"].count == 5
    assert costs["start"].count == 5
    # The robot moves first and every goal is at least one participant move away.
    assert costs["move"].count >= 5
    # Every request costs the server some CPU (the figures themselves are the bench's, not a test's).
    for c in costs.values():
        assert c.median_ms > 0 and c.mean_ms > 0
