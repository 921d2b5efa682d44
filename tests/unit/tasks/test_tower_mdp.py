"""The tower MDPs solved by policy iteration, against pymdptoolbox on reduced instances (4-6 blocks:
the paper's three towers restricted to blocks 0..k-1, order kept) and against value iteration."""

from __future__ import annotations

from contextlib import contextmanager

import mdptoolbox.mdp
import mdptoolbox.util
import numpy as np
import pytest

from teamstudy.mdp import iteration_bound, policy_iteration, value_iteration
from teamstudy.mdp.model import Candidates
from teamstudy.tasks.tower.goal_mdp import build_policy, correct_runs
from teamstudy.tasks.tower.rules import TowerState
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


@pytest.mark.parametrize("k", [1, 3, 5, 6])
def test_the_legal_moves_are_the_dense_transitions_by_slot(k: int) -> None:
    """StateSpace.legal_moves, built move by move, is the slot layout of every legal pair of the
    dense transitions (and the terminal's idle)."""
    space = reduced(k).space
    t = space.transitions
    state, action = np.nonzero(t >= 0)
    terminal = np.array([space.terminal])
    expected = Candidates.from_pairs(np.concatenate((state, terminal)), np.append(action, 0),
                                     np.concatenate((t[state, action], terminal)), np.zeros(state.size + 1))
    got = space.legal_moves
    for field in ("order", "offsets", "state", "action", "next_state", "reward"):
        assert np.array_equal(getattr(got, field), getattr(expected, field)), field


@pytest.mark.parametrize("k", [4, 6])
def test_the_goal_candidates_give_the_dense_bellman_maximum_bit_for_bit(k: int) -> None:
    for seed, mdp in enumerate(reduced(k).goal_mdps.values()):
        values = np.random.default_rng(seed).normal(size=mdp.n_states) * 50
        q = mdp.reward + 0.9 * values[mdp.next_state]
        assert mdp.known_candidates is not None
        policy, best = mdp.known_candidates.greedy(values, 0.9)
        assert np.array_equal(policy, q.argmax(axis=1)) and np.array_equal(best, q.max(axis=1))
        dense_pairs = Candidates.of(mdp.next_state, mdp.reward, max_share=1.0)
        assert dense_pairs is not None
        assert all(np.array_equal(x, y) for x, y in zip(dense_pairs.greedy(values, 0.9), (policy, best)))


def test_the_shortest_build_by_hand() -> None:
    task = reduced(3)  # T1 stacks 2, 1, 0; T2 2, 1, 0 as well; T3 2, 0, 1
    policy = build_policy(task.space, (2, 1, 0), correct_runs(task.space, (2, 1, 0)))
    actions = task.actions

    def chosen(table, prep):
        return actions[policy[task.state_index(TowerState(table, frozenset(prep)))]]

    assert chosen((), ()) == "place_prep:2"
    assert chosen((), (2,)) == "place_table:2"
    assert chosen((2, 0), (1,)) == "removeblock_table:0"  # 0 is wrong at height 1: it comes off first
    assert chosen((1, 2), ()) == "removeblock_table:2"
    assert chosen((2,), (0,)) == "place_prep:1"  # the next level's block, not the one in prep
    assert chosen((2, 1, 0), ()) == "idle"  # the goal: every action leads to the terminal
    assert policy[task.space.terminal] == 0


@pytest.mark.parametrize("k", [5, 6])
def test_policy_iteration_equals_pymdptoolbox_converged_value_iteration(k: int) -> None:
    """From the shortest build, one evaluation and one improvement: the values are pymdptoolbox's
    value iteration run to epsilon 1e-12, within 1e-9."""
    for mdp in reduced(k).goal_mdps.values():
        ours = policy_iteration(mdp, gamma=0.9)
        assert (ours.iterations, ours.stopped_by) == (1, "policy_stable")
        bound = iteration_bound(mdp, gamma=0.9, epsilon=1e-12)
        with without_quadratic_setup(bound):
            ref = mdptoolbox.mdp.ValueIteration(list(mdp.to_stochastic().transitions), mdp.reward, 0.9, 1e-12, 10_000)
        ref.run()
        assert np.abs(ours.values - np.array(ref.V)).max() < 1e-9
        assert_policy_tie_aware(mdp, ours.policy, ref.policy, ref.V)


def test_policy_and_value_iteration_agree_on_eight_blocks() -> None:
    """The 297,857-state towers (the paper's three, an eighth large block on top), solved without
    their dense arrays: our value iteration to epsilon 1e-12 agrees within 1e-9, and the start is
    worth the 16-move build."""
    task = TowerTask.from_params({
        "blocks": [{"color": "c", "size": s} for s in (*SIZES, "large")],
        "towers": [{"name": f"T{i + 1}", "order": [*o, 7]} for i, o in enumerate(ORDERS)],
    })
    start = task.state_index(task.initial_state())
    rewards = [-8, -8] + [r for h in range(1, 8) for r in (h - 8, h - 8)]
    expected = sum(0.9**t * r for t, r in enumerate(rewards)) + 0.9**16 * 100
    for mdp in task.goal_mdps.values():
        exact = policy_iteration(mdp, gamma=0.9)
        assert exact.iterations == 1 and mdp._dense is None
        assert exact.values[start] == pytest.approx(expected, abs=1e-9)
        converged = value_iteration(mdp, gamma=0.9, epsilon=1e-12)
        assert np.abs(exact.values - converged.values).max() < 1e-9


def test_an_absurd_offset_keeps_the_dense_formulation() -> None:
    """With R(s) below ILLEGAL_MOVE_REWARD an illegal move (staying put at -1e6) beats idle: the
    goal MDP is then the dense one, solved as before, not the legal moves alone."""
    params = {"blocks": [{"color": "c", "size": "small"}] * 2, "towers": [{"name": "T", "order": [0, 1]}],
              "reward_offset": 2e6}
    mdp = TowerTask.from_params(params).goal_mdps["T"]
    assert mdp.known_candidates is None
    solution = policy_iteration(mdp, gamma=0.9)
    converged = value_iteration(mdp, gamma=0.9, epsilon=1e-12)
    assert np.abs(solution.values - converged.values).max() < 1e-9 * 1e7
    # The empty table: the 4-move build (rewards -2e6, -2e6, 1 - 2e6, 1 - 2e6, then 100) still
    # beats an illegal move forever (-1e6 / 0.1 = -1e7).
    build = -2e6 * (1 + 0.9 + 0.81 + 0.729) + 0.81 + 0.729 + 0.9**4 * 100
    assert solution.values[0] == pytest.approx(build, abs=1e-6)
