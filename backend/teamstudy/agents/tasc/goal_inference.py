"""C_G: the probability of each goal from one observed move (TASC eq. 6)."""

from __future__ import annotations

import numpy as np

__all__ = ["goal_posterior", "uniform_belief", "most_likely_goal"]


def uniform_belief(n_goals: int) -> np.ndarray:
    return np.full(n_goals, 1.0 / n_goals)


def goal_posterior(
    values_before: np.ndarray, values_after: np.ndarray, previous: np.ndarray
) -> np.ndarray:
    """Pr(G_i) = max(0, V_i(s') - V_i(s)) / sum_j max(0, V_j(s') - V_j(s))  (eq. 6).

    Computed afresh from one move (s -> s'), with no memory of earlier moves; only where no goal's
    value increases (the denominator is 0) is ``previous`` returned unchanged.

    Parameters
    ----------
    values_before, values_after : (G,) arrays of V_i(s) and V_i(s').
    previous : (G,) the belief before this move.
    """
    gains = np.maximum(0.0, np.asarray(values_after) - np.asarray(values_before))
    total = gains.sum()
    if total == 0.0:
        return np.array(previous, dtype=np.float64)
    return gains / total


def most_likely_goal(belief: np.ndarray) -> int:
    """G_H = argmax of the belief, ties to the first goal in YAML order."""
    return int(np.argmax(belief))
