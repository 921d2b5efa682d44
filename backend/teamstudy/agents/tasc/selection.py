"""Algorithm 1's last line: a_R = argmax_a w_F F + w_V V + w_L L."""

from __future__ import annotations

import numpy as np

__all__ = ["TIE_TOLERANCE", "choose", "weighted_score"]

#: Scores closer than this count as tied, so that rounding in sqrt or in 0.333-weights never decides
#: between moves the equations rate equal; ties go to the first action in the fixed order.
TIE_TOLERANCE = 1e-9


def weighted_score(
    effort: np.ndarray, value: np.ndarray, legibility: np.ndarray, *, w_f: float, w_v: float, w_l: float
) -> np.ndarray:
    return w_f * np.asarray(effort) + w_v * np.asarray(value) + w_l * np.asarray(legibility)


def choose(scores: np.ndarray) -> int:
    """Index of the first action whose score is within TIE_TOLERANCE of the best."""
    scores = np.asarray(scores)
    return int(np.flatnonzero(scores >= scores.max() - TIE_TOLERANCE)[0])
