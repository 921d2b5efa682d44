"""The tower's clock-driven rules: the exhaustion meter, the idle timeout, the drag speed cap, and
what one time step charges to the meter."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any, Literal

__all__ = [
    "KEYBOARD_PIXELS_PER_UNIT", "DragCharge", "DropInput", "TowerPacing", "add_exhaustion",
    "charge_drag", "keyboard_ms",
]

#: How a drop was made: a pointer drag (mouse, pen, touch), the keyboard (pick a block, pick an
#: area), or the end of a step the page lost (a reload while a block was held).
DropInput = Literal["pointer", "keyboard", "resume"]

#: On-screen pixels of one task distance unit on the desktop stage (storage to prep is 2 units and
#: about 280 px apart, prep to table 1 unit and about 140 px); the keyboard rule prices a move with it.
KEYBOARD_PIXELS_PER_UNIT = 140.0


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
    drag_cap_s : no time step charges the meter for more than this many seconds (ours: a drag
        held through a lost connection, a long hesitation or a stuck pointer is not 10 s of effort
        more than the longest honest drag, which takes about 1.4 s for a large block).
    """

    exhaustion_rate: float = 7.5
    exhaustion_limit: float = 100.0
    idle_timeout_s: float = 3.0
    speed_cap: float = 600.0
    step_cap: int = 150
    drag_cap_s: float = 10.0

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> TowerPacing:
        """The pacing keys of a tower's ``task.params`` (other keys are ignored here), checked by
        TowerPacingParams; raises pydantic's ValidationError (a ValueError) for a bad value."""
        # Imported here: the parameter model takes its defaults from this class.
        from teamstudy.tasks.tower.params import TowerPacingParams

        fields = TowerPacingParams.model_fields
        return TowerPacingParams.model_validate({k: v for k, v in params.items() if k in fields}).pacing()

    @property
    def cap_ms(self) -> int:
        return round(self.drag_cap_s * 1000)


def add_exhaustion(level: float, drag_seconds: float, rate: float) -> float:
    """The meter after a drag: level + rate x the charged seconds."""
    return level + rate * max(0.0, drag_seconds)


def keyboard_ms(units: int, distance: float, speed_cap: float) -> int:
    """What a keyboard move charges: the time a pointer drag at the speed cap takes to carry a block
    of ``units`` over ``distance`` task units (KEYBOARD_PIXELS_PER_UNIT pixels each).

    A keyboard move has no drag to time; the time between picking a block and picking its area is
    spent choosing, not carrying. This prices the move as the fastest real drag of it would, so a
    keyboard participant tires as a mouse participant who drags without hesitating.

    >>> keyboard_ms(3, 2, 600)   # a large block, storage to prep: 280 px at 200 px/s
    1400
    """
    return round(distance * KEYBOARD_PIXELS_PER_UNIT / (speed_cap / units) * 1000)


@dataclass(frozen=True)
class DragCharge:
    """The figures behind one time step's charge to the meter, in milliseconds.

    Attributes
    ----------
    input : pointer, keyboard or resume (see DropInput).
    server_ms : press to drop by the server's clock (always measured, never trusted alone).
    page_ms : pointer-down to pointer-up as the page measured it; None when not reported.
    sim_ms : the ``drag_ms`` a simulation client gave in place of the server's clock; else None.
    keyboard_ms : the keyboard rule's price of the move (keyboard input only); else None.
    cap_ms : the study's ``drag_cap_s`` in ms.
    charged_ms : what the meter was charged.
    """

    input: str
    server_ms: int
    page_ms: int | None
    sim_ms: int | None
    keyboard_ms: int | None
    cap_ms: int
    charged_ms: int

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def charge_drag(
    *, pressed: bool, input: DropInput, server_ms: int, page_ms: int | None, sim_ms: int | None,
    keyboard_ms: int | None, cap_ms: int,
) -> DragCharge:
    """What one time step charges to the meter: only the participant's own effort.

    - A step the idle timeout began (``pressed`` false) charges nothing: nobody dragged.
    - A pointer drag charges the smallest of the press-to-drop time on the server's clock (or, from
      a simulation client, its ``drag_ms`` in place of that clock), the pointer-down to pointer-up
      time the page reports, and the cap. The server's clock alone would charge network delays and
      outages; the page's alone could be anything; a page that reports nothing is charged by the
      server's clock.
    - A keyboard move charges ``keyboard_ms`` (see that function), but never more than the press to
      drop time (the same clock as a drag) nor the cap: a keyboard is never dearer than a drag.
    - A step the page lost (a reload while a block was held) charges nothing: its hold is unknown
      and the reload is no effort.

    >>> charge_drag(pressed=True, input="pointer", server_ms=1777, page_ms=1200, sim_ms=None,
    ...             keyboard_ms=None, cap_ms=10000).charged_ms
    1200
    """
    clock = sim_ms if sim_ms is not None else server_ms
    if not pressed or input == "resume":
        charged = 0
    elif input == "keyboard":
        charged = min(keyboard_ms or 0, clock, cap_ms)
    else:
        charged = min(clock, cap_ms) if page_ms is None else min(clock, page_ms, cap_ms)
    return DragCharge(input=input, server_ms=server_ms, page_ms=page_ms, sim_ms=sim_ms,
                      keyboard_ms=keyboard_ms, cap_ms=cap_ms, charged_ms=max(0, charged))
