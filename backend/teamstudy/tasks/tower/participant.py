"""A simulated participant for the tower task, with realistic, size-dependent drag durations.

It knows its target tower and makes the move a sensible builder makes next: take a wrong block off
the top of the table, else bring the next block of the tower forward (storage to prep, prep to the
table). With probability ``noise`` it moves a random movable block somewhere legal instead, and
with probability ``idle_rate`` it lets the idle timeout start the step. A drag lasts a reaction
time plus the distance on screen at the capped speed for the block's size (600/size px per second).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["DragModel", "TowerHuman", "planned_move"]

#: On-screen distance of one task distance unit (storage-prep is 2 units, prep-table 1).
PIXELS_PER_UNIT = 140.0


@dataclass(frozen=True)
class DragModel:
    """How long a participant takes to drag a block: reaction + distance / capped speed + jitter."""

    reaction_s: float = 0.35
    jitter_s: float = 0.08
    pixels_per_unit: float = PIXELS_PER_UNIT

    def mean_seconds(self, units: int, distance: float, speed_cap: float) -> float:
        return self.reaction_s + distance * self.pixels_per_unit / (speed_cap / units)

    def sample_ms(self, rng: np.random.Generator, units: int, distance: float, speed_cap: float) -> int:
        seconds = self.mean_seconds(units, distance, speed_cap) + rng.normal(0.0, self.jitter_s)
        return int(max(0.05, seconds) * 1000)


def planned_move(state: dict[str, list[int]], target: list[int]) -> tuple[int, str]:
    """(block, destination area) of the next move toward ``target`` for a lone builder."""
    table = state["table"]
    run = 0
    while run < len(table) and table[run] == target[run]:
        run += 1
    if run < len(table):
        return table[-1], "prep"  # a wrong block is on top: take it off
    block = target[run]
    return block, ("table" if block in state["prep"] else "prep")


class TowerHuman:
    """One simulated participant of the tower study."""

    def __init__(self, rng: np.random.Generator, noise: float, idle_rate: float = 0.05,
                 drag: DragModel | None = None) -> None:
        self.rng = rng
        self.noise = noise
        self.idle_rate = idle_rate
        self.drag = drag or DragModel()

    def choose(self, view: dict[str, Any]) -> tuple[int | None, str | None]:
        """(block to press or None for the idle timeout, area to drop it on)."""
        trial = view["trial"]
        if self.rng.random() < self.idle_rate:
            return None, None
        drops = trial["legal_drops"]
        if self.rng.random() < self.noise:
            movable = [int(b) for b, targets in drops.items() if targets]
            block = movable[int(self.rng.integers(len(movable)))]
            targets = drops[str(block)]
            return block, targets[int(self.rng.integers(len(targets)))]
        return planned_move(trial["state"], trial["target"])

    def drag_ms(self, view: dict[str, Any], block: int | None, to: str | None) -> int:
        if block is None:
            return 0
        task, state = view["task"], view["trial"]["state"]
        units = task["blocks"][block]["units"]
        origin = next(area for area in ("storage", "prep", "table") if block in state[area])
        hop = {origin, to or origin}
        if hop == {"storage", "prep"}:
            distance = task["distances"]["storage_prep"]
        elif hop == {"prep", "table"}:
            distance = task["distances"]["prep_table"]
        else:
            distance = 0.5  # a drop back where it came from, or on an illegal area
        return self.drag.sample_ms(self.rng, units, distance, task["speed_cap"])

    def new_trial(self) -> None:
        """Nothing to forget: the builder reads its target from the view."""

    def observe(self, view: dict[str, Any], event: dict[str, Any]) -> None:
        """The builder plans from the state alone, not from the robot's moves."""

    def play_step(self, view: dict[str, Any], send: Callable[[dict[str, Any]], dict[str, Any]],
                  reload: Callable[[], dict[str, Any]], refresh: bool,
                  wait: Callable[[int], dict[str, Any]] | None = None) -> tuple[dict[str, Any], bool]:
        """One time step (press, then drop); with ``refresh`` the page reloads mid-drag and the
        next step ends the lost one. See tasks.plugin.SimulatedParticipant."""
        trial = view["trial"]
        pending = trial["pending"]
        if pending is not None:  # a step left under way (a refresh): end it without a move
            return send({"type": "drop", "step_index": trial["step_index"], "block": pending["block"],
                         "to": None, "drag_ms": 0}), False
        block, to = self.choose(view)
        send({"type": "press", "step_index": trial["step_index"], "block": block})
        if refresh and block is not None:
            return reload(), True  # reloaded mid-drag
        return send({"type": "drop", "step_index": trial["step_index"], "block": block, "to": to,
                     "drag_ms": self.drag_ms(view, block, to)}), False
