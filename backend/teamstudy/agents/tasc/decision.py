"""A recorded robot decision with its explanation."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Candidate", "Decision"]


@dataclass(frozen=True)
class Candidate:
    legibility: float
    effort: float
    value: float
    score: float


@dataclass(frozen=True)
class Decision:
    """Why the robot chose what it chose: belief, a_p, and L/F/V/score of every candidate."""

    belief: dict[str, float]
    robot_goal: str
    predicted_human_action: str
    candidates: dict[str, Candidate]
    chosen: str

    def to_json(self) -> dict[str, Any]:
        return {
            "belief": dict(self.belief),
            "robot_goal": self.robot_goal,
            "predicted_human_action": self.predicted_human_action,
            "candidates": {
                a: {"legibility": c.legibility, "effort": c.effort, "value": c.value, "score": c.score}
                for a, c in self.candidates.items()
            },
            "chosen": self.chosen,
        }
