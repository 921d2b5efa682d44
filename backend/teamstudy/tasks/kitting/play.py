"""Playing the kitting task (the play adapter of ``kitting-v1``) on a server-owned timeline.

Times are ms since the trial's start on the server's clock; Tercio's problem and the dispatcher
work in seconds on the same clock. A trial has three phases: ``allocate`` (manual and semi: the
allocation screen, until the ``allocate`` event), ``dispatch`` (the schedule runs) and ``over``.
Autonomous and training trials begin at ``dispatch``: the co-leader allocates when the trial
begins.

The schedule (planning/tercio/dispatch_plan.py) is executed by the dispatcher of
planning/dispatcher.py over its minimal dispatchable network; the trial's state keeps the plan
and the time points executed, and every request replays them (the network is cached by content).
The co-leader and the assistant begin a subtask as soon as the dispatcher enables it and its
window opens (the first subtask of their order not yet begun), and end it after a seeded draw
uniform within their scaled bounds (from the trial's condition, goal, start time and the draw's
ordinal, as the assembly task's robot). The participant's subtask is ``due`` when the dispatcher
enables it and its window opens; they begin it, do its manipulations and end it, at their own
pace. :meth:`KittingPlay.advance` applies, in time order, every teammate event due by now.

Running late. When the dispatcher can no longer meet the STN (a time point's window closes
before it is executed, or an execution falls outside its window: the participant began or ended
late, or early, beyond the schedule's flexibility), the co-leader re-sequences the rest, keeping
the allocation, with the done and running subtasks fixed (``resequence``); a step row
``resequence`` records it, its reason, the new plan and the solver's time.

Choices where the paper is silent (also in the data dictionary and the study's notes):
- ``trial.step_index`` counts the participant's updates (allocate, begin and end); a manipulation
  is a step row but does not move it (as assembly's ``place``).
- An ``end_subtask`` is accepted at any time once every manipulation is done: the participant's
  durations are their own (one faster than their lower bound only makes the co-leader
  re-sequence).
- The training trial: the participant fetches and builds every kit alone, kit by kit, dispatched
  through the same task list (so it is also the practice round on the dispatcher); the durations
  measured there feed every later trial's problem (problem.py).
"""

from __future__ import annotations

import copy
import json
import math
import zlib
from collections.abc import Mapping
from functools import lru_cache
from typing import Any, Protocol

import numpy as np

from teamstudy.planning.dispatchable import DispatchableNetwork, minimal_dispatchable_network
from teamstudy.planning.dispatcher import DispatchState, enabled, execute, start_dispatch
from teamstudy.planning.errors import NotDispatchable
from teamstudy.planning.stn import TOLERANCE
from teamstudy.planning.tercio import NoSchedulableAllocation, TercioProblem
from teamstudy.planning.tercio.dispatch_plan import DispatchPlan
from teamstudy.planning.tercio.sequencer import ORIGIN, finish_point, start_point
from teamstudy.tasks.kitting.events import AllocateEvent, BeginSubtaskEvent, EndSubtaskEvent, ManipulateEvent
from teamstudy.tasks.kitting.measures import trial_measures
from teamstudy.tasks.kitting.problem import kitting_problem, training_durations
from teamstudy.tasks.kitting.rules import (
    AGENTS, ASSISTANT, CO_LEADER, SUBJECT, can_do, kind_of, manipulation_refusal, manipulations_done,
)
from teamstudy.tasks.kitting.task import TRAINING, KittingTask
from teamstudy.tasks.play import EventConflict, EventInvalid, PlaySetup, StepRecord, TaskEvent, TrialPlay
from teamstudy.tasks.step_run import StepRun, TimedPlay

__all__ = ["KittingPlay", "KittingTeammate"]

SIMULATED = (CO_LEADER, ASSISTANT)
#: The step rows' actor of the participant (every task's participant rows say ``human``).
HUMAN = "human"


