"""Policy iteration against hand-computed values and against pymdptoolbox."""

from __future__ import annotations

import mdptoolbox.mdp as reference
import numpy as np
import pytest

from teamstudy.mdp import DeterministicMDP, policy_iteration, value_iteration
from tests.unit.mdp.cases import navigation_mdps, random_deterministic, random_stochastic
from tests.unit.mdp.test_value_iteration import assert_policy_tie_aware


def run_reference(mdp):
    stochastic = mdp.to_stochastic() if isinstance(mdp, DeterministicMDP) else mdp
    pi = reference.PolicyIteration(list(stochastic.transitions), stochastic.reward, 0.9)
    pi.run()
    return pi


def test_two_state_hand_example() -> None:
    # State 0: stay (+1) or go to 1 (+0); state 1: stay (+2). V(1) = 2 / 0.1 = 20;
    # going: 0 + 0.9 * 20 = 18 > staying forever 1 / 0.1 = 10, so policy(0) = go.
    next_state = np.array([[0, 1], [1, 1]])
    reward = np.array([[1.0, 0.0], [2.0, 2.0]])
    solution = policy_iteration(DeterministicMDP(next_state, reward))
    assert solution.values == pytest.approx([18.0, 20.0], abs=1e-12)
    assert solution.policy.tolist() == [1, 0]
    # Starts greedy for V = 0 (stay in 0, earning 1), improves once, then is stable.
    assert solution.iterations == 2
    assert solution.stopped_by == "policy_stable"


@pytest.mark.parametrize("name", list(navigation_mdps()))
def test_navigation_mdps_match_pymdptoolbox(name: str) -> None:
    mdp = navigation_mdps()[name]
    ours = policy_iteration(mdp)
    pi = run_reference(mdp)
    assert np.abs(ours.values - np.array(pi.V)).max() < 1e-6
    assert_policy_tie_aware(mdp, ours.policy, pi.policy, pi.V)


@pytest.mark.parametrize("seed", range(6))
def test_random_mdps_match_pymdptoolbox(seed: int) -> None:
    for mdp in (random_deterministic(seed), random_stochastic(seed)):
        ours = policy_iteration(mdp)
        pi = run_reference(mdp)
        assert np.abs(ours.values - np.array(pi.V)).max() < 1e-6
        assert_policy_tie_aware(mdp, ours.policy, pi.policy, pi.V)


def test_policy_and_value_iteration_agree_on_navigation() -> None:
    for mdp in navigation_mdps().values():
        exact = policy_iteration(mdp).values
        approx = value_iteration(mdp).values
        assert np.abs(exact - approx).max() < 0.01  # value iteration is epsilon-optimal
