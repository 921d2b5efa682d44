"""The tower's clock-driven rules: the exhaustion meter, the idle timeout, the drag speed cap."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["TowerPacing", "add_exhaustion"]


@dataclass(frozen=True)
class TowerPacing:
    """Parameters of a tower trial that are about time rather than the MDP.

    Attributes
    ----------
    exhaustion_rate : percent added per second the participant spends dragging.
    exhaustion_limit : at this level the tower starts over from the beginning (the paper: 100%).
    idle_timeout_s : a time step starts by itself after this long without a press.
    speed_cap : a block of size z moves at most speed_cap / z pixels per second.
    step_cap : a trial that has not built its tower after this many time steps fails.
    """

    exhaustion_rate: float = 7.5
    exhaustion_limit: float = 100.0
    idle_timeout_s: float = 3.0
    speed_cap: float = 600.0
    step_cap: int = 150

    @classmethod
    def from_params(cls, params: dict[str, Any]) -> TowerPacing:
        fields = ("exhaustion_rate", "exhaustion_limit", "idle_timeout_s", "speed_cap")
        kwargs: dict[str, Any] = {k: float(params[k]) for k in fields if k in params}
        if "step_cap" in params:
            kwargs["step_cap"] = int(params["step_cap"])
        pacing = cls(**kwargs)
        if pacing.exhaustion_rate < 0 or pacing.exhaustion_limit <= 0 or pacing.idle_timeout_s <= 0:
            raise ValueError("exhaustion_rate must be >= 0; exhaustion_limit and idle_timeout_s > 0")
        if pacing.speed_cap <= 0 or pacing.step_cap < 1:
            raise ValueError("speed_cap must be > 0 and step_cap >= 1")
        return pacing


def add_exhaustion(level: float, drag_seconds: float, rate: float) -> float:
    """The meter after a drag: level + rate x (drop time - press time)."""
    return level + rate * max(0.0, drag_seconds)
