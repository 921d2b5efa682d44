"""The tower's clock-driven rules: the exhaustion meter, the idle timeout, the drag speed cap."""

from __future__ import annotations

from collections.abc import Mapping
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
    def from_params(cls, params: Mapping[str, Any]) -> TowerPacing:
        """The pacing keys of a tower's ``task.params`` (other keys are ignored here), checked by
        TowerPacingParams; raises pydantic's ValidationError (a ValueError) for a bad value."""
        # Imported here: the parameter model takes its defaults from this class.
        from teamstudy.tasks.tower.params import TowerPacingParams

        fields = TowerPacingParams.model_fields
        return TowerPacingParams.model_validate({k: v for k, v in params.items() if k in fields}).pacing()


def add_exhaustion(level: float, drag_seconds: float, rate: float) -> float:
    """The meter after a drag: level + rate x (drop time - press time)."""
    return level + rate * max(0.0, drag_seconds)
