"""A simulated participant of the kitting task, deciding from the view alone.

The model (fixed and committed before any figure of the study was looked at; never tuned after):

- Pace. Each participant has their own pace per subtask kind, drawn once: a fetch (walk, check
  every part, carry) takes them U(8, 15) s on average, a build (place every piece) U(10, 20) s
  (the brief's browser figures). In the training trial each subtask lasts that mean x U(0.85,
  1.15). In later trials they act within their bounds: a subtask lasts the expected time the
  view gives them (their training measure) x U(0.8, 1.25), inside the [0.75, 1.5] x bounds.
- The manipulations of a subtask are spread evenly over its duration (the m manipulations at
  (i + 1) / (m + 1) of it), then the end.
- Reaction. When the co-leader says a subtask is due, they begin it after U(0.5, 2.5) s (reading
  the message, moving the pointer): a participant who reacts slowly to a tight schedule makes the
  co-leader re-sequence, as a late worker in the paper's study would.
- Allocation, manual and semi: the planning fallacy (Buehler et al. 1994; the paper reports that
  participants took a disproportionate share of the work themselves). They believe they are
  faster than they are: their own expected times look x ``optimism`` to them, ``optimism`` ~
  U(0.5, 0.8) per participant (they think they are 20-50% faster). With those times they allocate
  greedily, kit by kit, fetch then build: each subtask to the agent (of those who can do it) whose
  load would end soonest, a fetch's load including its station's. In semi they tick the subtasks
  that allocation gives them. This takes more than the autonomous allocation gives them, since
  Tercio uses their real expected times.
- Allocation screen time (the paper: about 5 min in manual, about 2 in semi, x time_scale 0.15):
  manual U(35, 55) s, semi U(12, 24) s; autonomous and training have no screen.

It never sleeps: when nothing is due it waits (the driver's ``wait``) until its next act or the
view's ``next_due_ms``, whichever is first.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = ["KittingParticipant", "greedy_allocation"]


def greedy_allocation(expected: dict[str, dict[str, float]], stations: dict[str, str], optimism: float,
                      ) -> dict[str, str]:
    """The planning-fallacy allocation: kit by kit, fetch then build, each subtask to the agent
    whose load would end soonest, the participant's own times x ``optimism``.

    Parameters
    ----------
    expected
        ``{subtask: {agent: expected s}}`` (the view's ``expected_s``), subtasks in kit order.
    stations
        The inspection station of each fetch.
    optimism
        How fast the participant believes they are (0.6: their times look 40% shorter).

    Returns
    -------
    dict
        ``{subtask: agent}`` for every subtask.
    """
    load: dict[str, float] = {}
    station_load: dict[str, float] = {}
    ready: dict[str, float] = {}
    out: dict[str, str] = {}
    for s, by_agent in expected.items():
        kit, kind = s.split(".")
        best = None
        for agent, d in by_agent.items():
            d = d * optimism if agent == "subject" else d
            begin = max(load.get(agent, 0.0), ready.get(kit, 0.0) if kind == "build" else 0.0,
                        station_load.get(stations.get(s, ""), 0.0) if kind == "fetch" else 0.0)
            if best is None or begin + d < best[0]:
                best = (begin + d, agent)
        assert best is not None
        out[s] = best[1]
        load[best[1]] = best[0]
        if kind == "fetch":
            ready[kit] = best[0]
            station_load[stations[s]] = best[0]
    return out


class KittingParticipant:
    """One simulated participant (``noise`` unused)."""

    def __init__(self, rng: np.random.Generator, noise: float = 0.0) -> None:
        self.rng = rng
        self.pace = {"fetch": float(rng.uniform(8, 15)), "build": float(rng.uniform(10, 20))}
        self.optimism = float(rng.uniform(0.5, 0.8))
        self.wait_ms = 0
        self.new_trial()

    def new_trial(self) -> None:
        self._screen_until: int | None = None
        self._begin_at: dict[str, int] = {}
        self._acts: dict[tuple[str, int], list[tuple[int, str]]] = {}

    def observe(self, view: dict[str, Any], event: dict[str, Any]) -> None:
        """Nothing to remember: every decision is made from the view."""

    def _duration_ms(self, trial: dict[str, Any], s: str) -> int:
        kind = s.partition(".")[2]
        if trial["authority"] == "training":
            return int(1000 * self.pace[kind] * self.rng.uniform(0.85, 1.15))
        return int(1000 * trial["expected_s"][s]["subject"] * self.rng.uniform(0.8, 1.25))

    def _plan_acts(self, view: dict[str, Any], s: str, begin: int) -> list[tuple[int, str]]:
        """When to do each manipulation of ``s`` and then end it (ms on the trial's clock)."""
        trial = view["trial"]
        key = (s, begin)
        if key not in self._acts:
            kit, kind = s.split(".")
            manips = view["task"]["manipulations"][kit][kind]
            d = self._duration_ms(trial, s)
            m = len(manips)
            self._acts[key] = [(begin + d * (i + 1) // (m + 1), f"m:{x}") for i, x in enumerate(manips)]
            self._acts[key].append((begin + d, "end"))
        return self._acts[key]

    def _allocation(self, view: dict[str, Any]) -> dict[str, str]:
        trial, task = view["trial"], view["task"]
        station = {f"{k['name']}.fetch": k["station"] for k in task["kits"]}
        mine = greedy_allocation(trial["expected_s"], station, self.optimism)
        if trial["authority"] == "semi":
            return {s: a for s, a in mine.items() if a == "subject"}
        return mine

    def choose(self, view: dict[str, Any]) -> tuple[list[dict[str, Any]], int | None]:
        """The events to send now, or ([], when to act next in ms on the trial's clock)."""
        trial = view["trial"]
        now, step = int(trial["now_ms"]), int(trial["step_index"])
        if trial["phase"] == "allocate":
            if self._screen_until is None:
                lo, hi = (35, 55) if trial["authority"] == "manual" else (12, 24)
                self._screen_until = now + int(1000 * self.rng.uniform(lo, hi))
            if now < self._screen_until:
                return [], self._screen_until
            return [{"type": "allocate", "step_index": step, "assignment": self._allocation(view)}], None
        if trial["phase"] != "dispatch":
            return [], None
        mine = trial["mine"]
        current = mine["current"]
        if current is not None:
            row = next(r for r in trial["subtasks"] if r["subtask"] == current)
            for t, act in self._plan_acts(view, current, int(row["begin_ms"])):
                if act.startswith("m:") and act[2:] in mine["done"]:
                    continue
                if t > now:
                    return [], t
                if act == "end":
                    return [{"type": "end_subtask", "step_index": step, "subtask": current}], None
                return [{"type": "manipulate", "step_index": step, "subtask": current, "what": act[2:]}], None
            return [], None
        nxt = mine["next"]
        if nxt is None:
            return [], None
        row = next(r for r in trial["subtasks"] if r["subtask"] == nxt)
        if row["status"] != "due":
            return [], None
        begin_at = self._begin_at.setdefault(nxt, now + int(1000 * self.rng.uniform(0.5, 2.5)))
        if now < begin_at:
            return [], begin_at
        return [{"type": "begin_subtask", "step_index": step, "subtask": nxt}], None

    def play_step(self, view: dict[str, Any], send: Callable[[dict[str, Any]], dict[str, Any]],
                  reload: Callable[[], dict[str, Any]], refresh: bool,
                  wait: Callable[[int], dict[str, Any]] | None = None) -> tuple[dict[str, Any], bool]:
        """Send what is due now, or let time pass until something is (see the module docstring)."""
        if refresh:
            return reload(), True
        events, at = self.choose(view)
        if not events:
            trial = view["trial"]
            waits = [d for d in (trial.get("next_due_ms"), at) if d is not None and d > int(trial["now_ms"])]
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
