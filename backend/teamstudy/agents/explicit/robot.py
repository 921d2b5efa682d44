"""The explicit-command robot (the paper's Explicit Teaming group): "The robot began each activity
immediately after receiving the command, and did not perform any activities outside of those
commanded by the person."
"""

from __future__ import annotations

from teamstudy.tasks.assembly.teammate import RobotChoice, Situation

__all__ = ["ExplicitRobot"]


class ExplicitRobot:
    """Fetches the bag of the latest command, at once, if it has not fetched it yet; nothing else.

    Notes
    -----
    O(commands + executed) per decision.
    """

    takes_commands = True

    def decide(self, situation: Situation) -> RobotChoice:
        if not situation.commands:
            return RobotChoice(explanation={"rule": "no command yet"})
        command = situation.commands[-1]
        activity = f"fetch:{command.bag}"
        begun = any(e.agent == "robot" and e.activity == activity for e in situation.executed)
        if begun or situation.refusal("robot", activity) is not None:
            return RobotChoice(explanation={"rule": "the last command is served", "command": command.bag})
        return RobotChoice(activity=activity, begin_ms=situation.now_ms,
                           explanation={"rule": "commanded", "command": command.bag,
                                        "commanded_at_ms": command.t_ms})
