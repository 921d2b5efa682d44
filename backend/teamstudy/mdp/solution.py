"""The result of solving an MDP."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

__all__ = ["Solution"]

StopReason = Literal["epsilon", "max_iter", "policy_stable"]


@dataclass(frozen=True, eq=False)
class Solution:
    """Values and greedy policy of a solved MDP, with how the solver stopped.

    ``values[s]`` is V(s); ``policy[s]`` is the action index chosen in ``s`` (the first maximizer).
    """

    values: np.ndarray
    policy: np.ndarray
    iterations: int
    stopped_by: StopReason
