"""Each goal's MDP for the navigation gridworld, in the paper's authors' formulation.

States are every cell, indexed ``y * width + x`` (obstacle cells included: the paper defines the
states as all (x, y) coordinates; they are unreachable and their rows follow the same rules), plus
one absorbing terminal state at index ``width * height``. In goal G_i's cell every action earns
``goal_reward`` and leads to the terminal state, worth 0; elsewhere a legal action earns its cost
and moves the car, and an illegal one stays put at ``ILLEGAL_MOVE_REWARD``, so low that it never
enters a max.
"""

from __future__ import annotations

import numpy as np

from teamstudy.mdp import DeterministicMDP
from teamstudy.tasks.gridworld.rules import ACTIONS, Cell, GridSpec, apply_move, is_legal

__all__ = ["ILLEGAL_MOVE_REWARD", "cell_index", "goal_mdp"]

ILLEGAL_MOVE_REWARD = -1.0e6


def cell_index(spec: GridSpec, cell: Cell) -> int:
    return cell[1] * spec.width + cell[0]


def goal_mdp(spec: GridSpec, goal: str) -> DeterministicMDP:
    """The deterministic MDP whose reward function is R_i for goal ``goal``."""
    n_cells = spec.width * spec.height
    terminal = n_cells
    next_state = np.empty((n_cells + 1, len(ACTIONS)), dtype=np.int64)
    reward = np.empty((n_cells + 1, len(ACTIONS)))
    goal_cell = spec.goal_cell(goal)
    for y in range(spec.height):
        for x in range(spec.width):
            s = cell_index(spec, (x, y))
            for a, action in enumerate(ACTIONS):
                if (x, y) == goal_cell:
                    next_state[s, a], reward[s, a] = terminal, spec.goal_reward
                elif is_legal(spec, (x, y), action):
                    next_state[s, a] = cell_index(spec, apply_move((x, y), action))
                    reward[s, a] = spec.costs[action]
                else:
                    next_state[s, a], reward[s, a] = s, ILLEGAL_MOVE_REWARD
    next_state[terminal, :] = terminal
    reward[terminal, :] = 0.0
    return DeterministicMDP(next_state, reward)
