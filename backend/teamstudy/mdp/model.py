"""Tabular MDP models: a fast deterministic form and a general sparse stochastic form.

Conventions follow MDPToolbox: states and actions are integer indices, rewards are expected
immediate rewards ``R[s, a]``; the stochastic form holds one ``S x S`` row-stochastic matrix per
action (``P[a][s, s']``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Union

import numpy as np
import scipy.sparse as sp

from teamstudy.mdp.errors import MDPError

__all__ = ["CANDIDATE_SHARE", "Candidates", "DeterministicMDP", "StochasticMDP", "TabularMDP"]


#: Undominated pairs are kept apart only when they are at most this share of all pairs (the
#: tower's are 15%; a gridworld's nearly all).
CANDIDATE_SHARE = 0.25


@dataclass(frozen=True, eq=False)
class Candidates:
    """The pairs of a deterministic MDP that are not dominated by action 0, in row-major order.

    A pair ``(s, a)`` with the successor of ``(s, 0)`` and a lower reward has a lower Q than action
    0 for every value function (Q differs only by the reward), so it is never a maximizer; the
    Bellman maximum and its first maximizer over the others are those over the whole row, bit for
    bit. Action 0 itself is always a candidate, so every state has one. (The tower's illegal moves
    stay put at a reward far below idle's, which also stays put: 2 of 3 of its pairs go.)

    Attributes
    ----------
    state, action, next_state : int arrays (K,)
    reward : float array (K,)
    starts : int array (S,)
        Where each state's candidates begin.
    """

    state: np.ndarray
    action: np.ndarray
    next_state: np.ndarray
    reward: np.ndarray
    starts: np.ndarray

    @classmethod
    def of(cls, next_state: np.ndarray, reward: np.ndarray, max_share: float = CANDIDATE_SHARE,
           ) -> Candidates | None:
        """The undominated pairs, or None when they are more than ``max_share`` of all (the
        dense row-wise argmax is then faster, and needs no second copy of the pairs)."""
        keep = (next_state != next_state[:, :1]) | (reward >= reward[:, :1])
        if np.count_nonzero(keep) > max_share * keep.size:
            return None
        state, action = np.nonzero(keep)
        starts = np.searchsorted(state, np.arange(next_state.shape[0]))
        return cls(state, action, next_state[state, action], reward[state, action], starts)

    def greedy(self, values: np.ndarray, gamma: float) -> tuple[np.ndarray, np.ndarray]:
        """The first maximizing action of every state and the maximum of ``R + gamma V[s']``."""
        q = np.take(values, self.next_state)
        q *= gamma
        q += self.reward
        best = np.maximum.reduceat(q, self.starts)
        at = np.flatnonzero(q == best[self.state])
        first = at[np.concatenate(([True], self.state[at[1:]] != self.state[at[:-1]]))]
        return self.action[first], q[first]


@dataclass(frozen=True, eq=False)
class DeterministicMDP:
    """An MDP whose action ``a`` in state ``s`` always leads to ``next_state[s, a]``.

    Parameters
    ----------
    next_state : int array (S, A)
        Successor of every state-action pair.
    reward : float array (S, A)
        Reward earned by taking ``a`` in ``s``.

    Raises
    ------
    MDPError
        If the arrays disagree in shape or a successor is out of range.
    """

    next_state: np.ndarray
    reward: np.ndarray

    def __post_init__(self) -> None:
        next_state = np.ascontiguousarray(self.next_state, dtype=np.int64)
        reward = np.ascontiguousarray(self.reward, dtype=np.float64)
        if next_state.ndim != 2 or next_state.shape != reward.shape:
            raise MDPError(
                f"next_state {next_state.shape} and reward {reward.shape} must both be (S, A)"
            )
        if next_state.size and (next_state.min() < 0 or next_state.max() >= next_state.shape[0]):
            raise MDPError("next_state holds a state index outside [0, S)")
        if not np.isfinite(reward).all():
            raise MDPError("reward must be finite")
        object.__setattr__(self, "next_state", next_state)
        object.__setattr__(self, "reward", reward)

    @property
    def n_states(self) -> int:
        return int(self.next_state.shape[0])

    @cached_property
    def candidates(self) -> Candidates | None:
        """The state-action pairs that can be a first maximizer of Q for some values (see
        ``Candidates``), computed once; None when most pairs are (a gridworld's)."""
        return Candidates.of(self.next_state, self.reward)

    @property
    def n_actions(self) -> int:
        return int(self.next_state.shape[1])

    def to_stochastic(self) -> StochasticMDP:
        """The same MDP with one sparse 0/1 transition matrix per action."""
        s_count = self.n_states
        rows = np.arange(s_count)
        ones = np.ones(s_count)
        matrices = tuple(
            sp.csr_matrix((ones, (rows, self.next_state[:, a])), shape=(s_count, s_count))
            for a in range(self.n_actions)
        )
        return StochasticMDP(transitions=matrices, reward=self.reward)


@dataclass(frozen=True, eq=False)
class StochasticMDP:
    """An MDP with sparse stochastic transitions ``transitions[a][s, s']``.

    Parameters
    ----------
    transitions : sequence of A sparse (S, S) matrices
        Each row sums to 1.
    reward : float array (S, A)
        Expected reward of taking ``a`` in ``s``.

    Raises
    ------
    MDPError
        If shapes disagree, a probability is negative or a row does not sum to 1.
    """

    transitions: tuple[sp.csr_matrix, ...]
    reward: np.ndarray

    def __post_init__(self) -> None:
        reward = np.ascontiguousarray(self.reward, dtype=np.float64)
        matrices = tuple(sp.csr_matrix(p, dtype=np.float64) for p in self.transitions)
        if reward.ndim != 2 or len(matrices) != reward.shape[1]:
            raise MDPError("reward must be (S, A) with one transition matrix per action")
        s_count = reward.shape[0]
        for a, p in enumerate(matrices):
            if p.shape != (s_count, s_count):
                raise MDPError(f"transitions[{a}] is {p.shape}, expected {(s_count, s_count)}")
            if p.nnz and p.data.min() < 0:
                raise MDPError(f"transitions[{a}] has a negative probability")
            sums = np.asarray(p.sum(axis=1)).ravel()
            if not np.allclose(sums, 1.0, atol=1e-10):
                raise MDPError(f"transitions[{a}] rows must sum to 1")
        if not np.isfinite(reward).all():
            raise MDPError("reward must be finite")
        object.__setattr__(self, "transitions", matrices)
        object.__setattr__(self, "reward", reward)

    @property
    def n_states(self) -> int:
        return int(self.reward.shape[0])

    @property
    def n_actions(self) -> int:
        return int(self.reward.shape[1])


TabularMDP = Union[DeterministicMDP, StochasticMDP]
