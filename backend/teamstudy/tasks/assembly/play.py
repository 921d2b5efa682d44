"""Playing the assembly task (the play adapter of ``assembly-v1``) on a server-owned timeline.

Times are ms since the trial's start on the server's clock (``play.now_ms() - play.started_ms``).
The participant's events (``begin``, ``end``, ``command``) happen at the request's time. The robot's
events fall due at times its teammate set: a begin it scheduled, the end of its fetch, a time it
asked to be asked again at; :meth:`AssemblyPlay.advance` applies, in time order, every one due by
now (each row stamped with the time it fell due), asking the teammate again after each update. No
threads, no sleeping: the session service calls ``advance`` on every request of the session.

Choices where the paper is silent (each documented in the data dictionary too):

- An ``end`` before the activity's scaled lower bound is refused (409): the page's progress bar
  fills over the lower bound, so an honest page never sends one. An ``end`` past the upper bound
  is accepted and recorded as a bound violation, and the robot is asked again (it re-plans from the
  current time); it is also asked again at the moment the participant's activity passes its upper
  bound.
- The robot's fetch lasts a seeded draw, uniform within its scaled bounds (65-120 s x
  ``time_scale``), from the trial's condition, goal, practice flag, start time and the fetch's
  ordinal: the same trial on the same clock draws the same durations.
- A command is accepted only while the robot is free (the page disables the buttons while it is
  busy); a command is never queued.
- ``trial.step_index`` counts the participant's events only (see events.py).
- A ``place`` event (a piece of the build under way went into its outline) is a step row of its
  own, but no update of the plan: it does not move ``step_index`` (which counts the participant's
  updates: a page waiting on a step change waits for an update, not a piece) and the robot is not
  asked again on it (Chaski hears of begins and ends, as in the paper). It is idempotent by its
  content: ``placed`` must be one more than the count stored. The server keeps the count of pieces
  placed (``trial.human.placed`` in the view), so a reloaded page redraws them; an ``end`` is not
  refused for pieces not placed, since the paper's bound is on time (a simulated participant sends
  no place events).
"""

from __future__ import annotations

import copy
import zlib
from collections.abc import Mapping
from typing import Any

import numpy as np

from teamstudy.tasks.assembly.events import BeginEvent, CommandEvent, EndEvent, PlaceEvent
from teamstudy.tasks.assembly.measures import trial_measures
from teamstudy.tasks.assembly.plan import AssemblyPlan
from teamstudy.tasks.assembly.rules import (
    Executed, UnknownActivity, bag_place, begin_refusal, current_activity, finished, goal_structures,
    may_begin, structure_state,
)
from teamstudy.tasks.assembly.teammate import AssemblyTeammate, Command, Situation
from teamstudy.tasks.assembly.task import AssemblyTask
from teamstudy.tasks.play import EventConflict, EventInvalid, PlaySetup, StepRecord, TaskEvent, TrialPlay
from teamstudy.tasks.step_run import StepRun, TimedPlay

__all__ = ["AssemblyPlay"]


def _executed(data: Mapping[str, Any]) -> tuple[Executed, ...]:
    return tuple(Executed(e["agent"], e["activity"], e["begin_ms"], e["end_ms"]) for e in data["executed"])


def _say(spec: Any, activity: str, ended: bool) -> str:
    kind, _, name = activity.partition(":")
    label = spec.bag(name).label if kind == "fetch" else name
    return f"Here are the {label}." if ended else f"I'm getting the {label}."


class _Run(StepRun):
    """One request's work on a copy of the trial's state: nothing reaches ``play`` unless it ends well."""

    def summary(self) -> dict[str, Any]:
        ex = _executed(self.data)
        h, r = current_activity(ex, "human"), current_activity(ex, "robot")
        return {"human": h and h.activity, "robot": r and r.activity,
                "done": [e.activity for e in ex if e.end_ms is not None]}


