"""Each tower's MDP over single moves, in the paper's authors' formulation.

R_i(s) is earned in s whatever the (legal) action: the goal reward when the table holds tower i
exactly, else the unbroken correct run from the bottom minus the offset. From G_i every action
leads to the absorbing terminal state, worth 0. An illegal action stays put at
``ILLEGAL_MOVE_REWARD`` so that it never enters a max (idle, always legal, is the real "stay").
"""

from __future__ import annotations

import numpy as np

from teamstudy.mdp import DeterministicMDP
from teamstudy.mdp.model import Candidates
from teamstudy.tasks.tower.rules import MOVES, TowerSpec
from teamstudy.tasks.tower.state_space import PREP, TABLE, StateSpace

__all__ = ["ILLEGAL_MOVE_REWARD", "build_policy", "correct_runs", "goal_mdp", "heuristics", "state_rewards"]

ILLEGAL_MOVE_REWARD = -1.0e6

_PLACE_PREP, _PLACE_TABLE, _REMOVE_TABLE = (MOVES.index(m) for m in ("place_prep", "place_table", "removeblock_table"))


def correct_runs(space: StateSpace, tower: tuple[int, ...]) -> np.ndarray:
    """(S,) the unbroken run of correct levels from the bottom, for every state."""
    hits = np.stack([space.locations[:, b] == TABLE + h for h, b in enumerate(tower)], axis=1)
    return np.cumprod(hits, axis=1).sum(axis=1)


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
    top = np.argmax(locs == (TABLE + heights - 1)[:, None].astype(locs.dtype), axis=1)
    policy[:-1] = np.where(wrong, 1 + len(MOVES) * top + _REMOVE_TABLE, 0)
    building = ~wrong & (run < n)
    nxt = np.asarray(tower, dtype=np.int64)[np.minimum(run, n - 1)]
    in_prep = locs[np.arange(space.n_states), nxt] == PREP
    move = np.where(in_prep, _PLACE_TABLE, _PLACE_PREP)
    np.copyto(policy[:-1], 1 + len(MOVES) * nxt + move, where=building)
    return policy


def _candidates(space: StateSpace, at_goal: int, rewards: np.ndarray, goal_reward: float) -> Candidates:
    """What ``Candidates.of`` keeps, from the legal moves the goals share: every legal pair (an
    illegal one stays put below idle's reward), except that the goal and the terminal keep idle
    alone (all their actions lead to the terminal at one reward)."""
    state, action, successor, starts = space.legal_pairs
    terminal = space.terminal
    lo, hi = int(starts[at_goal]), int(starts[at_goal + 1]) if at_goal + 1 < terminal else state.size
    pair_reward = rewards[state]

    def spliced(arr: np.ndarray, at_goal_value: float, at_terminal: float) -> np.ndarray:
        return np.concatenate((arr[:lo], np.array([at_goal_value], dtype=arr.dtype), arr[hi:],
                               np.array([at_terminal], dtype=arr.dtype)))

    new_starts = np.append(starts, state.size + 1 - (hi - lo))
    new_starts[at_goal + 1:terminal] -= hi - lo - 1
    return Candidates(
        state=spliced(state, at_goal, terminal), action=spliced(action, 0, 0),
        next_state=spliced(successor, terminal, terminal), reward=spliced(pair_reward, goal_reward, 0.0),
        starts=new_starts,
    )


def goal_mdp(space: StateSpace, spec: TowerSpec, goal: str) -> DeterministicMDP:
    """Tower ``goal``'s MDP; the successors every goal shares (``StateSpace.successors``) are
    copied, then the goal's own row is pointed at the terminal. It carries its undominated pairs,
    built from the shared legal moves, and the shortest build as the policy to start from."""
    terminal = space.terminal
    tower = spec.tower(goal)
    at_goal = space.tower_index(tower)
    run = correct_runs(space, tower)
    rewards = _rewards_of_runs(run, spec)
    next_state = space.successors.copy()
    next_state[at_goal, :] = terminal
    reward = np.empty(next_state.shape)
    reward[:terminal] = rewards[:, None]
    np.putmask(reward[:terminal], space.illegal, ILLEGAL_MOVE_REWARD)
    reward[terminal] = 0.0
    reward[at_goal, :] = spec.goal_reward
    return DeterministicMDP(next_state, reward, initial_policy=build_policy(space, tower, run),
                            known_candidates=_candidates(space, at_goal, rewards, spec.goal_reward))
