"""Policy iteration against hand-computed values and against pymdptoolbox."""

from __future__ import annotations

import mdptoolbox.mdp as reference
import numpy as np
import pytest

from teamstudy.mdp import DeterministicMDP, policy_iteration, value_iteration
from teamstudy.mdp.bellman import sweep
from teamstudy.mdp.errors import MDPError
from teamstudy.mdp.model import Candidates
from teamstudy.mdp.policy_iteration import evaluate_policy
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


@pytest.mark.parametrize("next_state, reward, gamma, expected", [
    # A chain into a self-loop: V2 = 3 / (1 - 0.5) = 6, V1 = 2 + 0.5 * 6 = 5, V0 = 1 + 0.5 * 5 = 3.5.
    ([[1], [2], [2]], [[1.0], [2.0], [3.0]], 0.5, [3.5, 5.0, 6.0]),
    # A 2-cycle: V0 = 1 + 0.5 V1, V1 = 0.5 V0, so V0 = 1 / 0.75 = 4/3 and V1 = 2/3.
    ([[1], [0]], [[1.0], [0.0]], 0.5, [4 / 3, 2 / 3]),
    # A 3-cycle at gamma 0.9 (V0 = (1 + 0.9 * 2 + 0.81 * 3) / (1 - 0.729) = 5.23 / 0.271).
    ([[1], [2], [0]], [[1.0], [2.0], [3.0]], 0.9, [5.23 / 0.271, (2 + 0.9 * 3 + 0.81 * 1) / 0.271, (3 + 0.9 * 1 + 0.81 * 2) / 0.271]),
])
def test_pointer_doubling_evaluates_by_hand(next_state, reward, gamma, expected) -> None:
    mdp = DeterministicMDP(np.array(next_state), np.array(reward))
    values = evaluate_policy(mdp, np.zeros(mdp.n_states, dtype=np.int64), gamma)
    assert np.allclose(values, expected, rtol=1e-13, atol=0)


@pytest.mark.parametrize("seed", range(20))
def test_undominated_pairs_give_the_dense_argmax_bit_for_bit(seed: int) -> None:
    """Bellman's maximum and first maximizer over the pairs action 0 does not dominate equal the
    whole row's, ties included (small integer rewards and successors make many)."""
    rng = np.random.default_rng(seed)
    s, a = int(rng.integers(2, 40)), int(rng.integers(1, 9))
    next_state = rng.integers(0, min(s, 4), (s, a))
    next_state[:, 1::2] = next_state[:, :1]  # many pairs share action 0's successor
    reward = rng.integers(-3, 3, (s, a)).astype(float)
    mdp = DeterministicMDP(next_state, reward)
    values = rng.integers(-5, 5, s).astype(float)
    q = reward + 0.9 * values[next_state]
    candidates = Candidates.of(mdp.next_state, mdp.reward, max_share=1.0)
    assert candidates is not None
    policy, best = candidates.greedy(values, 0.9)
    assert all(np.array_equal(x, y) for x, y in zip(sweep(mdp, values, 0.9), (policy, best)))
    assert np.array_equal(policy, q.argmax(axis=1))
    assert np.array_equal(best, q.max(axis=1))
    dense = DeterministicMDP(next_state, reward).to_stochastic()
    assert np.array_equal(policy_iteration(mdp, gamma=0.9).policy, policy_iteration(dense, gamma=0.9).policy)


def test_a_given_first_policy_reaches_the_same_optimum() -> None:
    # The two-state example: starting from the optimum (go, then stay) one evaluation and one
    # improvement prove it; starting from "stay" in both, the same values after two iterations.
    mdp = DeterministicMDP(np.array([[0, 1], [1, 1]]), np.array([[1.0, 0.0], [2.0, 2.0]]))
    from_optimum = policy_iteration(mdp, initial_policy=np.array([1, 0]))
    assert (from_optimum.iterations, from_optimum.policy.tolist()) == (1, [1, 0])
    assert from_optimum.values == pytest.approx([18.0, 20.0], abs=1e-12)
    carried = DeterministicMDP(mdp.next_state, mdp.reward, initial_policy=np.array([0, 0]))
    assert policy_iteration(carried).iterations == 2
    assert np.array_equal(policy_iteration(carried).values, policy_iteration(mdp).values)


