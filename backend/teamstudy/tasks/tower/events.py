"""The tower page's events: a press on a block begins a time step, the drop ends it."""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field

from teamstudy.tasks.play import TaskEvent
from teamstudy.tasks.tower.pacing import DropInput

__all__ = ["BLOCK_MAX", "DropEvent", "PressEvent"]

BLOCK_MAX = 1000


class PressEvent(TaskEvent):
    """A press on a block begins a time step; ``block: null`` is the idle timeout."""

    stores_a_row: ClassVar[bool] = False  # the step is stored with its drop

    type: Literal["press"]
    block: int | None = Field(None, ge=0, le=BLOCK_MAX)


class DropEvent(TaskEvent):
    """The drop ends the time step: the pressed block and the area under it (null: no move).

    The meter is charged the smallest of the server's press-to-drop time, ``held_ms`` and the
    study's ``drag_cap_s`` (a keyboard move: the time a drag at the speed cap takes; a resumed
    step: nothing); see ``tasks.tower.pacing.charge_drag``.
    """

    simulation_only: ClassVar[tuple[str, ...]] = ("drag_ms",)

    type: Literal["drop"]
    block: int | None = Field(None, ge=0, le=BLOCK_MAX)
    to: Literal["storage", "prep", "table"] | None = None
    drag_ms: int | None = Field(
        None, ge=0, le=600_000,
        description="simulation clients only: the drag's duration in place of the server's clock",
    )
    held_ms: int | None = Field(
        None, ge=0, le=600_000,
        description="pointer drags: pointer-down to pointer-up as the page measured it (ms)",
    )
    input: DropInput = Field(
        "pointer",
        description="how the drop was made: a pointer drag, the keyboard, or a step the page lost "
        "(a reload while a block was held)",
    )
