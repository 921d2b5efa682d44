"""L(s, a) = Pr[G_R | s, a]: how clearly a move points at the robot's goal (TASC eq. 7)."""

from __future__ import annotations

import numpy as np

__all__ = ["goal_legibility", "legibility"]


def goal_legibility(progress: np.ndarray, *, idle: bool) -> np.ndarray:
    """Pr[G_i | s, a] for every goal, from each goal's progress Δ_i = d(s, G_i) - d(s', G_i).

    Eq. 7: max(0, Δ_i) / sum_j max(0, Δ_j). An idle action, or a move with no positive Δ (farther
    from or no closer to every goal: the paper's "further away from every goal", made precise for
    equal distances), gives 1/|G| to every goal.
    """
    progress = np.asarray(progress, dtype=np.float64)
    gains = np.maximum(0.0, progress)
    total = gains.sum()
    if idle or total == 0.0:
        return np.full(progress.shape, 1.0 / progress.size)
    return gains / total


def legibility(progress: np.ndarray, robot_goal: int, *, idle: bool) -> float:
    """L(s, a) for the robot's goal G_R (eq. 1 evaluated by eq. 7)."""
    return float(goal_legibility(progress, idle=idle)[robot_goal])