def _actor(agent: str) -> str:
    return HUMAN if agent == SUBJECT else agent


class KittingTeammate(Protocol):
    """What the adapter asks of a co-leader (agents/tercio's ``TercioCoLeader`` is one)."""

    authority: str

    def allocate(self, problem: TercioProblem, picks: Mapping[str, str], now_s: float) -> Any: ...

    def reference_share(self, problem: TercioProblem) -> tuple[float, float]: ...

    def training_plan(self, problem: TercioProblem, now_s: float) -> Any: ...

    def resequence(self, plan: DispatchPlan, done: Mapping[str, tuple[float, float]],
                   running: Mapping[str, float], now_s: float) -> tuple[DispatchPlan, float]: ...


@lru_cache(maxsize=64)
def _problem(text: str) -> TercioProblem:
    return TercioProblem.from_json(json.loads(text))


@lru_cache(maxsize=256)
def _network(problem_text: str, plan_text: str) -> tuple[DispatchPlan, DispatchableNetwork, dict[str, int]]:
    plan = DispatchPlan.from_json(_problem(problem_text), json.loads(plan_text))
    net = minimal_dispatchable_network(plan.stn(unit=1000.0))  # whole ms: exact windows
    return plan, net, {p: i for i, p in enumerate(net.points)}


#: The latest replay of each plan in this process: (points executed, the dispatcher's state).
_REPLAYS: dict[tuple[str, str], tuple[list[tuple[str, float]], DispatchState]] = {}


def _ms(seconds: float) -> int:
    return int(math.ceil(seconds * 1000 - 1e-6))


class _Run(StepRun):
    """One request's work on a copy of the trial's state: nothing reaches ``play`` unless it ends well."""

    def __init__(self, play: TrialPlay, data: dict[str, Any]) -> None:
        super().__init__(play, data)
        self.plan: DispatchPlan | None = None
        self.net: DispatchableNetwork | None = None
        self.index: dict[str, int] = {}
        self._state: DispatchState | None = None
        self._enabled: np.ndarray | None = None
        self.problem_text = json.dumps(data["problem"], sort_keys=True) if data.get("problem") else ""
        if data.get("plan") is not None:
            self.load()

    @property
    def state(self) -> DispatchState | None:
        return self._state

    @state.setter
    def state(self, value: DispatchState | None) -> None:
        self._state, self._enabled = value, None

    @property
    def enabled(self) -> np.ndarray:
        """The dispatcher's enabled points in the current state (computed once per state)."""
        assert self.net is not None and self._state is not None
        if self._enabled is None:
            self._enabled = enabled(self.net, self._state)
        return self._enabled

    def load(self) -> None:
        """The dispatcher's state (ms): the plan's network, its facts, then every point executed
        since (the replay of the last request is kept, so a request replays only what it adds)."""
        d = self.data
        plan_text = json.dumps(d["plan"], sort_keys=True)
        self.plan, self.net, self.index = _network(self.problem_text, plan_text)
        executed = [(p, float(t)) for p, t in d["executed"]]
        key = (self.problem_text, plan_text)
        kept = _REPLAYS.get(key)
        if kept is not None and kept[0] == executed[:len(kept[0])]:
            done, state = kept
        else:
            done = []
            state = execute(self.net, start_dispatch(self.net), int(self.net.leader[self.index[ORIGIN]]), 0.0)
        for point, t in executed[len(done):]:
            state = execute(self.net, state, point, t)
        if len(_REPLAYS) > 512:
            _REPLAYS.clear()
        _REPLAYS[key] = (executed, state)
        self.state = state

    def summary(self) -> dict[str, Any]:
        runs = self.data["runs"]
        return {a: next((s for s, r in runs.items() if r["agent"] == a and r["end_ms"] is None), None)
                for a in AGENTS} | {"done": sum(1 for r in runs.values() if r["end_ms"] is not None)}


