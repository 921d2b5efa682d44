"""C_A: the predicted next human action."""

from __future__ import annotations

__all__ = ["predict_turn_based"]


def predict_turn_based() -> str:
    """In a turn-based task the human cannot move during the robot's turn, so a_p is idle."""
    return "idle"
