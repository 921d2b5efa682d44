"""The tower MDPs solved by policy iteration, against pymdptoolbox on reduced instances (4-6 blocks:
the paper's three towers restricted to blocks 0..k-1, order kept) and against value iteration."""

from __future__ import annotations

from contextlib import contextmanager

import mdptoolbox.mdp
import mdptoolbox.util
import numpy as np
import pytest

from teamstudy.mdp import iteration_bound, policy_iteration, value_iteration
from teamstudy.tasks.tower.task import TowerTask
from tests.unit.mdp.test_value_iteration import assert_policy_tie_aware

ORDERS = ((5, 2, 1, 3, 4, 6, 0), (4, 2, 5, 1, 3, 6, 0), (2, 5, 4, 0, 6, 1, 3))
SIZES = ("small", "medium", "large", "small", "medium", "large", "medium")


def reduced(k: int) -> TowerTask:
    return TowerTask.from_params({
        "blocks": [{"color": "c", "size": s} for s in SIZES[:k]],
        "towers": [{"name": f"T{i + 1}", "order": [b for b in o if b < k]} for i, o in enumerate(ORDERS)],
    })


@contextmanager
def without_quadratic_setup(bound: int):
    """pymdptoolbox's input check and _boundIter are quadratic in states: skip both (6 blocks)."""
    check, bound_iter = mdptoolbox.util.check, mdptoolbox.mdp.ValueIteration._boundIter
    mdptoolbox.util.check = lambda *_a, **_k: None
    mdptoolbox.mdp.ValueIteration._boundIter = lambda self, _eps: setattr(self, "max_iter", bound)
    try:
        yield
    finally:
        mdptoolbox.util.check, mdptoolbox.mdp.ValueIteration._boundIter = check, bound_iter


def test_reduced_towers_keep_the_paper_order() -> None:
    assert reduced(5).spec.towers == (("T1", (2, 1, 3, 4, 0)), ("T2", (4, 2, 1, 3, 0)), ("T3", (2, 4, 0, 1, 3)))


@pytest.mark.parametrize("k", [4, 5])
def test_policy_iteration_matches_pymdptoolbox(k: int) -> None:
    for mdp in reduced(k).goal_mdps.values():
        p = list(mdp.to_stochastic().transitions)
        ref = mdptoolbox.mdp.PolicyIteration(p, mdp.reward, 0.9)
        ref.run()
        ours = policy_iteration(mdp, gamma=0.9)
        assert np.abs(ours.values - np.array(ref.V)).max() < 1e-6
        assert_policy_tie_aware(mdp, ours.policy, ref.policy, ref.V)


@pytest.mark.parametrize("k", [4, 5, 6])
def test_value_iteration_matches_pymdptoolbox(k: int) -> None:
    for mdp in reduced(k).goal_mdps.values():
        p = list(mdp.to_stochastic().transitions)
        bound = iteration_bound(mdp, gamma=0.9, epsilon=0.01)
        if k == 6:
            with without_quadratic_setup(bound):
                ref = mdptoolbox.mdp.ValueIteration(p, mdp.reward, 0.9, 0.01, 1000)
        else:
            ref = mdptoolbox.mdp.ValueIteration(p, mdp.reward, 0.9, 0.01, 1000)
            assert ref.max_iter == bound
        ref.run()
        ours = value_iteration(mdp, gamma=0.9, epsilon=0.01)
        assert ours.iterations == ref.iter
        assert np.abs(ours.values - np.array(ref.V)).max() < 1e-6


def test_policy_and_value_iteration_agree_on_the_seven_block_towers() -> None:
    task = reduced(7)
    for goal, mdp in task.goal_mdps.items():
        exact = policy_iteration(mdp, gamma=0.9)
        converged = value_iteration(mdp, gamma=0.9, epsilon=1e-12)
        assert np.abs(exact.values - converged.values).max() < 1e-9
        assert_policy_tie_aware(mdp, exact.policy, converged.policy, exact.values)
        start = task.state_index(task.initial_state())
        # From an empty table the best is the 14-move build: rewards -8, -8, -7, -7, ... then 100.
        rewards = [-8, -8] + [r for h in range(1, 7) for r in (h - 8, h - 8)]
        expected = sum(0.9**t * r for t, r in enumerate(rewards)) + 0.9**14 * 100
        assert exact.values[start] == pytest.approx(expected, abs=1e-9)
