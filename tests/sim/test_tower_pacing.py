"""The exhaustion rate in studies/tasc-tower.yaml, checked against measured builds: alone a
participant reaches about 120%, with the robot's help well below 100%."""

from __future__ import annotations

import csv
import statistics

import numpy as np
import pytest

from teamstudy.core.settings import REPO_ROOT
from teamstudy.db.engine import session_factory
from teamstudy.services.export import export_all
from teamstudy.sim.runner import simulate
from teamstudy.tasks.tower.participant import DragModel
from teamstudy.study.loader import load_study


def test_a_solo_build_reaches_about_120_percent() -> None:
    params = load_study(REPO_ROOT / "studies" / "tasc-tower.yaml").task.params
    units = {"small": 1, "medium": 2, "large": 3}
    drag = DragModel()
    rng = np.random.default_rng(0)
    totals = []
    for _ in range(200):  # 14 drags: every block storage -> prep (2 units), prep -> table (1 unit)
        ms = sum(
            drag.sample_ms(rng, units[b["size"]], distance, params["speed_cap"])
            for b in params["blocks"] for distance in (2, 1)
        )
        totals.append(params["exhaustion_rate"] * ms / 1000)
    assert statistics.mean(totals) == pytest.approx(120, abs=3)


def test_a_helpful_teammate_keeps_the_meter_well_below_100(tmp_path) -> None:
    from teamstudy.db.migrate import upgrade

    url = f"sqlite:///{tmp_path / 'pace.db'}"
    upgrade(url)
    simulate(REPO_ROOT / "studies" / "tasc-tower.yaml", participants=4, seed=3, noise=0.05, database_url=url)
    with session_factory(url)() as db:
        export_all(db, tmp_path / "out")
    with open(tmp_path / "out" / "trials.csv", newline="") as fh:
        trials = [t for t in csv.DictReader(fh) if t["practice"] == "0"]
    assert len(trials) == 4 * 6 and all(t["status"] == "succeeded" for t in trials)
    assert statistics.mean(float(t["exhaustion_pct"]) for t in trials) < 80
    assert statistics.mean(int(t["human_moves"]) for t in trials) < 14 * 0.75
