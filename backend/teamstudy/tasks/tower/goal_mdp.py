"""Each tower's MDP over single moves, in the paper's authors' formulation.

R_i(s) is earned in s whatever the (legal) action: the goal reward when the table holds tower i
exactly, else the unbroken correct run from the bottom minus the offset. From G_i every action
leads to the absorbing terminal state, worth 0. An illegal action stays put at
``ILLEGAL_MOVE_REWARD`` so that it never enters a max (idle, always legal, is the real "stay").
"""

from __future__ import annotations

import numpy as np

from teamstudy.mdp import DeterministicMDP
from teamstudy.tasks.tower.rules import TowerSpec
from teamstudy.tasks.tower.state_space import TABLE, StateSpace

__all__ = ["ILLEGAL_MOVE_REWARD", "correct_runs", "goal_mdp", "heuristics", "state_rewards"]

ILLEGAL_MOVE_REWARD = -1.0e6


def correct_runs(space: StateSpace, tower: tuple[int, ...]) -> np.ndarray:
    """(S,) the unbroken run of correct levels from the bottom, for every state."""
    hits = np.stack([space.locations[:, b] == TABLE + h for h, b in enumerate(tower)], axis=1)
    return np.cumprod(hits, axis=1).sum(axis=1)


def state_rewards(space: StateSpace, spec: TowerSpec, goal: str) -> np.ndarray:
    run = correct_runs(space, spec.tower(goal))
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


def goal_mdp(space: StateSpace, spec: TowerSpec, goal: str) -> DeterministicMDP:
    """Tower ``goal``'s MDP; the successors every goal shares (``StateSpace.successors``) are
    copied, then the goal's own row is pointed at the terminal."""
    terminal = space.terminal
    at_goal = space.tower_index(spec.tower(goal))
    next_state = space.successors.copy()
    next_state[at_goal, :] = terminal
    reward = np.empty(next_state.shape)
    reward[:terminal] = state_rewards(space, spec, goal)[:, None]
    np.putmask(reward[:terminal], space.illegal, ILLEGAL_MOVE_REWARD)
    reward[terminal] = 0.0
    reward[at_goal, :] = spec.goal_reward
    return DeterministicMDP(next_state, reward)
