"""A simple goal-directed participant for the navigation task, with a seedable amount of noise.

It sees only what a participant's page sees (the API's view). With probability ``noise`` it makes
a uniformly random legal move; otherwise it takes a legal move that most shortens the shortest
8-connected path to the goal it believes in (ties at random). When it knows the goal (nav 1) that
is the trial's goal; when it does not (nav 2) it believes in the goal the robot's moves have, in
total, brought the car closest to so far, and stays put until the robot has moved.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = ["GridHuman"]

Cell = tuple[int, int]
STEPS = [(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if (dx, dy) != (0, 0)]


def path_distances(task: dict[str, Any], goal: Cell) -> dict[Cell, int]:
    """Moves needed from every reachable cell to ``goal`` (breadth-first, 8-connected)."""
    blocked = {(o["x"], o["y"]) for o in task["obstacles"]}
    dist = {goal: 0}
    queue = deque([goal])
    while queue:
        x, y = queue.popleft()
        for dx, dy in STEPS:
            n = (x + dx, y + dy)
            if 0 <= n[0] < task["width"] and 0 <= n[1] < task["height"] and n not in blocked and n not in dist:
                dist[n] = dist[(x, y)] + 1
                queue.append(n)
    return dist


class GridHuman:
    """One simulated participant; call :meth:`observe` with robot moves, :meth:`choose` on its turn."""

    def __init__(self, rng: np.random.Generator, noise: float) -> None:
        self.rng = rng
        self.noise = noise
        self.evidence: dict[str, float] = {}
        self._distances: dict[tuple[str, Cell], dict[Cell, int]] = {}

    def new_trial(self) -> None:
        self.evidence = {}

    def observe(self, view: dict[str, Any], event: dict[str, Any]) -> None:
        """Accumulate how much a robot move brought the car closer to each goal."""
        if event["actor"] != "robot":
            return
        a, b = event["from"], event["to"]
        for g in view["task"]["goals"]:
            before = math.hypot(a["x"] - g["x"], a["y"] - g["y"])
            after = math.hypot(b["x"] - g["x"], b["y"] - g["y"])
            self.evidence[g["name"]] = self.evidence.get(g["name"], 0.0) + before - after

    def believed_goal(self, view: dict[str, Any]) -> str | None:
        if view["trial"]["goal"]:
            return view["trial"]["goal"]
        if not self.evidence:
            return None
        best = max(self.evidence.values())
        tied = [g for g, e in self.evidence.items() if e >= best - 1e-9]
        return tied[int(self.rng.integers(len(tied)))]

    def choose(self, view: dict[str, Any]) -> str:
        moves = view["trial"]["legal_moves"]
        if self.rng.random() < self.noise:
            return moves[int(self.rng.integers(len(moves)))]["action"]
        goal = self.believed_goal(view)
        if goal is None:
            return "idle"
        cell = next((g["x"], g["y"]) for g in view["task"]["goals"] if g["name"] == goal)
        key = (goal, cell)
        if key not in self._distances:
            self._distances[key] = path_distances(view["task"], cell)
        dist = self._distances[key]
        scored = [(dist.get((m["x"], m["y"]), 10**6), m["action"]) for m in moves]
        best = min(d for d, _ in scored)
        tied = [a for d, a in scored if d == best]
        return tied[int(self.rng.integers(len(tied)))]

    def play_step(self, view: dict[str, Any], send: Callable[[dict[str, Any]], dict[str, Any]],
                  reload: Callable[[], dict[str, Any]], refresh: bool,
                  wait: Callable[[int], dict[str, Any]] | None = None) -> tuple[dict[str, Any], bool]:
        """One move of a running trial (or, in nav 2, the prediction asked for); see
        tasks.plugin.SimulatedParticipant. Returns (view, whether it reloaded)."""
        trial = view["trial"]
        if trial.get("awaiting_prediction") is not None:
            goals = view["task"]["goals"]
            guess = self.believed_goal(view) or goals[int(self.rng.integers(len(goals)))]["name"]
            return send({"type": "predict", "step_index": trial["awaiting_prediction"], "goal": guess,
                         "confidence": int(self.rng.integers(2, 6))}), False
        event = {"type": "move", "step_index": trial["step_index"], "action": self.choose(view)}
        view = send(event)
        reloaded = False
        if refresh and view["status"] == "playing":
            # A refresh mid-trial: the page reloads its state from the server and goes on; a
            # retried request for the step already applied is refused with the current state (409).
            send(event)
            view, reloaded = reload(), True
        for seen in view.get("events", []):
            self.observe(view, seen)
        return view, reloaded
