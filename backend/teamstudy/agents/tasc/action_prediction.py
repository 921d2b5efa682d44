"""C_A: the predicted next human action."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from teamstudy.agents.tasc.selection import choose

__all__ = ["predict_from_intent", "predict_turn_based"]


def predict_turn_based() -> str:
    """In a turn-based task the human cannot move during the robot's turn, so a_p is idle."""
    return "idle"


def predict_from_intent(candidates: Sequence[str], delta_v: np.ndarray, belief: np.ndarray) -> str:
    """a_p from intent: of the legal moves of the block the participant pressed, the one with the
    highest expected ΔV under the belief (ties in the fixed action order); idle if it has none.

    Parameters
    ----------
    candidates : the pressed block's legal moves, in the fixed action order.
    delta_v : (len(candidates), G) ΔV_i of each candidate from the current state.
    belief : (G,) Pr_G.
    """
    if not candidates:
        return "idle"
    expected = np.asarray(delta_v, dtype=np.float64) @ np.asarray(belief, dtype=np.float64)
    return candidates[choose(expected)]