class AssemblyPlay(TimedPlay):
    """The play adapter of one assembly study configuration."""

    step_counter = "human_events"
    event_types = (BeginEvent, EndEvent, CommandEvent, PlaceEvent)

    def __init__(self, task: AssemblyTask, teammates: Mapping[str, AssemblyTeammate], setup: PlaySetup) -> None:
        self.task = task
        self.spec = task.spec
        self.teammates = teammates
        self.setup = setup

    # -- the timeline ---------------------------------------------------------------------------

    def _new_run(self, play: TrialPlay, data: dict[str, Any]) -> _Run:
        return _Run(play, data)

    def _situation(self, play: TrialPlay, data: Mapping[str, Any], t: int) -> Situation:
        return Situation(plan=AssemblyPlan(self.spec, play.goal), executed=_executed(data),
                         commands=tuple(Command(c["bag"], c["t_ms"]) for c in data["commands"]), now_ms=t)

    def _draw_ms(self, play: TrialPlay, data: dict[str, Any], bounds: tuple[int, int]) -> int:
        key = f"{play.condition}|{play.goal}|{int(play.practice)}|{play.started_ms}|{data['draws']}"
        data["draws"] += 1
        rng = np.random.default_rng(zlib.crc32(key.encode()))
        return int(rng.integers(bounds[0], bounds[1] + 1))

    def _start_robot(self, run: _Run, activity: str, t: int, decision: dict[str, Any]) -> None:
        data, play = run.data, run.play
        bounds = self.spec.bounds("robot", activity)
        due = t + self._draw_ms(play, data, bounds)
        bag = activity.partition(":")[2]
        commanded = any(c["bag"] == bag and c["t_ms"] <= t for c in data["commands"])
        record = {"agent": "robot", "activity": activity, "begin_ms": t, "end_ms": None, "due_ms": due,
                  "commanded": commanded}
        run.record("robot", f"begin:{activity}", t, lambda: data["executed"].append(record),
                   details={"due_ms": due, "bounds_ms": list(bounds), "commanded": commanded,
                            "say": _say(self.spec, activity, False)}, decision=decision)

    def _ask(self, run: _Run, t: int) -> None:
        """Ask the teammate, if the robot is free; a begin now starts at once."""
        data, play = run.data, run.play
        data["robot_next"], data["ask_ms"] = None, None
        if data["done"] or current_activity(_executed(data), "robot") is not None:
            return
        choice = self.teammates[play.condition].decide(self._situation(play, data, t))
        decision = {**choice.to_json(), "t_ms": t}
        if choice.ask_again_ms is not None and choice.ask_again_ms > t:
            data["ask_ms"] = int(choice.ask_again_ms)
        if choice.activity is None:
            return
        begin = t if choice.begin_ms is None else max(t, int(choice.begin_ms))
        if begin > t:
            data["robot_next"] = {"activity": choice.activity, "begin_ms": begin, "decision": decision}
        elif self._robot_may(play, data, choice.activity):
            self._start_robot(run, choice.activity, t, decision)

    def _robot_may(self, play: TrialPlay, data: Mapping[str, Any], activity: str) -> bool:
        try:
            return begin_refusal(self.spec, play.goal, _executed(data), "robot", activity) is None
        except UnknownActivity:
            return False

    def _due(self, play: TrialPlay, data: Mapping[str, Any]) -> tuple[int, int, str] | None:
        """The next timeline event: (time, order, kind), or None."""
        due: list[tuple[int, int, str]] = []
        for e in data["executed"]:
            if e["agent"] == "robot" and e["end_ms"] is None:
                due.append((e["due_ms"], 0, "end"))
        if data["robot_next"] is not None:
            due.append((data["robot_next"]["begin_ms"], 1, "begin"))
        if data["ask_ms"] is not None:
            due.append((data["ask_ms"], 2, "ask"))
        human = current_activity(_executed(data), "human")
        if human is not None and data["overrun_asked"] != [human.activity, human.begin_ms]:
            due.append((human.begin_ms + self.spec.bounds("human", human.activity)[1] + 1, 3, "overrun"))
        return min(due) if due else None

    def _run_until(self, run: _Run, until: int) -> None:
        data, play = run.data, run.play
        while not data["done"]:
            due = self._due(play, data)
            if due is None or due[0] > until:
                return
            t, _, kind = due
            if kind == "end":
                record = next(e for e in data["executed"] if e["agent"] == "robot" and e["end_ms"] is None)

                def end(record: dict[str, Any] = record, t: int = t) -> None:
                    record["end_ms"] = t
                run.record("robot", f"end:{record['activity']}", t, end,
                           details={"duration_ms": t - record["begin_ms"],
                                    "say": _say(self.spec, record["activity"], True)})
                self._ask(run, t)
            elif kind == "begin":
                planned = data["robot_next"]
                data["robot_next"] = None
                if self._robot_may(play, data, planned["activity"]):
                    self._start_robot(run, planned["activity"], t, planned["decision"])
                else:
                    self._ask(run, t)
            elif kind == "ask":
                self._ask(run, t)
            else:
                human = current_activity(_executed(data), "human")
                assert human is not None
                data["overrun_asked"] = [human.activity, human.begin_ms]
                self._ask(run, t)

    def next_due_ms(self, play: TrialPlay) -> int | None:
        """When the next robot event falls due (ms since the trial's start), or None."""
        due = self._due(play, play.state or {}) if play.state else None
        return None if due is None else due[0]

    # -- the adapter ----------------------------------------------------------------------------

    def begin(self, play: TrialPlay) -> tuple[bool, list[dict[str, Any]]]:
        data: dict[str, Any] = {"executed": [], "commands": [], "robot_next": None, "ask_ms": None,
                                "overrun_asked": None, "human_events": 0, "violations": 0, "done": False,
                                "draws": 0}
        run = _Run(play, data)
        t = self._t(play)
        self._ask(run, t)
        run.commit()
        return False, [self._event_json(r) for r in run.rows]

    def apply(self, play: TrialPlay, event: TaskEvent) -> tuple[bool, dict[str, Any]]:
        run, t = self._open(play, event)
        data = run.data
        executed = _executed(data)
        if isinstance(event, BeginEvent):
            self._begin(run, event.activity, executed, t)
        elif isinstance(event, EndEvent):
            self._end(run, event.activity, executed, t)
        elif isinstance(event, PlaceEvent):
            self._place(run, event.activity, event.placed, executed, t)
        elif isinstance(event, CommandEvent):
            self._command(run, event.bag, executed, t)
        if not isinstance(event, PlaceEvent):  # a piece is no update: step_index and the robot stay
            data["human_events"] += 1
            self._ask(run, t)
        return self._close(run, t)

    def _begin(self, run: _Run, activity: str, executed: tuple[Executed, ...], t: int) -> None:
        try:
            refusal = begin_refusal(self.spec, run.play.goal, executed, "human", activity)
        except (UnknownActivity, KeyError) as exc:
            raise EventInvalid(str(exc)) from None
        if refusal is not None:
            raise EventConflict(refusal)
        bounds = self.spec.bounds("human", activity)
        record = {"agent": "human", "activity": activity, "begin_ms": t, "end_ms": None}
        run.record("human", f"begin:{activity}", t, lambda: run.data["executed"].append(record),
                   details={"bounds_ms": list(bounds)})

    def _end(self, run: _Run, activity: str, executed: tuple[Executed, ...], t: int) -> None:
        data = run.data
        under_way = current_activity(executed, "human")
        if under_way is None or under_way.activity != activity:
            doing = "nothing" if under_way is None else under_way.activity
            raise EventConflict(f"{activity} is not under way (you are doing {doing})")
        lo, hi = self.spec.bounds("human", activity)
        took = t - under_way.begin_ms
        if took < lo:
            raise EventConflict(f"{activity} takes at least {lo / 1000:.1f} s: {took / 1000:.1f} s so far")
        over = took - hi if took > hi else None
        record = next(e for e in data["executed"] if e["agent"] == "human" and e["end_ms"] is None)

        def end() -> None:
            record["end_ms"] = t
            data["violations"] += over is not None
            data["done"] = finished(self.spec, run.play.goal, _executed(data))
        run.record("human", f"end:{activity}", t, end,
                   details={"duration_ms": took, "bounds_ms": [lo, hi], "bound_violation_ms": over})

    def _place(self, run: _Run, activity: str, placed: int, executed: tuple[Executed, ...], t: int) -> None:
        under_way = current_activity(executed, "human")
        if under_way is None or under_way.activity != activity or not activity.startswith("build:"):
            doing = "nothing" if under_way is None else under_way.activity
            raise EventConflict(f"{activity} is not the build under way (you are doing {doing})")
        pieces = self.spec.part(activity).pieces
        record = next(e for e in run.data["executed"] if e["agent"] == "human" and e["end_ms"] is None)
        before = int(record.get("placed", 0))
        if placed != before + 1 or placed > pieces:
            raise EventConflict(f"{before} of the {pieces} pieces are placed: piece {placed} cannot be next")

        def place() -> None:
            record["placed"] = placed
        run.record("human", f"place:{activity}", t, place, details={"placed": placed, "pieces": pieces})

    def _command(self, run: _Run, bag: str, executed: tuple[Executed, ...], t: int) -> None:
        play, data = run.play, run.data
        if not self.teammates[play.condition].takes_commands:
            raise EventInvalid("this robot takes no commands: it chooses its own activities")
        try:
            label = self.spec.bag(bag).label
        except KeyError:
            raise EventInvalid(f"unknown bag {bag!r}") from None
        refusal = begin_refusal(self.spec, play.goal, executed, "robot", f"fetch:{bag}")
        if refusal is not None:
            raise EventConflict(refusal)
        run.record("human", f"command:{bag}", t, lambda: data["commands"].append({"bag": bag, "t_ms": t}),
                   details={"say": f"Robot, bring me the {label}."})

    # -- what the page sees ---------------------------------------------------------------------

    def task_view(self) -> dict[str, Any]:
        spec = self.spec
        return {
            "type": self.task.task_id,
            "time_scale": spec.time_scale,
            "best_time_s": spec.best_time_s,
            "bags": [{"name": b.name, "label": b.label, "color": b.color, "shape": b.shape,
                      "human_ms": list(b.human_ms), "robot_ms": list(b.robot_ms)} for b in spec.bags],
            "structures": [{"name": s.name, "label": s.label, "after": list(s.after),
                            "parts": [{"activity": p.activity, "name": p.name, "bounds_ms": list(p.human_ms),
                                       "bags": list(p.bags), "pieces": p.pieces} for p in s.parts]}
                           for s in spec.structures],
        }

    def trial_view(self, play: TrialPlay, *, active: bool) -> dict[str, Any]:
        """The trial as of now: the timeline is projected to now without storing anything (a poll
        that the service has not advanced yet still sees the robot where it is)."""
        goal_names = [s.name for s in goal_structures(self.spec, play.goal)]
        if not active or play.state is None:
            return {"structures_to_build": goal_names}
        t = self._t(play)
        run = _Run(play, copy.deepcopy(play.state))
        self._run_until(run, t)
        data = run.data
        executed = _executed(data)
        spec = self.spec
        human = current_activity(executed, "human")
        allowed = set(may_begin(spec, play.goal, executed, "human"))
        parts = []
        for s in goal_structures(spec, play.goal):
            for p in s.parts:
                e = next((x for x in executed if x.activity == p.activity), None)
                parts.append({"activity": p.activity, "structure": s.name,
                              "state": "waiting" if e is None else ("under_way" if e.end_ms is None else "done"),
                              "begin_ms": e and e.begin_ms, "end_ms": e and e.end_ms,
                              "may_begin": p.activity in allowed,
                              "why_not": None if p.activity in allowed or e is not None else
                              begin_refusal(spec, play.goal, executed, "human", p.activity)})
        needed = {b for s in goal_structures(spec, play.goal) for p in s.parts for b in p.bags}
        takes_commands = self.teammates[play.condition].takes_commands
        bags = []
        for b in spec.bags:
            fetch = f"fetch:{b.name}"
            bags.append({"name": b.name, "place": bag_place(executed, b.name), "needed": b.name in needed,
                         "may_fetch": fetch in allowed,
                         "why_not": None if fetch in allowed else begin_refusal(spec, play.goal, executed, "human", fetch),
                         "may_command": takes_commands and b.name in needed
                         and begin_refusal(spec, play.goal, executed, "robot", fetch) is None})
        robot_record = next((e for e in data["executed"] if e["agent"] == "robot" and e["end_ms"] is None), None)
        last_robot = next((e for e in reversed(data["executed"]) if e["agent"] == "robot" and e["end_ms"] is not None), None)
        due = self._due(play, data)
        return {
            "now_ms": t,
            "step_index": data["human_events"],
            "structures_to_build": goal_names,
            "structure_states": {s.name: structure_state(executed, s) for s in goal_structures(spec, play.goal)},
            "parts": parts,
            "bags": bags,
            "human": None if human is None else {
                "activity": human.activity, "begin_ms": human.begin_ms,
                "bounds_ms": list(spec.bounds("human", human.activity)),
                "placed": next(int(e.get("placed", 0)) for e in data["executed"]
                               if e["agent"] == "human" and e["end_ms"] is None)},
            "robot": None if robot_record is None else {
                "activity": robot_record["activity"], "begin_ms": robot_record["begin_ms"],
                "due_ms": robot_record["due_ms"], "say": _say(spec, robot_record["activity"], False)},
            "robot_last": None if last_robot is None else {
                "activity": last_robot["activity"], "end_ms": last_robot["end_ms"],
                "say": _say(spec, last_robot["activity"], True)},
            "may_begin": sorted(allowed),
            "takes_commands": takes_commands,
            "commands": [c["bag"] for c in data["commands"]],
            "next_due_ms": None if due is None else due[0],
        }

    # -- measures -------------------------------------------------------------------------------

    def measures(self, play: TrialPlay) -> dict[str, Any]:
        data = play.state or {"executed": [], "commands": [], "violations": 0, "done": False}
        executed = _executed(data)
        m = trial_measures(executed, len(data["commands"]), int(data["violations"]), self._t(play))
        return {
            "status": "succeeded" if data["done"] else "failed",
            "reward": None,  # no points in this task: the column stays blank
            "human_moves": sum(1 for e in executed if e.agent == "human" and e.end_ms is not None),
            "robot_moves": m.robot_retrievals,
            "path_length": play.next_step,
            "completion_s": m.completion_ms / 1000,
            "idle_s": m.idle_ms / 1000,
            "idle_intervals_ms": [list(i) for i in m.idle],
            "robot_retrievals": m.robot_retrievals,
            "human_retrievals": m.human_retrievals,
            "commands": m.commands,
            "bound_violations": m.bound_violations,
        }

    def outcome(self, measures: Mapping[str, Any]) -> dict[str, Any]:
        """What the page shows after a trial: its completion time beside the best time so far."""
        return {"completion_s": measures.get("completion_s"), "best_time_s": self.spec.best_time_s,
                "idle_s": measures.get("idle_s")}
