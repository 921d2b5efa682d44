"""Every tower state, indexed, with the successor of every state-action pair, built with numpy.

A state is a location per block: 0 storage, 1 prep, 2 + h at table height h. States are numbered
in increasing order of their code ``sum_b loc[b] * (n + 2) ** b``; the terminal state comes last.
For 7 blocks there are 37,200 states (sum over k of P(7, k) 2^(7-k)); for 8 blocks 297,856.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from teamstudy.mdp.model import Candidates
from teamstudy.tasks.tower.rules import MOVES, TowerState

__all__ = ["StateSpace", "count_legal_pairs", "count_states"]

STORAGE, PREP, TABLE = 0, 1, 2


def count_states(n_blocks: int) -> int:
    """How many states (terminal not counted) an n-block StateSpace has, without building it.

    A state puts k of the blocks on the table in some order (P(n, k) ways) and each of the other
    n - k in storage or prep (2 ways each): sum over k of P(n, k) 2^(n - k).
    """
    return sum(math.perm(n_blocks, k) * 2 ** (n_blocks - k) for k in range(n_blocks + 1))


def count_legal_pairs(n_blocks: int) -> int:
    """How many legal state-action pairs (idle included) an n-block StateSpace has, plus the
    terminal's idle: ``StateSpace.legal_moves``'s size, without building it.

    With k blocks on the table and p of the other m = n - k in prep, a state has 1 + (m - p) +
    2p + [k > 0] legal actions; summed over the 2^m ways to split the m, sum_p C(m, p) (m + p)
    = 1.5 m 2^m.
    """
    total = 1
    for k in range(n_blocks + 1):
        m = n_blocks - k
        total += math.perm(n_blocks, k) * (2**m * (1 + (k > 0)) + 3 * m * 2**m // 2)
    return total


@dataclass(frozen=True, eq=False)
class StateSpace:
    """The state space of an n-block tower task."""

    n_blocks: int

    @property
    def base(self) -> int:
        return self.n_blocks + 2

    @cached_property
    def locations(self) -> np.ndarray:
        """(S, n) int8: every state's block locations, in index order (the digits of its code)."""
        digits = self.codes[:, None] // self.base ** np.arange(self.n_blocks, dtype=np.int64) % self.base
        return digits.astype(np.int8)

    def _all_codes(self) -> np.ndarray:
        """Every state's code, unsorted: for each ordered choice of k table blocks (built up one
        level at a time), its table part plus every subset of the other blocks in prep."""
        n = self.n_blocks
        weights = self.base ** np.arange(n, dtype=np.int64)
        table = np.zeros(1, dtype=np.int64)  # the table part of each ordered choice so far
        used = np.zeros((1, n), dtype=bool)
        chunks = []
        for k in range(n + 1):
            off = np.nonzero(~used)[1].reshape(len(used), n - k)  # blocks off the table, by id
            bits = (np.arange(2 ** (n - k))[:, None] >> np.arange(n - k)) & 1  # (M, n - k)
            chunks.append((table[:, None] + weights[off] @ bits.T).ravel())
            if k < n:
                row, block = np.nonzero(~used)
                table = table[row] + (TABLE + k) * weights[block]
                used = used[row]
                used[np.arange(len(row)), block] = True
        return np.concatenate(chunks)

    def _codes(self, locs: np.ndarray) -> np.ndarray:
        weights = self.base ** np.arange(self.n_blocks, dtype=np.int64)
        return locs.astype(np.int64) @ weights

    @cached_property
    def codes(self) -> np.ndarray:
        """(S,) every state's code, in increasing order (its index)."""
        return np.sort(self._all_codes())

    @property
    def n_states(self) -> int:
        """States without the terminal."""
        return int(self.locations.shape[0])

    @property
    def terminal(self) -> int:
        return self.n_states

    @cached_property
    def _indices(self) -> dict[TowerState, int]:
        return {}

    def index(self, state: TowerState) -> int:
        """The state's index; remembered, since an agent looks the same states up again and again
        (for values, then for the heuristic, in every decision)."""
        known = self._indices.get(state)
        if known is None:
            known = self._indices[state] = self._lookup(state)
        return known

    def _lookup(self, state: TowerState) -> int:
        loc = np.zeros(self.n_blocks, dtype=np.int64)
        for b in state.prep:
            loc[b] = PREP
        for h, b in enumerate(state.table):
            loc[b] = TABLE + h
        return int(np.searchsorted(self.codes, int(loc @ (self.base ** np.arange(self.n_blocks)))))

    def state(self, index: int) -> TowerState:
        loc = self.locations[index]
        table = tuple(int(b) for b in np.argsort(loc)[loc[np.argsort(loc)] >= TABLE])
        return TowerState(table, frozenset(int(b) for b in np.flatnonzero(loc == PREP)))

    @cached_property
    def top_blocks(self) -> np.ndarray:
        """(S,) the block on top of each state's table (0 where the table is empty)."""
        top = (TABLE + self.table_heights - 1).astype(self.locations.dtype)
        return np.argmax(self.locations == top[:, None], axis=1)

    @cached_property
    def table_heights(self) -> np.ndarray:
        """(S,) how many blocks each state's table holds."""
        return (self.locations >= TABLE).sum(axis=1)

    def _moves(self) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
        """(action, the states where it is legal, their successors) for every move, in action
        order (idle, always legal and staying put, not included)."""
        locs, heights = self.locations, self.table_heights
        weights = self.base ** np.arange(self.n_blocks, dtype=np.int64)
        codes = self.codes
        for b in range(self.n_blocks):
            where = locs[:, b]
            for m, move in enumerate(MOVES):
                if move == "place_prep":
                    legal, new = where == STORAGE, np.full(len(where), PREP)
                elif move == "place_table":
                    legal, new = where == PREP, TABLE + heights
                elif move == "removeblock_table":
                    legal, new = where == TABLE + heights - 1, np.full(len(where), PREP)
                    legal &= heights > 0
                else:  # removeblock_prep
                    legal, new = where == PREP, np.full(len(where), STORAGE)
                rows = np.flatnonzero(legal)
                shifted = codes[rows] + (new[rows].astype(np.int64) - where[rows]) * weights[b]
                yield 1 + len(MOVES) * b + m, rows, np.searchsorted(codes, shifted)

    @cached_property
    def transitions(self) -> np.ndarray:
        """(S, 1 + 4n) successor index of each action, or -1 where the action is illegal.

        Column 0 is idle; column 1 + 4b + m is move m (MOVES order) of block b.
        """
        out = np.full((self.n_states, 1 + len(MOVES) * self.n_blocks), -1, dtype=np.int64)
        out[:, 0] = np.arange(self.n_states)
        for action, rows, successors in self._moves():
            out[rows, action] = successors
        return out

    @cached_property
    def illegal(self) -> np.ndarray:
        """(S, 1 + 4n) bool: where an action is illegal (``transitions`` is -1)."""
        return self.transitions < 0

    @cached_property
    def successors(self) -> np.ndarray:
        """(S + 1, 1 + 4n) the successor of every action with an illegal one staying put, and a
        last row for the terminal state, whose every action stays there: what every goal's MDP
        shares (goal_mdp points its goal's row at the terminal)."""
        out = np.empty((self.n_states + 1, self.transitions.shape[1]), dtype=np.int64)
        out[:-1] = self.transitions
        rows = np.broadcast_to(np.arange(self.n_states)[:, None], self.transitions.shape)
        np.copyto(out[:-1], rows, where=self.illegal)
        out[-1] = self.terminal
        return out

    @cached_property
    def legal_moves(self) -> Candidates:
        """Every legal state-action pair (idle included), and the terminal's idle, laid out by
        slot (``mdp.model.Candidates``) with zero rewards: the pairs every goal's MDP keeps as its
        candidates (goal_mdp points its goal's at the terminal and fills in its rewards).

        Built straight into the slot layout, move by move, without the dense ``transitions``: a
        state has idle, place_prep per block in storage, place_table and removeblock_prep per block
        in prep, and removeblock_table when the table holds any.
        """
        locs = self.locations
        counts = np.ones(self.n_states + 1, dtype=np.int64)  # the terminal keeps idle alone
        in_storage, in_prep = (locs == STORAGE).sum(axis=1), (locs == PREP).sum(axis=1)
        counts[:-1] += in_storage + 2 * in_prep + (self.table_heights > 0)
        order = np.argsort(-counts, kind="stable")
        rank = np.empty_like(order)
        rank[order] = np.arange(order.size)
        sizes = np.bincount(counts, minlength=int(counts.max()) + 1)[::-1].cumsum()[::-1][1:]
        offsets = np.concatenate(([0], np.cumsum(sizes)))
        state = np.empty(int(offsets[-1]), dtype=np.int64)
        action = np.zeros_like(state)
        successor = np.empty_like(state)
        state[: order.size] = successor[: order.size] = order  # slot 0: idle stays put
        slot = np.ones(self.n_states, dtype=np.int64)
        for a, rows, successors in self._moves():
            at = offsets[slot[rows]] + rank[rows]
            state[at], action[at], successor[at] = rows, a, successors
            slot[rows] += 1
        return Candidates(order, offsets, state, action, successor, np.zeros(state.size))

    def tower_index(self, order: tuple[int, ...]) -> int:
        return self.index(TowerState(tuple(order), frozenset()))
