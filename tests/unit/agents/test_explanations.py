"""Each teammate's explanation hook (agents/*/explanation.py) turns a stored decision into tables
holding the stored values, the chosen row marked; a decision a hook cannot read falls back to
one key-value table (services/replay.py)."""

from __future__ import annotations

from teamstudy.agents.registry import AGENTS
from teamstudy.services.replay import explanation_of

TASC = {"belief": {"A": 0.75, "B": 0.25}, "robot_goal": "A", "predicted_human_action": "idle",
        "candidates": {"idle": {"legibility": 0.5, "effort": 0.0, "value": 0.5, "score": 0.5},
                       "N": {"legibility": 0.8, "effort": 0.5, "value": 0.35, "score": 0.6}},
        "chosen": "N"}


def test_tasc_belief_prediction_and_candidates() -> None:
    summary, belief, candidates = AGENTS["tasc"].explain(TASC, None)
    assert summary.rows == (("robot's goal", "A"), ("predicted human action", "idle"), ("chosen action", "N"))
    assert belief.rows == (("A", 0.75), ("B", 0.25)) and belief.marked == 0
    assert candidates.columns == ("action", "legibility", "effort", "value", "score")
    assert candidates.rows == (("idle", 0.5, 0.0, 0.5, 0.5), ("N", 0.8, 0.5, 0.35, 0.6)) and candidates.marked == 1


def test_chaski_candidates_with_their_idle_bounds() -> None:
    decision = {"activity": "fetch:x", "begin_ms": 0, "ask_again_ms": None, "t_ms": 0, "explanation": {
        "t": 0.0, "next_decision_at": 26.0, "completable": True, "replanned": [], "choice": 1, "candidates": [
            {"action": "begin", "activity": "fetch:y", "until": None, "idle_bound": 3.5, "feasible": True, "exact": True},
            {"action": "begin", "activity": "fetch:x", "until": None, "idle_bound": 0.0, "feasible": True, "exact": False}]}}
    decision_table, executive, candidates = AGENTS["chaski"].explain(decision, {"say": "I'm getting X."})
    assert decision_table.rows == (("activity", "fetch:x"), ("begin_ms", 0), ("ask_again_ms", None), ("t_ms", 0),
                                   ("say", "I'm getting X."))
    assert executive.rows == (("t", 0.0), ("next_decision_at", 26.0), ("completable", True), ("replanned", ""))
    assert candidates.rows == (("begin", "fetch:y", None, 3.5, True, True), ("begin", "fetch:x", None, 0.0, True, False))
    assert candidates.marked == 1


def test_tercio_allocation_and_schedule_in_start_order() -> None:
    decision = {"authority": "semi", "makespans_s": [119.9], "chosen_by": {"k1.fetch": "participant", "k2.fetch": "co-leader"},
                "picks": {"k1.fetch": "subject"},
                "plan": {"agent_of": {"k1.fetch": "subject", "k2.fetch": "co-leader"},
                         "start": {"k1.fetch": 51.2, "k2.fetch": 20.4}, "finish": {"k1.fetch": 60.8, "k2.fetch": 30.6},
                         "not_before": 20.4}}
    run, schedule, plan = AGENTS["tercio"].explain(decision, None)
    assert run.rows == (("authority", "semi"), ("makespans_s", "119.9"))
    assert schedule.rows == (("k2.fetch", "co-leader", "co-leader", 20.4, 30.6), ("k1.fetch", "subject", "participant", 51.2, 60.8))
    assert plan.rows == (("not_before", 20.4),)


def test_a_teammate_without_a_hook_or_an_unreadable_decision_gets_one_table() -> None:
    (table,) = explanation_of("explicit", {"rule": "commanded", "command": "blue"}, None)
    assert (table.caption, table.rows) == ("Decision", (("rule", "commanded"), ("command", "blue")))
    (table,) = explanation_of("tasc", {"chosen": "N"}, None)  # no candidates: an older shape
    assert table.rows == (("chosen", "N"),)
    assert explanation_of("tasc", None, None) == []
