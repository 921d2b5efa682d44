"""V(s, a_p, a): the normalized expected value gain of a robot action (TASC eqs. 3-5)."""

from __future__ import annotations

import numpy as np

__all__ = ["value_scores"]


def value_scores(delta_v: np.ndarray, belief: np.ndarray) -> np.ndarray:
    """V for every candidate action.

    Parameters
    ----------
    delta_v : (A, G) array
        ΔV_{G_i, a_p, a} = V_{G_i}(s') - V_{G_i}(s) for each legal robot action a (eq. 3).
    belief : (G,) array
        Pr_G.

    Returns
    -------
    (A,) array
        V = ½ (E[ΔV] / max_{α, i} |ΔV_{i, α}| + 1), with E[ΔV] = Σ_i Pr_i ΔV_i (eqs. 4, 5); the max
        runs over every legal robot action and every goal. Where that max is 0, V = 0.5.
    """
    delta_v = np.asarray(delta_v, dtype=np.float64)
    expected = np.zeros(delta_v.shape[0])
    for i in range(delta_v.shape[1]):  # eq. 4's sum, in goal order, over G (a handful)
        expected = expected + belief[i] * delta_v[:, i]
    scale = float(np.abs(delta_v).max()) if delta_v.size else 0.0
    if scale == 0.0:
        return np.full(delta_v.shape[0], 0.5)
    return 0.5 * (expected / scale + 1.0)
