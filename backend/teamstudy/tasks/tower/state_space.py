"""Every tower state, indexed, with the successor of every state-action pair, built with numpy.

A state is a location per block: 0 storage, 1 prep, 2 + h at table height h. States are numbered
in increasing order of their code ``sum_b loc[b] * (n + 2) ** b``; the terminal state comes last.
For 7 blocks there are 37,200 states (sum over k of P(7, k) 2^(7-k)); for 8 blocks 297,856.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from teamstudy.mdp.model import Candidates
from teamstudy.tasks.tower.rules import MOVES, TowerState

__all__ = ["StateSpace", "count_states"]

STORAGE, PREP, TABLE = 0, 1, 2


def count_states(n_blocks: int) -> int:
    """How many states (terminal not counted) an n-block StateSpace has, without building it.

    A state puts k of the blocks on the table in some order (P(n, k) ways) and each of the other
    n - k in storage or prep (2 ways each): sum over k of P(n, k) 2^(n - k).
    """
    return sum(math.perm(n_blocks, k) * 2 ** (n_blocks - k) for k in range(n_blocks + 1))


@dataclass(frozen=True, eq=False)
class StateSpace:
    """The state space of an n-block tower task."""

    n_blocks: int

    @property
    def base(self) -> int:
        return self.n_blocks + 2

    @cached_property
    def locations(self) -> np.ndarray:
        """(S, n) int8: every state's block locations, in index order."""
        n = self.n_blocks
        chunks = []
        for k in range(n + 1):
            perms = np.array(list(itertools.permutations(range(n), k)), dtype=np.int64)
            perms = perms.reshape(len(perms), k)
            loc = np.full((len(perms), n), -1, dtype=np.int8)
            rows = np.arange(len(perms))[:, None]
            if k:
                loc[rows, perms] = TABLE + np.arange(k, dtype=np.int8)
            rest = np.argsort(loc < 0, axis=1, kind="stable")[:, k:]  # blocks off the table, by id
            rest = np.sort(rest, axis=1)
            masks = np.arange(2 ** (n - k))
            bits = ((masks[:, None] >> np.arange(n - k)) & 1).astype(np.int8)  # (M, n-k)
            full = np.repeat(loc[:, None, :], len(masks), axis=1)  # (P, M, n)
            p_idx = np.arange(len(perms))[:, None, None]
            m_idx = np.arange(len(masks))[None, :, None]
            full[p_idx, m_idx, rest[:, None, :]] = bits[None, :, :]
            chunks.append(full.reshape(-1, n))
        locs = np.concatenate(chunks)
        order = np.argsort(self._codes(locs))
        return locs[order]

    def _codes(self, locs: np.ndarray) -> np.ndarray:
        weights = self.base ** np.arange(self.n_blocks, dtype=np.int64)
        return locs.astype(np.int64) @ weights

    @cached_property
    def codes(self) -> np.ndarray:
        return self._codes(self.locations)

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
    def table_heights(self) -> np.ndarray:
        """(S,) how many blocks each state's table holds."""
        return (self.locations >= TABLE).sum(axis=1)

    @cached_property
    def transitions(self) -> np.ndarray:
        """(S, 1 + 4n) successor index of each action, or -1 where the action is illegal.

        Column 0 is idle; column 1 + 4b + m is move m (MOVES order) of block b.
        """
        locs, heights = self.locations, self.table_heights
        n = self.n_blocks
        out = np.full((self.n_states, 1 + len(MOVES) * n), -1, dtype=np.int64)
        out[:, 0] = np.arange(self.n_states)
        weights = self.base ** np.arange(n, dtype=np.int64)
        codes = self.codes
        for b in range(n):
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
                out[rows, 1 + len(MOVES) * b + m] = np.searchsorted(codes, shifted)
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
        candidates (goal_mdp points its goal's at the terminal and fills in its rewards)."""
        legal = self.transitions >= 0
        state, action = np.nonzero(legal)
        successor = self.transitions[state, action]
        terminal = np.array([self.terminal])
        return Candidates.from_pairs(
            np.concatenate((state, terminal)), np.append(action, 0), np.concatenate((successor, terminal)),
            np.zeros(state.size + 1),
        )

    def tower_index(self, order: tuple[int, ...]) -> int:
        return self.index(TowerState(tuple(order), frozenset()))
