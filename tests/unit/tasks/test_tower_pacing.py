"""What a tower time step charges to the exhaustion meter (``charge_drag``, ``keyboard_ms``), and
the drag cap's parameter; every figure computed by hand."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from teamstudy.core.settings import REPO_ROOT
from teamstudy.study.loader import load_study
from teamstudy.tasks.tower.pacing import TowerPacing, add_exhaustion, charge_drag, keyboard_ms
from teamstudy.tasks.tower.params import TowerPacingParams


def pointer(server_ms, page_ms=None, sim_ms=None, cap_ms=10_000, pressed=True):
    return charge_drag(pressed=pressed, input="pointer", server_ms=server_ms, page_ms=page_ms,
                       sim_ms=sim_ms, keyboard_ms=None, cap_ms=cap_ms).charged_ms


@pytest.mark.parametrize(("server_ms", "page_ms", "sim_ms", "cap_ms", "charged"), [
    (1777, 1200, None, 10_000, 1200),    # the robot's animation after the release is not charged
    (1200, 1777, None, 10_000, 1200),    # a page that over-reports is held to the server's clock
    (6400, 1200, None, 10_000, 1200),    # a server outage is not charged
    (14_000, 13_950, None, 10_000, 10_000),  # the cap
    (700, None, None, 10_000, 700),      # no page report: the server's clock
    (700, 0, None, 10_000, 0),           # a zero hold (a click, no drag)
    (3, None, 1500, 10_000, 1500),       # a simulation client's drag_ms stands in for the clock
    (3, 900, 1500, 10_000, 900),         # ... and the page's report still lowers it
    (3, None, 12_000, 2000, 2000),       # ... and the cap holds for it too
])
def test_a_pointer_drag_is_charged_the_smallest_time(server_ms, page_ms, sim_ms, cap_ms, charged) -> None:
    assert pointer(server_ms, page_ms, sim_ms, cap_ms) == charged


def test_the_idle_timeout_and_a_lost_step_charge_nothing() -> None:
    assert pointer(2500, pressed=False) == 0
    lost = charge_drag(pressed=True, input="resume", server_ms=60_000, page_ms=None, sim_ms=None,
                       keyboard_ms=None, cap_ms=10_000)
    assert lost.charged_ms == 0 and lost.server_ms == 60_000


@pytest.mark.parametrize(("units", "distance", "speed_cap", "ms"), [
    (3, 2, 600, 1400),   # large, storage-prep: 280 px at 200 px/s
    (2, 2, 600, 933),    # medium, storage-prep: 280 px at 300 px/s = 0.9333 s
    (1, 1, 600, 233),    # small, prep-table: 140 px at 600 px/s = 0.2333 s
    (3, 1, 600, 700),    # large, prep-table: 140 px at 200 px/s
    (3, 0, 600, 0),      # no move (put back)
    (1, 2, 1200, 233),   # a faster cap: 280 px at 1200 px/s
])
def test_a_keyboard_move_is_priced_as_a_drag_at_the_speed_cap(units, distance, speed_cap, ms) -> None:
    assert keyboard_ms(units, distance, speed_cap) == ms


def test_a_keyboard_move_is_charged_its_price_at_most_the_clock_and_the_cap() -> None:
    def keys(by_keys, cap_ms=10_000, server_ms=9000):
        return charge_drag(pressed=True, input="keyboard", server_ms=server_ms, page_ms=None, sim_ms=None,
                           keyboard_ms=by_keys, cap_ms=cap_ms)

    assert keys(1400).charged_ms == 1400
    assert keys(1400, cap_ms=1000).charged_ms == 1000
    assert keys(1400, server_ms=100).charged_ms == 100  # a quick step costs no more than it took
    assert keys(1400).to_json() == {"input": "keyboard", "server_ms": 9000, "page_ms": None,
                                    "sim_ms": None, "keyboard_ms": 1400, "cap_ms": 10_000,
                                    "charged_ms": 1400}


def test_the_meter_adds_rate_times_charged_seconds() -> None:
    assert add_exhaustion(80.0, 1.2, 8.2) == pytest.approx(89.84)
    assert add_exhaustion(80.0, 10.0, 8.2) == pytest.approx(162.0)  # a 14 s hold, charged the cap


def test_the_drag_cap_defaults_to_ten_seconds_and_is_checked() -> None:
    assert TowerPacing().cap_ms == 10_000
    assert TowerPacingParams.model_validate({"drag_cap_s": 2.5}).pacing().cap_ms == 2500
    for bad in (0, -1, 601, float("inf"), "10"):
        with pytest.raises(ValidationError):
            TowerPacingParams.model_validate({"drag_cap_s": bad})
    shipped = TowerPacing.from_params(load_study(REPO_ROOT / "studies" / "tasc-tower.yaml").task.params)
    assert shipped.drag_cap_s == 10.0


def test_the_shipped_instructions_name_every_legal_move_and_the_study_s_own_times() -> None:
    """Issue 8 point 4: the participant is told every move the rules allow (prep -> storage was
    missing), and the times the instructions give are the study's own."""
    from teamstudy.core.settings import REPO_ROOT
    from teamstudy.study.loader import load_study
    from teamstudy.tasks.tower.rules import MOVE_AREAS

    study = load_study(REPO_ROOT / "studies" / "tasc-tower.yaml")
    text = " ".join(study.instructions)
    # How the instructions word each move of the rules (from -> to).
    wording = {
        ("storage", "prep"): "storage to prep",
        ("prep", "table"): "prep onto the top of the table",
        ("table", "prep"): "the top block of the table back to prep",
        ("prep", "storage"): "prep back to storage",
    }
    assert set(wording) == set(MOVE_AREAS.values())
    for move in MOVE_AREAS.values():
        assert wording[move] in text, move
    params = study.task.params
    assert f"wait for {params['idle_timeout_s']} seconds" in text
    assert f"at most {params['drag_cap_s']} seconds per move" in text
