"""The Chaski teammate of the assembly task: at every update the planning layer's executive
(planning/chaski.py) decides which activity the robot begins now, if any, preferring the choice
that minimizes its lower bound on the human's idle time (the bound is defined in
planning/completion_search.py and in the data dictionary).

The teammate keeps nothing between decisions but the compiled plan: the executive rebuilds the
partial execution from the plan and the events on every call, so any server process can decide
for any session. Times: the task gives ms since the trial's start; the plan is in seconds.
"""

from __future__ import annotations

from typing import Any

from teamstudy.planning.chaski import ChaskiExecutive, compile_executive
from teamstudy.planning.errors import PlanningError
from teamstudy.planning.execution import Event
from teamstudy.tasks.assembly.teammate import RobotChoice, Situation

__all__ = ["ChaskiTeammate"]

#: When the executive cannot decide (a plan the participant has left, which the task's rules
#: allowed), the robot waits this long and is asked again.
RETRY_MS = 1000


class ChaskiTeammate:
    """One condition's Chaski robot.

    Parameters
    ----------
    budget : int
        Completion-search nodes per candidate (planning.chaski.compile_executive): past it, a
        bound is reported as not exact; decisions stay deterministic.
    """

    takes_commands = False

    def __init__(self, budget: int = 300) -> None:
        self.budget = budget
        self._executives: dict[Any, ChaskiExecutive] = {}

    def _executive(self, situation: Situation) -> ChaskiExecutive:
        plan = situation.plan.equal_partners()
        executive = self._executives.get(plan)
        if executive is None:
            executive = self._executives[plan] = compile_executive(plan, quantum=1.0, budget=self.budget)
        return executive

    def decide(self, situation: Situation) -> RobotChoice:
        events: list[Event] = []
        for e in situation.executed:
            events.append(Event(e.begin_ms / 1000, e.agent, e.activity, "begin"))
            if e.end_ms is not None:
                events.append(Event(e.end_ms / 1000, e.agent, e.activity, "end"))
        # In time order; at one instant an end comes before a begin (a bag arrives, then the part
        # that needs it begins).
        events.sort(key=lambda e: (e.t, e.kind != "end"))
        now = situation.now_ms
        try:
            decision = self._executive(situation).decide(events, now / 1000, "robot")
        except PlanningError as exc:
            return RobotChoice(ask_again_ms=now + RETRY_MS,
                               explanation={"teammate": "chaski", "error": str(exc)})
        explanation = {"teammate": "chaski", **decision.to_json()}
        again = decision.next_decision_at
        ask_again_ms = None if again is None else max(now + 1, int(round(again * 1000)))
        if decision.action == "begin" and decision.activity is not None:
            return RobotChoice(activity=decision.activity, begin_ms=now, ask_again_ms=None,
                               explanation=explanation)
        return RobotChoice(ask_again_ms=ask_again_ms, explanation=explanation)
