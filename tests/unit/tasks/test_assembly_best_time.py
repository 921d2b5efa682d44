"""The study's "best time so far" is about 15% below the best simulated completion time (the paper:
"approximately 15% lower than the pilot study best completion time"), measured here: 200 simulated
participants per condition (seeds 0-199) on a virtual clock, with the explicit robot and with the
greedy implicit stand-in of test_assembly.py (until the Chaski teammate plays the implicit
condition; its best time is then measured the same way)."""

from __future__ import annotations

from tests.unit.tasks.test_assembly import STUDY, adapter, play_trial

SEEDS = range(200)


def best_simulated_completion_s() -> float:
    a = adapter()
    return min(a.measures(play_trial(a, condition, seed)[0])["completion_s"]
               for condition in ("explicit", "implicit") for seed in SEEDS)


def test_best_time_is_15_percent_below_the_best_simulated_completion() -> None:
    best = best_simulated_completion_s()
    assert abs(best - 192.532) < 1e-9  # the figure the study file cites
    assert STUDY.task.params["best_time_s"] == round(0.85 * best, 1)
