"""A simulated participant of the assembly task, deciding from the view alone.

The model (fixed before anything on the robot's side was tuned):

- It builds the structures in the study's order (S1, S2, then S3), bottom up.
- Every activity it does lasts a draw uniform within the activity's scaled human bounds (Table 1
  x ``time_scale``, as the view gives them), so it never ends one before its lower bound.
- Between structures (where rule 2 allows one bag), before beginning a structure's base, it fetches
  the first bag that structure needs that is still on the floor and that the robot is not carrying.
- When the next part's bags are not at the table, it fetches one itself if the rules allow,
  otherwise it waits for the robot.
- Explicit teaming: when it begins a build, it commands the next bag it will need (the first, in
  its building order, still on the floor), if the robot is free then; while it waits for a bag and
  the robot is free, it commands that bag. It does not watch the robot during a build.

It never sleeps. When nothing is due, ``play_step`` reloads the view and sets ``wait_ms``: how
long, on the server's clock, it would wait before its next act (the end of its activity under way
or the next robot event, whichever is first). A driver on a virtual clock advances the clock by
``wait_ms`` after such a step; the conformance test's clock moves by itself.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = ["AssemblyHuman"]


class AssemblyHuman:
    """One simulated participant (``noise`` is unused: the model has no mistakes to make)."""

    def __init__(self, rng: np.random.Generator, noise: float = 0.0) -> None:
        self.rng = rng
        self.noise = noise
        self.wait_ms = 0
        self._ends: dict[tuple[str, int], int] = {}

    def new_trial(self) -> None:
        self._ends = {}
        self.wait_ms = 0

    def observe(self, view: dict[str, Any], event: dict[str, Any]) -> None:
        """Nothing to remember: every decision is made from the view."""

    def _end_at(self, human: dict[str, Any]) -> int:
        key = (human["activity"], int(human["begin_ms"]))
        if key not in self._ends:
            lo, hi = human["bounds_ms"]
            self._ends[key] = int(human["begin_ms"]) + int(self.rng.integers(lo, hi + 1))
        return self._ends[key]

    @staticmethod
    def _next_part(trial: dict[str, Any]) -> dict[str, Any] | None:
        return next((p for p in trial["parts"] if p["state"] == "waiting"), None)

    @staticmethod
    def _bags_ahead(view: dict[str, Any], from_part: str | None, structure: str | None = None) -> list[str]:
        """The bags still on the floor that the parts from ``from_part`` on need, in building order
        (only ``structure``'s when given)."""
        trial, task = view["trial"], view["task"]
        needs = {p["activity"]: p["bags"] for s in task["structures"] for p in s["parts"]}
        places = {b["name"]: b["place"] for b in trial["bags"]}
        order = [p for p in trial["parts"] if p["state"] == "waiting"]
        if structure is not None:
            order = [p for p in order if p["structure"] == structure]
        out: list[str] = []
        for p in order:
            out += [b for b in needs[p["activity"]] if places[b] == "floor" and b not in out]
        return out

    def choose(self, view: dict[str, Any]) -> list[dict[str, Any]]:
        """The events to send now (in order), or [] to wait."""
        trial = view["trial"]
        step = trial["step_index"]
        human = trial["human"]
        if human is not None:
            if trial["now_ms"] >= self._end_at(human):
                return [{"type": "end", "step_index": step, "activity": human["activity"]}]
            return []
        part = self._next_part(trial)
        if part is None:
            return []
        bags = {b["name"]: b for b in trial["bags"]}
        robot_free = trial["robot"] is None
        starting = trial["structure_states"][part["structure"]] == "untouched"
        if starting:  # between structures: fetch this structure's first missing bag myself
            mine = self._bags_ahead(view, part["activity"], part["structure"])
            if mine and bags[mine[0]]["may_fetch"]:
                return [{"type": "begin", "step_index": step, "activity": f"fetch:{mine[0]}"}]
        if part["may_begin"]:
            events = [{"type": "begin", "step_index": step, "activity": part["activity"]}]
            ahead = self._bags_ahead(view, part["activity"])
            if trial["takes_commands"] and robot_free and ahead and bags[ahead[0]]["may_command"]:
                events.append({"type": "command", "step_index": step + 1, "bag": ahead[0]})
            return events
        missing = self._bags_ahead(view, part["activity"])[:1]
        for bag in missing:
            if bags[bag]["may_fetch"]:
                return [{"type": "begin", "step_index": step, "activity": f"fetch:{bag}"}]
            if trial["takes_commands"] and robot_free and bags[bag]["may_command"]:
                return [{"type": "command", "step_index": step, "bag": bag}]
        return []

    def play_step(self, view: dict[str, Any], send: Callable[[dict[str, Any]], dict[str, Any]],
                  reload: Callable[[], dict[str, Any]], refresh: bool,
                  wait: Callable[[int], dict[str, Any]] | None = None) -> tuple[dict[str, Any], bool]:
        """Send what is due now, or let time pass until something is (``wait``, the driver's; without
        one it reloads and leaves the time in ``wait_ms``); with ``refresh`` it reloads before
        acting, as a participant who presses F5 would."""
        if refresh:
            return reload(), True
        events = self.choose(view)
        if not events:
            trial = view["trial"]
            waits = [d for d in (trial.get("next_due_ms"),) if d is not None]
            if trial["human"] is not None:
                waits.append(self._end_at(trial["human"]))
            self.wait_ms = max(1, min(waits) - int(trial["now_ms"])) if waits else 1000
            if wait is not None:
                return wait(self.wait_ms), False
            return reload(), False
        self.wait_ms = 0
        for event in events:
            view = send(event)
            if view.get("status") != "playing":
                break
        return view, False