class KittingPlay(TimedPlay):
    """The play adapter of one kitting study configuration."""

    step_counter = "events"
    event_types = (AllocateEvent, BeginSubtaskEvent, ManipulateEvent, EndSubtaskEvent)

    def __init__(self, task: KittingTask, teammates: Mapping[str, KittingTeammate], setup: PlaySetup) -> None:
        self.task = task
        self.params = task.params
        self.teammates = teammates
        self.setup = setup

    # -- helpers --------------------------------------------------------------------------------

    def _new_run(self, play: TrialPlay, data: dict[str, Any]) -> _Run:
        return _Run(play, data)

    def _authority(self, play: TrialPlay) -> str:
        return TRAINING if play.goal == TRAINING else self.teammates[play.condition].authority

    def _draw_ms(self, run: _Run, agent: str, subtask: str) -> int:
        play, data = run.play, run.data
        key = f"{play.condition}|{play.goal}|{int(play.practice)}|{play.started_ms}|{data['draws']}"
        data["draws"] += 1
        p = _problem(run.problem_text)
        a, j = p.agent_index[agent], p.subtask_index[subtask]
        lo, hi = _ms(float(p.lower[a, j])), int(float(p.upper[a, j]) * 1000)
        rng = np.random.default_rng(zlib.crc32(key.encode()))
        return int(rng.integers(lo, max(lo, hi) + 1))

    @staticmethod
    def _agent(run: _Run, subtask: str) -> str:
        assert run.plan is not None
        return run.plan.agent_of[run.plan.problem.subtask_index[subtask]]

    def _next_of(self, run: _Run, agent: str) -> str | None:
        """The agent's first subtask, in its order, not yet begun."""
        assert run.plan is not None
        order = run.plan.agent_orders[run.plan.problem.agent_index[agent]]
        return next((s for s in order if s not in run.data["runs"]), None)

    def _window(self, run: _Run, point: str) -> tuple[bool, float, float]:
        """(may execute, lower, upper) of a time point now (ms). A start may execute when the
        dispatcher enables it and every subtask that must finish before it (fetch before build,
        eq. 11, the agent's and the station's previous subtask) has finished: a zero-length
        ordering edge would let the dispatcher start it first, bounding the predecessor's end by
        its start, and the predecessor's duration is not the dispatcher's to choose."""
        assert run.net is not None and run.state is not None
        i = run.index[point]
        on = bool(run.enabled[i])
        if on and point.endswith(":start"):
            ended = {s for s, r in run.data["runs"].items() if r["end_ms"] is not None}
            on = self._predecessors(run, point.rpartition(":")[0]) <= ended
        return on, float(run.state.lb[i]), float(run.state.ub[i])

    @staticmethod
    def _predecessors(run: _Run, s: str) -> set[str]:
        assert run.plan is not None
        plan = run.plan
        p = plan.problem
        out = {p.subtasks[b] for b, a in p.precedence_pairs if p.subtasks[a] == s}
        for order in (*plan.agent_orders, *plan.station_orders):
            if s in order and order.index(s) > 0:
                out.add(order[order.index(s) - 1])
        return out

    def _running(self, run: _Run, agent: str) -> str | None:
        return next((s for s, r in run.data["runs"].items() if r["agent"] == agent and r["end_ms"] is None), None)

    # -- the timeline ---------------------------------------------------------------------------

    def _due(self, run: _Run) -> tuple[int, int, str, str | None] | None:
        """The next timeline event: (ms, order, kind, subtask), or None."""
        data = run.data
        if data["phase"] != "dispatch" or run.state is None:
            return None
        due: list[tuple[int, int, str, str | None]] = []
        for s, r in data["runs"].items():
            if r["agent"] != SUBJECT and r["end_ms"] is None:
                due.append((r["due_ms"], 0, "end", s))
        for agent in SIMULATED:
            if self._running(run, agent) is None:
                s = self._next_of(run, agent)
                if s is not None:
                    on, lb, _ = self._window(run, start_point(s))
                    if on:
                        due.append((max(int(math.ceil(lb)), int(run.state.now)), 1, "begin", s))
        open_ub = run.state.ub[~run.state.executed]
        if len(open_ub) and np.isfinite(open_ub).any():
            # 1 ms past the closing window (a whole ms past it, not a float's breadth).
            due.append((int(math.floor(float(np.min(open_ub)))) + 1, 2, "late", None))
        return min(due) if due else None

    def _run_until(self, run: _Run, until: int) -> None:
        data = run.data
        for _ in range(1000):
            due = self._due(run)
            if due is None or due[0] > until:
                return
            t, _, kind, s = due
            if kind == "end":
                assert s is not None
                self._end(run, s, t)
            elif kind == "begin":
                assert s is not None
                self._begin(run, self._agent(run, s), s, t)
            else:
                self._resequence(run, t, "a time point's window closed before it was executed")
            if data["phase"] != "dispatch":
                return
        raise RuntimeError("the timeline did not settle")  # pragma: no cover - a bug, not an input

    def _execute(self, run: _Run, point: str, t_ms: int) -> None:
        """Execute ``point`` at ``t_ms`` (clipped into its window when within a ms of it); when the
        dispatcher refuses, re-sequence (the fact is already in ``runs``)."""
        assert run.net is not None and run.state is not None
        _, lb, ub = self._window(run, point)
        t = float(t_ms)
        if lb - 1 <= t < lb:
            t = lb
        elif ub < t <= ub + 1:
            t = ub
        # The fact is the time executed (a re-sequence fixes it: it must agree with the network).
        subtask, _, end = point.rpartition(":")
        run.data["runs"][subtask]["begin_s" if end == "start" else "end_s"] = t / 1000
        try:
            run.state = execute(run.net, run.state, point, t)
        except NotDispatchable as exc:
            self._resequence(run, t_ms, str(exc))
            return
        run.data["executed"].append([point, t])

    def _facts(self, run: _Run) -> tuple[dict[str, tuple[float, float]], dict[str, float]]:
        done, running = {}, {}
        for s, r in run.data["runs"].items():
            if r["end_s"] is not None:
                done[s] = (r["begin_s"], r["end_s"])
            else:
                running[s] = r["begin_s"]
        return done, running

    def _resequence(self, run: _Run, t_ms: int, reason: str) -> None:
        data = run.data
        assert run.plan is not None
        done, running = self._facts(run)
        now_s = max([t_ms / 1000, *(e for _, e in done.values()), *running.values()])
        teammate = self.teammates[run.play.condition]
        new, wall = teammate.resequence(run.plan, done, running, now_s)
        plan_json = new.to_json()

        def change() -> None:
            data["plan"] = plan_json
            data["executed"] = []
            data["resequences"] += 1
            data["resequence_s"] += wall
            data["said"] = {"text": "I have re-sequenced the work.", "t_ms": t_ms}
        run.record(CO_LEADER, "resequence", t_ms, change,
                   decision={"reason": reason, "plan": plan_json, "solver_s": wall,
                             "dropped_deadlines": list(new.dropped_deadlines), "open_upper": list(new.open_upper)})
        run.load()

    def _begin(self, run: _Run, agent: str, s: str, t_ms: int) -> None:
        data = run.data
        record: dict[str, Any] = {"agent": agent, "begin_ms": t_ms, "end_ms": None, "begin_s": t_ms / 1000,
                                  "end_s": None, "done": []}
        details: dict[str, Any] = {"agent": agent, "station": self.task.station_of(s)}
        if agent != SUBJECT:
            record["due_ms"] = t_ms + self._draw_ms(run, agent, s)
            details["due_ms"] = record["due_ms"]
        run.record(_actor(agent), f"begin:{s}", t_ms, lambda: data["runs"].__setitem__(s, record), details=details)
        self._execute(run, start_point(s), t_ms)

    def _end(self, run: _Run, s: str, t_ms: int) -> None:
        data = run.data
        record = data["runs"][s]

        def change() -> None:
            record["end_ms"] = t_ms
            record["end_s"] = t_ms / 1000
        run.record(_actor(record["agent"]), f"end:{s}", t_ms, change,
                   details={"agent": record["agent"], "duration_ms": t_ms - record["begin_ms"]})
        self._execute(run, finish_point(s), t_ms)
        if all(s2 in data["runs"] and data["runs"][s2]["end_ms"] is not None for s2 in self.task.subtasks):
            data["phase"], data["done"] = "over", True

    # -- allocation -----------------------------------------------------------------------------

    def _check_assignment(self, authority: str, assignment: Mapping[str, str]) -> None:
        subtasks = set(self.task.subtasks)
        unknown = sorted(set(assignment) - subtasks)
        if unknown:
            raise EventInvalid(f"unknown subtasks: {', '.join(unknown)}")
        if authority == "manual":
            missing = [s for s in self.task.subtasks if s not in assignment]
            if missing:
                raise EventInvalid(f"assign every subtask: {', '.join(missing)} left")
            bad = [f"{s} to {a}" for s, a in assignment.items() if not can_do(a, s)]
            if bad:
                raise EventInvalid(f"the co-leader only fetches: {', '.join(bad)}")
        elif authority == "semi":
            others = [s for s, a in assignment.items() if a != SUBJECT]
            if others:
                raise EventInvalid(f"pick your own subtasks only (each \"subject\"): {', '.join(others)}")
        else:
            raise EventConflict(f"nothing to allocate in the {authority} condition")

    def _schedule(self, run: _Run, picks: Mapping[str, str], t_ms: int) -> None:
        play, data = run.play, run.data
        authority = data["authority"]
        teammate = self.teammates[play.condition]
        problem = _problem(run.problem_text)
        if authority == TRAINING:
            planned = teammate.training_plan(problem, t_ms / 1000)
            reference: float | None = None
        else:
            try:
                planned = teammate.allocate(problem, picks, t_ms / 1000)
            except NoSchedulableAllocation as exc:
                if authority not in ("manual", "semi"):
                    raise
                # The participant's choices leave no schedule that meets every kit's deadline:
                # a choice to make again (422), not a server error.
                limit = self.params.deadline_s * self.params.time_scale
                raise EventInvalid(
                    "the co-leader cannot schedule these choices: every kit must be built within "
                    f"{limit:.0f} s of the start of its fetch, and these choices leave no order that "
                    "does it. Give some of your subtasks to the others and send again.") from exc
            reference = planned.subject_share if authority == "autonomous" else teammate.reference_share(problem)[0]
        plan_json = planned.plan.to_json()
        chosen_by = {s: ("participant" if authority == "manual" or (authority == "semi" and s in picks)
                         else "training" if authority == TRAINING else "co-leader") for s in self.task.subtasks}
        screen = (t_ms - data["phase_ms"]) / 1000 if authority in ("manual", "semi") else None

        def change() -> None:
            data.update(phase="dispatch", plan=plan_json, executed=[], chosen_by=chosen_by, dispatch_ms=t_ms,
                        screen_s=screen, solver_s=planned.wall_s, subject_share=planned.subject_share,
                        autonomous_share=reference, iterations=len(planned.makespans),
                        planned_makespan_s=planned.plan.makespan - t_ms / 1000, first_plan=plan_json)
        run.record(CO_LEADER, "schedule", t_ms, change,
                   decision={"authority": authority, **planned.to_json(), "screen_s": screen,
                             "deadline_s": self.params.deadline_s * self.params.time_scale,
                             "chosen_by": chosen_by, "picks": dict(picks), "autonomous_share": reference,
                             "plan": plan_json})
        run.load()

    # -- the adapter ----------------------------------------------------------------------------

    def begin(self, play: TrialPlay) -> tuple[bool, list[dict[str, Any]]]:
        t = self._t(play)
        authority = self._authority(play)
        measured = None if authority == TRAINING else training_durations(play.earlier())
        problem = kitting_problem(self.task, measured)
        data: dict[str, Any] = {
            "authority": authority, "problem": problem.to_json(), "measured": measured is not None,
            "phase": "allocate", "phase_ms": t, "plan": None, "executed": [], "runs": {}, "chosen_by": None,
            "events": 0, "resequences": 0, "resequence_s": 0.0, "draws": 0, "done": False, "said": None,
        }
        run = _Run(play, data)
        if authority in ("autonomous", TRAINING):
            self._schedule(run, {}, t)
        self._run_until(run, t)
        run.commit()
        return False, [self._event_json(r) for r in run.rows]

    def apply(self, play: TrialPlay, event: TaskEvent) -> tuple[bool, dict[str, Any]]:
        run, t = self._open(play, event)
        data = run.data
        if isinstance(event, AllocateEvent):
            if data["phase"] != "allocate":
                raise EventConflict("the allocation is made: nothing to allocate now")
            self._check_assignment(data["authority"], event.assignment)
            run.record(HUMAN, "allocate", t, lambda: None, details={"assignment": dict(event.assignment)})
            self._schedule(run, dict(event.assignment), t)
        elif isinstance(event, (BeginSubtaskEvent, ManipulateEvent, EndSubtaskEvent)):
            if data["phase"] != "dispatch":
                raise EventConflict("allocate the subtasks first")
            if event.subtask not in self.task.subtasks:
                raise EventInvalid(f"unknown subtask {event.subtask!r}")
            if isinstance(event, BeginSubtaskEvent):
                self._participant_begins(run, event.subtask, t)
            elif isinstance(event, ManipulateEvent):
                self._manipulate(run, event.subtask, event.what, t)
            else:
                self._participant_ends(run, event.subtask, t)
        if not isinstance(event, ManipulateEvent):
            data["events"] += 1
        return self._close(run, t)

    def _participant_begins(self, run: _Run, s: str, t: int) -> None:
        if self._agent(run, s) != SUBJECT:
            raise EventConflict(f"{s} is the {self._agent(run, s)}'s, not yours")
        if s in run.data["runs"]:
            raise EventConflict(f"{s} is already begun")
        current = self._running(run, SUBJECT)
        if current is not None:
            raise EventConflict(f"finish {current} first")
        mine = self._next_of(run, SUBJECT)
        on, lb, _ = self._window(run, start_point(s))
        if s != mine or not on or lb > t + 1:
            raise EventConflict(f"{s} is not due yet" + (f": {mine} comes first" if s != mine else ""))
        self._begin(run, SUBJECT, s, t)

    def _manipulate(self, run: _Run, s: str, what: str, t: int) -> None:
        record = run.data["runs"].get(s)
        if record is None or record["agent"] != SUBJECT or record["end_ms"] is not None:
            raise EventConflict(f"{s} is not your subtask under way")
        refusal = manipulation_refusal(self.task.manipulations(s), record["done"], what)
        if refusal is not None:
            if refusal.invalid:
                raise EventInvalid(str(refusal))
            raise EventConflict(str(refusal))
        run.record(HUMAN, f"manipulate:{s}:{what}", t, lambda: record["done"].append(what),
                   details={"what": what})

    def _participant_ends(self, run: _Run, s: str, t: int) -> None:
        record = run.data["runs"].get(s)
        if record is None or record["agent"] != SUBJECT or record["end_ms"] is not None:
            raise EventConflict(f"{s} is not your subtask under way")
        if not manipulations_done(self.task.manipulations(s), record["done"]):
            left = [m for m in self.task.manipulations(s) if m not in record["done"]]
            raise EventConflict(f"{s} is not finished: {', '.join(left)} left")
        self._end(run, s, t)

    # -- what the page sees ---------------------------------------------------------------------

    def task_view(self) -> dict[str, Any]:
        p = self.params
        stations = [{"name": st.name, "label": st.label, "kind": "fetch",
                     "kits": [k.name for k in p.kits if k.station == st.name], "x": st.x, "y": st.y}
                    for st in p.stations]
        stations += [{"name": "build_subject", "label": "Your build station", "kind": "build", "builder": SUBJECT,
                      "x": 0.3, "y": 0.8},
                     {"name": "build_assistant", "label": f"{p.assistant_label}'s build station", "kind": "build",
                      "builder": ASSISTANT, "x": 0.7, "y": 0.8}]
        return {
            "type": self.task.task_id,
            "time_scale": p.time_scale,
            "stations": stations,
            "kits": [{"name": k.name, "label": k.label, "station": k.station,
                      "parts": [x.model_dump() for x in k.parts], "pieces": [x.model_dump() for x in k.pieces]}
                     for k in p.kits],
            "agents": [{"name": SUBJECT, "label": "You"}, {"name": CO_LEADER, "label": p.co_leader_label},
                       {"name": ASSISTANT, "label": p.assistant_label}],
            "manipulations": {k.name: {"fetch": list(self.task.manipulations(f"{k.name}.fetch")),
                                       "build": list(self.task.manipulations(f"{k.name}.build"))} for k in p.kits},
        }

    def _status(self, run: _Run, s: str, now: int) -> str:
        r = run.data["runs"].get(s)
        if r is not None:
            return "running" if r["end_ms"] is None else "done"
        if self._agent(run, s) == SUBJECT and self._running(run, SUBJECT) is None and self._next_of(run, SUBJECT) == s:
            on, lb, _ = self._window(run, start_point(s))
            if on and lb <= now + 1:
                return "due"
        return "waiting"

    def _positions(self, run: _Run) -> dict[str, str]:
        runs = run.data["runs"]
        builder_station = {SUBJECT: "build_subject", ASSISTANT: "build_assistant"}
        out = {SUBJECT: "build_subject", CO_LEADER: self.params.stations[0].name, ASSISTANT: "build_assistant"}
        for s, r in sorted(runs.items(), key=lambda x: x[1]["begin_ms"]):
            agent = r["agent"]
            build_at = builder_station.get(self._agent(run, s.replace(".fetch", ".build")), "build_subject")
            if kind_of(s) == "build":
                out[agent] = builder_station[agent]
            elif r["end_ms"] is not None or "carry" in r["done"]:
                out[agent] = build_at
            elif agent != SUBJECT or "walk" in r["done"]:
                out[agent] = self.task.station_of(s) or out[agent]
        return out

    def _message(self, run: _Run, now: int, mine: dict[str, Any]) -> str:
        data = run.data
        if data["phase"] == "allocate":
            return ("Please assign every subtask to one of us." if data["authority"] == "manual"
                    else "Please pick the subtasks you will do; I will allocate the rest.")
        if data["phase"] == "over":
            return "All kits are built. Thank you!"
        said = data.get("said")
        if said and now - said["t_ms"] < 3000:
            return str(said["text"])

        def what(s: str) -> str:
            return f"{kind_of(s)} {self.task.kit(s).label}"
        if mine["current"] is not None:
            return f"Carry on with {what(mine['current'])}."
        nxt = mine["next"]
        if nxt is None:
            return "You are done: the team is finishing the rest."
        if mine["due"]:
            return f"Please {what(nxt)} now."
        if mine["next_due_ms"] is not None:
            return f"Next, please {what(nxt)} in about {max(0, round((mine['next_due_ms'] - now) / 1000))} s."
        return f"Next, please {what(nxt)} when I tell you."

    def trial_view(self, play: TrialPlay, *, active: bool) -> dict[str, Any]:
        """The trial as of now: the timeline is projected to now without storing anything."""
        authority = self._authority(play)
        if not active or play.state is None:
            return {"authority": authority}
        t = self._t(play)
        run = _Run(play, copy.deepcopy(play.state))
        self._run_until(run, t)
        data = run.data
        problem = _problem(run.problem_text)
        expected = {s: {a: round(float(problem.expected[problem.agent_index[a], j]), 1)
                        for a in AGENTS if math.isfinite(problem.expected[problem.agent_index[a], j])}
                    for j, s in enumerate(problem.subtasks)}
        subtasks = []
        mine: dict[str, Any] = {"current": None, "done": [], "next": None, "next_due_ms": None, "due": False}
        if run.plan is not None:
            plan = run.plan
            for j, s in enumerate(problem.subtasks):
                r = data["runs"].get(s)
                agent = plan.agent_of[j]
                subtasks.append({
                    "subtask": s, "kit": s.partition(".")[0], "kind": kind_of(s), "agent": agent,
                    "station": self.task.station_of(s) or ("build_subject" if agent == SUBJECT else "build_assistant"),
                    "status": self._status(run, s, t),
                    "scheduled_begin_ms": _ms(plan.start[j]), "scheduled_end_ms": _ms(plan.finish[j]),
                    "begin_ms": r and r["begin_ms"], "end_ms": r and r["end_ms"]})
            current = self._running(run, SUBJECT)
            nxt = None if current is not None else self._next_of(run, SUBJECT)
            mine["current"] = current
            mine["done"] = list(data["runs"][current]["done"]) if current else []
            mine["next"] = nxt if current is None else self._next_of(run, SUBJECT)
            if mine["next"] is not None:
                on, lb, _ = self._window(run, start_point(mine["next"]))
                j = problem.subtask_index[mine["next"]]
                mine["next_due_ms"] = max(int(math.ceil(lb)), t) if on else _ms(plan.start[j])
                mine["due"] = current is None and on and lb <= t + 1
        due = self._due(run)
        page_due = [d for d in (due and due[0], mine["next_due_ms"] if not mine["due"] else None)
                    if d is not None and d > t]
        view = {
            "phase": data["phase"],
            "authority": authority,
            "now_ms": t,
            "step_index": data["events"],
            "next_due_ms": min(page_due) if page_due else None,
            "expected_s": expected,
            "allocation": dict(zip(problem.subtasks, run.plan.agent_of)) if run.plan is not None else None,
            "chosen_by": data["chosen_by"],
            "subtasks": subtasks,
            "mine": {k: v for k, v in mine.items() if k != "due"},
            "positions": self._positions(run) if run.plan is not None else
            {SUBJECT: "build_subject", CO_LEADER: self.params.stations[0].name, ASSISTANT: "build_assistant"},
            "resequences": data["resequences"],
        }
        view["message"] = self._message(run, t, mine)
        return view

    # -- measures -------------------------------------------------------------------------------

    def measures(self, play: TrialPlay) -> dict[str, Any]:
        data = play.state or {"runs": {}}
        m = trial_measures(data)
        runs = data.get("runs", {})
        return {
            "status": "succeeded" if data.get("done") else "failed",
            "reward": None,
            "human_moves": sum(1 for r in runs.values() if r["agent"] == SUBJECT and r["end_ms"] is not None),
            "robot_moves": sum(1 for r in runs.values() if r["agent"] != SUBJECT and r["end_ms"] is not None),
            "path_length": play.next_step,
            **m,
        }

    def outcome(self, measures: Mapping[str, Any]) -> dict[str, Any]:
        """What the page shows after a trial: its assembly time and the participant's idle time."""
        return {"assembly_s": measures.get("assembly_s"), "idle_s": measures.get("idle_s")}
