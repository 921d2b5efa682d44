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

    A pair ``(s, a)`` with the successor of ``(s, 0)`` and a reward no higher has a Q no higher
    than action 0's for every value function (Q differs only by the reward, and rounding is
    monotone), and comes after it, so it is never a first maximizer; the Bellman maximum and its
    first maximizer over the others are those over the whole row, bit for bit. Action 0 itself is
    always a candidate, so every state has one. (The tower's illegal moves stay put at a reward far
    below idle's, which also stays put: 5 of 6 of its pairs go.)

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
        keep = (next_state != next_state[:, :1]) | (reward > reward[:, :1])
        keep[:, 0] = True
        if np.count_nonzero(keep) > max_share * keep.size:
            return None
        state, action = np.nonzero(keep)
        starts = np.searchsorted(state, np.arange(next_state.shape[0]))
        return cls(state, action, next_state[state, action], reward[state, action], starts)

    @cached_property
    def _slots(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The pairs by slot: slot j holds the j-th candidate of every state that has more than j,
        states in decreasing order of their candidate count (``order``), so that slot j's states
        are the first ``n_j`` of that order and each slot is a contiguous run: (order, offsets of
        the slots, their successors, rewards and actions)."""
        counts = np.diff(np.append(self.starts, self.state.size))
        order = np.argsort(-counts, kind="stable")
        by_count = counts[order]
        sizes = [int(np.count_nonzero(by_count > j)) for j in range(int(by_count[0]) if by_count.size else 0)]
        offsets = np.concatenate(([0], np.cumsum(sizes))).astype(np.int64)
        pairs = np.concatenate([self.starts[order[:n]] + j for j, n in enumerate(sizes)]) if sizes else self.starts
        return order, offsets, self.next_state[pairs], self.reward[pairs], self.action[pairs]

    def greedy(self, values: np.ndarray, gamma: float) -> tuple[np.ndarray, np.ndarray]:
        """The first maximizing action of every state and the maximum of ``R + gamma V[s']``.

        Notes
        -----
        Slot by slot (see ``_slots``): one gather of V for all K pairs, then a running maximum
        over contiguous prefixes, where a later action replaces the best only if strictly higher
        (the first maximizer); O(K) with no segmented reduction and no search for the argmax.
        """
        order, offsets, next_state, reward, action = self._slots
        q = np.take(values, next_state)
        q *= gamma
        q += reward
        s_count = order.size
        best = q[:s_count].copy()
        chosen = action[:s_count].copy()
        for lo, hi in zip(offsets[1:-1].tolist(), offsets[2:].tolist()):
            q_j = q[lo:hi]
            head = best[: hi - lo]
            better = q_j > head
            np.copyto(head, q_j, where=better)
            np.copyto(chosen[: hi - lo], action[lo:hi], where=better)
        out_best = np.empty_like(best)
        out_best[order] = best
        out_chosen = np.empty_like(chosen)
        out_chosen[order] = chosen
        return out_chosen, out_best


@dataclass(frozen=True, eq=False)
class DeterministicMDP:
    """An MDP whose action ``a`` in state ``s`` always leads to ``next_state[s, a]``.

    Parameters
    ----------
    next_state : int array (S, A)
        Successor of every state-action pair.
    reward : float array (S, A)
        Reward earned by taking ``a`` in ``s``.
    initial_policy : int array (S,), optional
        A policy to start policy iteration from: the model's own guess at the optimum (the
        tower's shortest build). Policy iteration reaches the same optimum from any start; a good
        guess only saves iterations (one evaluation and one improvement when it is optimal).
    known_candidates : Candidates, optional
        The undominated pairs when the builder knows them without scanning every pair (the tower
        builds them from the legal moves its goals share); they must be ``Candidates.of``'s.

    Raises
    ------
    MDPError
        If the arrays disagree in shape, a successor is out of range or the initial policy is not
        one action in range per state.
    """

    next_state: np.ndarray
    reward: np.ndarray
    initial_policy: np.ndarray | None = None
    known_candidates: Candidates | None = None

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
        if self.initial_policy is not None:
            policy = np.ascontiguousarray(self.initial_policy, dtype=np.int64)
            if policy.shape != (next_state.shape[0],) or (
                policy.size and (policy.min() < 0 or policy.max() >= next_state.shape[1])
            ):
                raise MDPError(f"initial_policy must hold one action in [0, A) per state, got {policy.shape}")
            object.__setattr__(self, "initial_policy", policy)
        object.__setattr__(self, "next_state", next_state)
        object.__setattr__(self, "reward", reward)

    @property
    def n_states(self) -> int:
        return int(self.next_state.shape[0])

    @cached_property
    def candidates(self) -> Candidates | None:
        """The state-action pairs that can be a first maximizer of Q for some values (see
        ``Candidates``), computed once (or as the builder gave them); None when most pairs are
        (a gridworld's)."""
        if self.known_candidates is not None:
            return self.known_candidates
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