@pytest.mark.parametrize("seed", range(6))
def test_any_first_policy_gives_the_default_values(seed: int) -> None:
    mdp = random_deterministic(seed)
    start = np.random.default_rng(seed).integers(0, mdp.n_actions, mdp.n_states)
    ours = policy_iteration(mdp, initial_policy=start)
    default = policy_iteration(mdp)
    assert np.abs(ours.values - default.values).max() < 1e-9
    assert_policy_tie_aware(mdp, ours.policy, default.policy, default.values)


@pytest.mark.parametrize("policy", [np.array([0]), np.array([0, 2]), np.array([-1, 0])])
def test_a_first_policy_out_of_range_is_refused(policy) -> None:
    mdp = DeterministicMDP(np.array([[0, 1], [1, 1]]), np.array([[1.0, 0.0], [2.0, 2.0]]))
    with pytest.raises(MDPError, match="initial_policy"):
        policy_iteration(mdp, initial_policy=policy)
    with pytest.raises(MDPError, match="initial_policy"):
        DeterministicMDP(mdp.next_state, mdp.reward, initial_policy=policy)


def test_a_lazy_mdp_is_solved_from_its_candidates_alone() -> None:
    """Policy iteration over a lazy MDP never makes its dense arrays; reading them makes and checks
    them once, and the solution is the dense MDP's."""
    mdp = random_deterministic(3, states=50, actions=10)
    mdp.next_state[:, 2:] = mdp.next_state[:, :1]  # most pairs dominated, so the pairs are kept
    mdp.reward[:, 2:] = mdp.reward[:, :1] - 1.0
    dense = DeterministicMDP(mdp.next_state, mdp.reward)
    candidates = Candidates.of(dense.next_state, dense.reward)
    assert candidates is not None and candidates.state.size < 0.4 * dense.next_state.size
    made = []

    def build():
        made.append(1)
        return dense.next_state, dense.reward

    lazy = DeterministicMDP.lazy(dense.next_state.shape, build, candidates)
    ours = policy_iteration(lazy)
    assert made == []
    reference_solution = policy_iteration(dense)
    assert np.array_equal(ours.values, reference_solution.values)
    assert np.array_equal(ours.policy, reference_solution.policy)
    assert lazy.n_states == 50 and lazy.next_state is lazy.next_state and made == [1]
    bad = DeterministicMDP.lazy((50, 10), lambda: (dense.next_state + 50, dense.reward), candidates)
    with pytest.raises(MDPError, match="outside"):
        _ = bad.reward


def test_following_a_policy_through_the_candidates() -> None:
    # State 0: idle (stay, 0), a1 to 1 (+1), a2 dominated (stay, -5); state 1: idle only kept
    # (a1 and a2 stay at a lower reward).
    next_state = np.array([[0, 1, 0], [1, 1, 1]])
    reward = np.array([[0.0, 1.0, -5.0], [2.0, 1.0, 2.0]])
    candidates = Candidates.of(next_state, reward, max_share=1.0)
    assert candidates is not None
    assert candidates.order.tolist() == [0, 1] and candidates.offsets.tolist() == [0, 2, 3]
    assert candidates.action.tolist() == [0, 0, 1]  # slot 0: both idles; slot 1: state 0's a1
    successor, gained = candidates.follow(np.array([1, 0]))
    assert successor.tolist() == [1, 1] and gained.tolist() == [1.0, 2.0]
    assert candidates.follow(np.array([2, 0])) is None  # a dominated pair
    mdp = DeterministicMDP(next_state, reward)
    assert [x.tolist() for x in mdp.follow(np.array([2, 2]))] == [[0, 1], [-5.0, 2.0]]
