"""The kitting task's replay frame: the subtask each agent was on before a step, and how many
were done (the state is who-does-what: a status table, tasks/replay.py)."""

from __future__ import annotations

from teamstudy.tasks.replay import ReplayFrame, status_board

__all__ = ["kitting_frame"]


def kitting_frame(frame: ReplayFrame) -> str:
    """The participant's, the co-leader's and the assistant's subtask before the step, as SVG."""
    s, p = frame.state, frame.params
    # A label that names the between_factor's placeholders ("{Co_leader}") is filled in per level
    # on the participant's page; the replay names the role.
    co_leader = str(p.get("co_leader_label", "Co-leader"))
    rows = [("Participant", str(s.get("subject") or "")),
            (co_leader if "{" not in co_leader else "Co-leader", str(s.get("co-leader") or "")),
            (str(p.get("assistant_label", "Assistant")), str(s.get("assistant") or "")),
            ("Subtasks done", str(s.get("done", 0))),
            (f"Step ({frame.actor})", frame.action)]
    return status_board(rows, f"before step: {frame.actor} {frame.action}", width=520)
