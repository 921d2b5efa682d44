"""The assembly task's teammate protocol: what it tells its robot at each update, and what the
robot answers. A teammate package (agents/) may import this module, and no other of the task's:
it is what the task publishes for teammates.

The play adapter asks the teammate (tasks/assembly/play.py, ``AssemblyTeammate.decide``) whenever
the robot is free and something changed: a begin or an end of either agent, a command, a time the
teammate asked to be asked again at, or the participant's activity passing its upper bound (the
robot re-plans from the current time).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from teamstudy.tasks.assembly.plan import AssemblyPlan
from teamstudy.tasks.assembly.rules import Executed, begin_refusal, may_begin

__all__ = ["AssemblyTeammate", "Command", "RobotChoice", "Situation"]


@dataclass(frozen=True)
class Command:
    """The participant's "Robot, bring me the ..." (explicit teaming): the bag, and when (ms since
    the trial's start)."""

    bag: str
    t_ms: int


@dataclass(frozen=True)
class Situation:
    """The trial as the robot knows it at ``now_ms`` (ms since the trial's start).

    ``executed`` holds every activity begun so far, in the order they began, with its end (None
    while under way); ``commands`` every command given so far, in order.
    """

    plan: AssemblyPlan
    executed: tuple[Executed, ...]
    commands: tuple[Command, ...]
    now_ms: int

    def robot_options(self) -> list[str]:
        """The activities the robot may begin now under the task's rules."""
        return may_begin(self.plan.spec, self.plan.goal, self.executed, "robot")

    def refusal(self, agent: str, activity: str) -> str | None:
        """Why ``agent`` may not begin ``activity`` now, or None (see rules.begin_refusal)."""
        return begin_refusal(self.plan.spec, self.plan.goal, self.executed, agent, activity)


@dataclass(frozen=True)
class RobotChoice:
    """The robot's answer.

    ``activity``: what it begins (a ``fetch:<bag>``), or None for nothing; ``begin_ms``: when
    (ms since the trial's start, at least now; None: now). A begin in the future is kept until it
    falls due and dropped if an update comes first (the robot is asked again then: nothing is
    bound before it must be). ``ask_again_ms``: when to ask again if nothing changes meanwhile
    (None: at the next update). ``explanation``: JSON kept with the robot's row (Chaski's: the
    candidates and each one's bound on the human's idle time, and the choice).
    """

    activity: str | None = None
    begin_ms: int | None = None
    ask_again_ms: int | None = None
    explanation: Mapping[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"activity": self.activity, "begin_ms": self.begin_ms, "ask_again_ms": self.ask_again_ms,
                "explanation": dict(self.explanation)}


class AssemblyTeammate(Protocol):
    """What the assembly task asks of its robot.

    ``takes_commands``: the participant may command it ("Robot, bring me the ..."; the page shows
    the buttons). ``decide`` is called whenever the robot is free and something changed (see
    Situation); it answers with the activity the robot begins (or none), when, when to ask
    again, and an explanation. A choice the rules refuse when it falls due is dropped and the
    robot asked again.
    """

    takes_commands: bool

    def decide(self, situation: Situation) -> RobotChoice: ...
