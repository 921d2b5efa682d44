"""The Bellman operator over a tabular MDP, vectorized over states."""

from __future__ import annotations

import numpy as np

from teamstudy.mdp.model import DeterministicMDP, StochasticMDP, TabularMDP

__all__ = ["greedy", "q_values", "span", "sweep"]


def q_values(mdp: TabularMDP, values: np.ndarray, gamma: float) -> np.ndarray:
    """Q[s, a] = R[s, a] + gamma * E[V(s') | s, a], as an (S, A) array.

    Notes
    -----
    O(S * A) for the deterministic form, O(nnz(P)) for the stochastic one; one numpy call per
    action at most, never a loop over states.
    """
    if isinstance(mdp, DeterministicMDP):
        return mdp.reward + gamma * values[mdp.next_state]
    assert isinstance(mdp, StochasticMDP)
    expected = np.column_stack([p @ values for p in mdp.transitions])
    return mdp.reward + gamma * expected


def greedy(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The first maximizing action of every state and its value (MDPToolbox's argmax)."""
    return q.argmax(axis=1), q.max(axis=1)


def span(x: np.ndarray) -> float:
    """max(x) - min(x), the span seminorm MDPToolbox stops on."""
    return float(x.max() - x.min())


def sweep(mdp: TabularMDP, values: np.ndarray, gamma: float) -> tuple[np.ndarray, np.ndarray]:
    """One Bellman sweep: the greedy policy for ``values`` and the backed-up values.

    Equals ``greedy(q_values(mdp, values, gamma))`` bit for bit; the deterministic form works on
    the pairs that action 0 does not dominate (``DeterministicMDP.candidates``) when they are few,
else in place on one (S, A) buffer, reading each state's maximum at its argmax.
    """
    if isinstance(mdp, DeterministicMDP):
        if mdp.candidates is not None:
            return mdp.candidates.greedy(values, gamma)
        q = np.take(values, mdp.next_state)  # in place on one (S, A) buffer
        q *= gamma
        q += mdp.reward
        policy = q.argmax(axis=1)
        return policy, q[np.arange(q.shape[0]), policy]
    return greedy(q_values(mdp, values, gamma))
