"""Tower rules, rewards, heuristic, effort and the state space, on hand-checked cases."""

from __future__ import annotations

import numpy as np
import pytest

from teamstudy.tasks.tower import rules
from teamstudy.tasks.tower.goal_mdp import correct_runs, heuristics, state_rewards
from teamstudy.tasks.tower.pacing import TowerPacing, add_exhaustion
from teamstudy.tasks.tower.rules import TowerSpec, TowerState
from teamstudy.tasks.tower.state_space import StateSpace
from teamstudy.tasks.tower.task import TowerTask

PAPER_TOWERS = (("T1", (5, 2, 1, 3, 4, 6, 0)), ("T2", (4, 2, 5, 1, 3, 6, 0)), ("T3", (2, 5, 4, 0, 6, 1, 3)))
SIZES = ("small", "medium", "large", "small", "medium", "large", "medium")


def spec7() -> TowerSpec:
    return TowerSpec(colors=("c",) * 7, sizes=SIZES, towers=PAPER_TOWERS)


def test_action_names_and_fixed_order() -> None:
    actions = rules.all_actions(2)
    assert actions == ("idle", "place_prep:0", "place_table:0", "removeblock_table:0", "removeblock_prep:0",
                       "place_prep:1", "place_table:1", "removeblock_table:1", "removeblock_prep:1")
    assert rules.parse_action("removeblock_table:3") == ("removeblock_table", 3)
    with pytest.raises(ValueError):
        rules.parse_action("throw:3")


def test_the_table_is_a_stack() -> None:
    s = TowerState((5, 2), frozenset({1}))
    assert rules.legal_actions(s, 7) == (
        "idle", "place_prep:0", "place_table:1", "removeblock_prep:1", "removeblock_table:2",
        "place_prep:3", "place_prep:4", "place_prep:6",
    )
    assert not rules.is_legal(s, "removeblock_table:5", 7)  # under block 2
    assert rules.apply(s, "place_table:1") == TowerState((5, 2, 1), frozenset())
    assert rules.apply(s, "removeblock_table:2") == TowerState((5,), frozenset({1, 2}))
    assert s.to_json(7) == {"storage": [0, 3, 4, 6], "prep": [1], "table": [5, 2]}
    assert TowerState.from_json(s.to_json(7)) == s


def test_one_agent_builds_a_tower_in_fourteen_moves() -> None:
    spec = spec7()
    state, moves = TowerState.initial(), 0
    for block in spec.tower("T1"):
        for move in ("place_prep", "place_table"):
            action = rules.action_name(move, block)
            assert rules.is_legal(state, action, 7)
            state = rules.apply(state, action)
            moves += 1
    assert state.table == spec.tower("T1") and moves == 14


def test_state_rewards() -> None:
    spec = spec7()
    assert rules.state_reward(spec, TowerState.initial(), "T1") == -8
    assert rules.state_reward(spec, TowerState((5, 2), frozenset()), "T1") == 2 - 8
    # A correct block above a wrong one does not count: T1 wants 5, 2, 1; here 5, 1, ... .
    assert rules.state_reward(spec, TowerState((5, 1, 2), frozenset()), "T1") == 1 - 8
    assert rules.state_reward(spec, TowerState((5, 2), frozenset()), "T3") == -8
    assert rules.state_reward(spec, TowerState(spec.tower("T2"), frozenset()), "T2") == 100
    assert rules.state_reward(spec, TowerState(spec.tower("T2"), frozenset()), "T1") == 0 - 8


def test_heuristic() -> None:
    spec = spec7()
    assert rules.heuristic(spec, TowerState.initial(), "T1") == 14
    # T1 = 5, 2, 1, ...: 5 and 2 in place (0 each), 1 in prep (1), four in storage (2 each).
    assert rules.heuristic(spec, TowerState((5, 2), frozenset({1})), "T1") == 9
    # For T3 (2, 5, ...) both table blocks are at wrong heights: 2 + 2 + 1 + 8.
    assert rules.heuristic(spec, TowerState((5, 2), frozenset({1})), "T3") == 13


def test_effort() -> None:
    task = TowerTask(spec7())
    # Largest size is large (3), largest distance storage-prep (2).
    assert task.effort_table["idle"] == 0.0
    assert task.effort_table["place_prep:2"] == pytest.approx(1.0)  # large, 2 of 2
    assert task.effort_table["place_table:2"] == pytest.approx(0.5)  # large, 1 of 2
    assert task.effort_table["place_prep:0"] == pytest.approx(1 / 3)  # small, 2 of 2
    assert task.effort_table["removeblock_table:1"] == pytest.approx(2 / 3 * 1 / 2)  # medium
    assert task.effort_table["removeblock_prep:6"] == pytest.approx(2 / 3)


@pytest.mark.parametrize(("n", "states"), [(1, 3), (2, 10), (4, 168), (7, 37_200)])
def test_state_counts(n: int, states: int) -> None:
    # sum over k of P(n, k) 2^(n - k): an ordered table of k blocks, the rest in prep or storage.
    assert StateSpace(n).n_states == states


def test_vectorized_transitions_follow_the_rules() -> None:
    space = StateSpace(4)
    actions = rules.all_actions(4)
    for i in range(space.n_states):
        state = space.state(i)
        assert space.index(state) == i
        for a, name in enumerate(actions):
            legal = rules.is_legal(state, name, 4)
            assert (space.transitions[i, a] >= 0) == legal
            if legal:
                assert space.state(space.transitions[i, a]) == rules.apply(state, name)


def test_vectorized_rewards_and_heuristics_match_the_rules() -> None:
    spec = TowerSpec(colors=("c",) * 5, sizes=SIZES[:5],
                     towers=tuple((n, tuple(b for b in o if b < 5)) for n, o in PAPER_TOWERS))
    space = StateSpace(5)
    for goal in spec.goal_names:
        r, h = state_rewards(space, spec, goal), heuristics(space, spec, goal)
        runs = correct_runs(space, spec.tower(goal))
        for i in range(0, space.n_states, 7):
            s = space.state(i)
            assert r[i] == rules.state_reward(spec, s, goal)
            assert h[i] == rules.heuristic(spec, s, goal)
            assert runs[i] == rules.correct_run(s.table, spec.tower(goal))
    assert np.count_nonzero(state_rewards(space, spec, "T1") == 100) == 1


def test_pacing() -> None:
    assert add_exhaustion(10.0, 2.5, 8.0) == 30.0
    assert add_exhaustion(10.0, -1.0, 8.0) == 10.0
    with pytest.raises(ValueError):
        TowerPacing.from_params({"exhaustion_rate": -1})
