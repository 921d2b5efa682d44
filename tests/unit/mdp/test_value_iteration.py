"""Value iteration against hand-computed values and against pymdptoolbox."""

from __future__ import annotations

import mdptoolbox.mdp as reference
import numpy as np
import pytest
import scipy.sparse as sp

from teamstudy.mdp import DeterministicMDP, StochasticMDP, iteration_bound, value_iteration
from teamstudy.mdp.bellman import q_values
from tests.unit.mdp.cases import navigation_mdps, random_deterministic, random_stochastic


def assert_policy_tie_aware(mdp, policy, other_policy, values, gamma=0.9, gap=1e-9):
    """Policies agree where the best action is unique; elsewhere both pick a maximizer."""
    q = q_values(mdp, np.asarray(values), gamma)
    best = q.max(axis=1)
    maximizers = q >= best[:, None] - gap
    rows = np.arange(q.shape[0])
    assert maximizers[rows, policy].all()
    assert maximizers[rows, other_policy].all()
    unique = maximizers.sum(axis=1) == 1
    assert (np.asarray(policy)[unique] == np.asarray(other_policy)[unique]).all()


def run_reference(mdp):
    stochastic = mdp.to_stochastic() if isinstance(mdp, DeterministicMDP) else mdp
    vi = reference.ValueIteration(list(stochastic.transitions), stochastic.reward, 0.9, 0.01, 1000)
    vi.run()
    return vi


def test_pymdptoolbox_docstring_example() -> None:
    # The two-state example of mdptoolbox's ValueIteration docstring: V and policy are given there.
    p = [sp.csr_matrix([[0.5, 0.5], [0.8, 0.2]]), sp.csr_matrix([[0.0, 1.0], [0.1, 0.9]])]
    mdp = StochasticMDP(tuple(p), np.array([[5.0, 10.0], [-1.0, 2.0]]))
    solution = value_iteration(mdp, gamma=0.9)
    assert solution.values == pytest.approx([40.048625392716815, 33.65371175967546], abs=1e-12)
    assert solution.policy.tolist() == [1, 0]
    assert solution.iterations == 26


def test_single_state_stops_after_one_sweep() -> None:
    # The span of a one-state difference is 0, so MDPToolbox's rule stops after the first sweep.
    mdp = DeterministicMDP(np.array([[0]]), np.array([[1.0]]))
    solution = value_iteration(mdp)
    assert solution.values.tolist() == [1.0]
    assert solution.iterations == 1
    assert solution.stopped_by == "epsilon"


def test_chain_values_are_discounted_rewards() -> None:
    # 0 -> 1 -> 2 (absorbing, reward 0); each move earns -1 and entering... state 1 earns 10.
    next_state = np.array([[1], [2], [2]])
    reward = np.array([[-1.0], [10.0], [0.0]])
    solution = value_iteration(DeterministicMDP(next_state, reward))
    assert solution.values.tolist() == pytest.approx([-1 + 0.9 * 10, 10.0, 0.0])


def test_iteration_bound_matches_closed_form() -> None:
    # Nav 1 goal A: span of the first sweep is 100 - (-1) = 101 (goal reward vs. step cost);
    # k = 1 because no column of P is reached from every state-action pair.
    mdp = navigation_mdps()["nav1-A"]
    expected = int(np.ceil(np.log(0.01 * 0.1 / 0.9 / 101.0) / np.log(0.9)))
    assert iteration_bound(mdp, gamma=0.9, epsilon=0.01) == expected
    vi = run_reference(mdp)
    assert vi.max_iter == expected


@pytest.mark.parametrize("name", list(navigation_mdps()))
def test_navigation_mdps_match_pymdptoolbox(name: str) -> None:
    mdp = navigation_mdps()[name]
    ours = value_iteration(mdp, gamma=0.9, epsilon=0.01, max_iter=1000)
    vi = run_reference(mdp)
    assert np.abs(ours.values - np.array(vi.V)).max() < 1e-6
    assert ours.iterations == vi.iter
    assert_policy_tie_aware(mdp, ours.policy, vi.policy, vi.V)


@pytest.mark.parametrize("make", [random_deterministic, random_stochastic], ids=["deterministic", "stochastic"])
@pytest.mark.parametrize("seed", range(8))
def test_random_mdps_match_pymdptoolbox(make, seed: int) -> None:
    mdp = make(seed)
    ours = value_iteration(mdp)
    vi = run_reference(mdp)
    assert np.abs(ours.values - np.array(vi.V)).max() < 1e-6
    assert ours.iterations == vi.iter
    assert_policy_tie_aware(mdp, ours.policy, vi.policy, vi.V)


def test_deterministic_and_sparse_forms_agree() -> None:
    mdp = random_deterministic(3)
    a = value_iteration(mdp)
    b = value_iteration(mdp.to_stochastic())
    assert np.array_equal(a.values, b.values)
    assert np.array_equal(a.policy, b.policy)


def test_bad_settings_are_refused() -> None:
    from teamstudy.mdp.errors import MDPError

    mdp = random_deterministic(0)
    with pytest.raises(MDPError, match="gamma"):
        value_iteration(mdp, gamma=1.5)
    with pytest.raises(MDPError, match="epsilon"):
        value_iteration(mdp, epsilon=0)


def test_fast_sweep_equals_the_plain_bellman_operator() -> None:
    from teamstudy.mdp.bellman import greedy, sweep

    mdp = random_deterministic(5, states=500, actions=7)
    values = np.random.default_rng(0).normal(size=500)
    policy, backed_up = sweep(mdp, values, 0.9)
    q = mdp.reward + 0.9 * values[mdp.next_state]
    assert np.array_equal(policy, q.argmax(axis=1))
    assert np.array_equal(backed_up, q.max(axis=1))
    p2, v2 = greedy(q_values(mdp.to_stochastic(), values, 0.9))
    assert np.array_equal(policy, p2) and np.array_equal(backed_up, v2)
