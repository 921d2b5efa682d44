"""What a participant's page is shown: the task, the car, whose turn, the legal moves.

The condition and the robot's weights are never included (participants are blind to condition).
"""

from __future__ import annotations

from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.db.models import StudySession, Trial
from teamstudy.study.runtime import StudyRuntime
from teamstudy.tasks.gridworld.rules import apply_move

__all__ = ["session_view"]


def _cell(c: tuple[int, int]) -> dict[str, int]:
    return {"x": c[0], "y": c[1]}


def _outcome(trial: Trial) -> dict[str, Any]:
    return {
        "index": trial.trial_index,
        "status": trial.status,
        "reward": trial.reward,
        "moves": trial.path_length,
    }


def session_view(db: Session, session: StudySession, runtime: StudyRuntime) -> dict[str, Any]:
    trials = db.scalars(
        select(Trial).where(Trial.session_id == session.id).order_by(Trial.trial_index)
    ).all()
    spec = runtime.task.spec
    knows_goal = runtime.config.task.participant_knows_goal
    view: dict[str, Any] = {
        "session_id": session.id,
        "study_id": session.study_id,
        "trial_count": len(trials),
        "task": {
            "type": runtime.config.task.type,
            "width": spec.width,
            "height": spec.height,
            "start": _cell(spec.start),
            "goals": [{"name": n, **_cell(c)} for n, c in spec.goals],
            "obstacles": [_cell(c) for c in sorted(spec.obstacles)],
            "participant_knows_goal": knows_goal,
            "step_cap": spec.step_cap,
        },
        "previous_trial": None,
        "trial": None,
    }
    current = session.current_trial
    if current > 0:
        view["previous_trial"] = _outcome(trials[current - 1])
    if session.status == "completed" or current >= len(trials):
        view["status"] = "completed"
        view["completion_code"] = session.completion_code
        return view
    trial = trials[current]
    info: dict[str, Any] = {
        "index": trial.trial_index,
        "number": trial.trial_index + 1,
        "status": trial.status,
        "goal": trial.goal if knows_goal else None,
        "step_index": trial.next_step,
    }
    if trial.status == "active" and trial.task_state:
        state = trial.task_state
        position = (int(state["x"]), int(state["y"]))
        your_turn = state["next_actor"] == "human"
        info.update(
            position=_cell(position),
            next_actor=state["next_actor"],
            moves=state["moves"],
            reward=state["reward"],
            legal_moves=[
                {"action": a, **_cell(apply_move(position, a))}
                for a in runtime.task.legal_actions(position)
            ]
            if your_turn
            else [],
        )
    view["status"] = "playing" if trial.status == "active" else "ready"
    view["trial"] = info
    return view
