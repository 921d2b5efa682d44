"""Each tower's MDP over single moves, in the paper's authors' formulation.

R_i(s) is earned in s whatever the (legal) action: the goal reward when the table holds tower i
exactly, else the unbroken correct run from the bottom minus the offset. From G_i every action
leads to the absorbing terminal state, worth 0. An illegal action stays put at
``ILLEGAL_MOVE_REWARD`` so that it never enters a max (idle, always legal, is the real "stay").
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from teamstudy.mdp import DeterministicMDP
from teamstudy.mdp.model import Candidates
from teamstudy.tasks.tower.rules import MOVES, TowerSpec
from teamstudy.tasks.tower.state_space import PREP, TABLE, StateSpace

__all__ = ["ILLEGAL_MOVE_REWARD", "build_policy", "correct_runs", "goal_mdp", "heuristics", "state_rewards"]

ILLEGAL_MOVE_REWARD = -1.0e6

_PLACE_PREP, _PLACE_TABLE, _REMOVE_TABLE = (
    MOVES.index(m) for m in ("place_prep", "place_table", "removeblock_table")
)


def correct_runs(space: StateSpace, tower: tuple[int, ...]) -> np.ndarray:
    """(S,) the unbroken run of correct levels from the bottom, for every state."""
    run = np.zeros(space.n_states, dtype=np.int64)
    unbroken = np.ones(space.n_states, dtype=bool)
    for h, b in enumerate(tower):
        unbroken &= space.locations[:, b] == TABLE + h
        run += unbroken
    return run


def state_rewards(space: StateSpace, spec: TowerSpec, goal: str) -> np.ndarray:
    run = correct_runs(space, spec.tower(goal))
    return _rewards_of_runs(run, spec)


def _rewards_of_runs(run: np.ndarray, spec: TowerSpec) -> np.ndarray:
    return np.where(run == spec.n_blocks, spec.goal_reward, run - spec.reward_offset).astype(np.float64)


def heuristics(space: StateSpace, spec: TowerSpec, goal: str) -> np.ndarray:
    """(S,) h_i(s) for every state: 0 at the tower-i height, 1 in prep, 2 in storage or misplaced."""
    tower = spec.tower(goal)
    locs = space.locations
    total = np.zeros(space.n_states, dtype=np.int64)
    for h, b in enumerate(tower):
        where = locs[:, b]
        total += np.where(where == TABLE + h, 0, np.where(where == 1, 1, 2))
    return total


def build_policy(space: StateSpace, tower: tuple[int, ...], run: np.ndarray) -> np.ndarray:
    """(S + 1,) the shortest build of ``tower`` from every state, as an action index per state.

    Take the wrong blocks off the top of the table one by one (to prep), then for each missing
    level in turn bring its block to prep if it is in storage and put it on the table: the fewest
    moves (every wrong block must come off, every missing block must be placed, from prep), and
    each level placed as early as it can be, so the correct run grows soonest. Idle at the goal
    (every action leads to the terminal) and in the terminal. Policy iteration starts from it
    (``DeterministicMDP.initial_policy``); at gamma 0.9 with the paper's rewards it is optimal,
    and one evaluation and one improvement prove it.
    """
    locs = space.locations
    heights = space.table_heights
    n = space.n_blocks
    policy = np.zeros(space.n_states + 1, dtype=np.int64)
    wrong = heights > run
    policy[:-1] = np.where(wrong, 1 + len(MOVES) * space.top_blocks + _REMOVE_TABLE, 0)
    building = ~wrong & (run < n)
    nxt = np.asarray(tower, dtype=np.int64)[np.minimum(run, n - 1)]
    in_prep = locs[np.arange(space.n_states), nxt] == PREP
    move = np.where(in_prep, _PLACE_TABLE, _PLACE_PREP)
    np.copyto(policy[:-1], 1 + len(MOVES) * nxt + move, where=building)
    return policy


def _candidates(space: StateSpace, at_goal: int, rewards: np.ndarray, goal_reward: float) -> Candidates:
    """The goal's undominated pairs, from the legal moves the goals share: every legal pair (an
    illegal one stays put below idle's reward), the goal's pointed at the terminal at the goal
    reward (all tied with its idle, so they change nothing), and the terminal's idle."""
    shared = space.legal_moves
    next_state = shared.next_state.copy()
    at = np.flatnonzero(shared.state == at_goal)
    next_state[at] = space.terminal
    by_state = np.append(rewards, 0.0)
    by_state[at_goal] = goal_reward
    return dataclasses.replace(shared, next_state=next_state, reward=by_state[shared.state])


def _dense(space: StateSpace, at_goal: int, rewards: np.ndarray, goal_reward: float,
           ) -> tuple[np.ndarray, np.ndarray]:
    """The (S + 1, A) successor and reward arrays: the successors every goal shares
    (``StateSpace.successors``) copied, with the goal's row pointed at the terminal."""
    terminal = space.terminal
    next_state = space.successors.copy()
    next_state[at_goal, :] = terminal
    reward = np.empty(next_state.shape)
    reward[:terminal] = rewards[:, None]
    np.putmask(reward[:terminal], space.illegal, ILLEGAL_MOVE_REWARD)
    reward[terminal] = 0.0
    reward[at_goal, :] = goal_reward
    return next_state, reward


def goal_mdp(space: StateSpace, spec: TowerSpec, goal: str) -> DeterministicMDP:
    """Tower ``goal``'s MDP: its undominated pairs, built from the legal moves the goals share,
    the shortest build as the policy to start from, and its dense arrays made only when read
    (policy iteration never reads them). With a reward at or below ILLEGAL_MOVE_REWARD (a reward
    offset over a million) an illegal move is no longer dominated: the dense MDP is built then."""
    tower = spec.tower(goal)
    at_goal = space.tower_index(tower)
    run = correct_runs(space, tower)
    rewards = _rewards_of_runs(run, spec)
    policy = build_policy(space, tower, run)
    if rewards.min() <= ILLEGAL_MOVE_REWARD:  # an absurd offset: idle no longer beats an illegal move
        return DeterministicMDP(*_dense(space, at_goal, rewards, spec.goal_reward), initial_policy=policy)
    return DeterministicMDP.lazy(
        (space.n_states + 1, 1 + len(MOVES) * space.n_blocks),
        functools.partial(_dense, space, at_goal, rewards, spec.goal_reward),
        _candidates(space, at_goal, rewards, spec.goal_reward),
        initial_policy=policy,
    )
