"""Playing the navigation task: turn-based moves, the robot's reply, the trial's measures."""

from __future__ import annotations

from typing import Any

import numpy as np
from sqlalchemy import func, select
from sqlalchemy.orm import Session

from teamstudy.db.models import Prediction, Step, Trial
from teamstudy.core.clock import now_ms
from teamstudy.services.errors import InvalidRequest
from teamstudy.services.step_log import record_step
from teamstudy.study.runtime import StudyRuntime
from teamstudy.tasks.gridworld.rules import GridTrial, StepOutcome, count_counter_moves

__all__ = ["awaiting_prediction", "begin", "human_move", "measures", "predict"]


def _load(trial: Trial) -> GridTrial:
    data = trial.task_state or {}
    return GridTrial(
        goal=trial.goal,
        position=(int(data["x"]), int(data["y"])),
        next_actor=data["next_actor"],
        moves=int(data["moves"]),
        reward=float(data["reward"]),
        terminated=bool(data["terminated"]),
        truncated=bool(data["truncated"]),
    )


def _store(trial: Trial, state: GridTrial, awaiting_prediction: int | None = None) -> None:
    trial.task_state = {
        "awaiting_prediction": awaiting_prediction,
        "x": state.position[0],
        "y": state.position[1],
        "next_actor": state.next_actor,
        "moves": state.moves,
        "reward": state.reward,
        "terminated": state.terminated,
        "truncated": state.truncated,
    }


def _cell(c: tuple[int, int]) -> dict[str, int]:
    return {"x": c[0], "y": c[1]}


def _record(db: Session, trial: Trial, outcome: StepOutcome, decision: dict[str, Any] | None) -> None:
    record_step(db, trial, actor=outcome.actor, before=_cell(outcome.before), action=outcome.action,
                after=_cell(outcome.after), reward=outcome.reward, decision=decision)
    trial.next_step += 1


def _event(outcome: StepOutcome) -> dict[str, Any]:
    return {"actor": outcome.actor, "action": outcome.action,
            "from": _cell(outcome.before), "to": _cell(outcome.after)}


def _robot_move(db: Session, runtime: StudyRuntime, trial: Trial, state: GridTrial) -> tuple[GridTrial, StepOutcome]:
    agent = runtime.agents[trial.condition]
    told = runtime.task.goal_names.index(trial.goal) if runtime.config.agent.robot_knows_goal else None
    decision = agent.decide(state.position, np.array(trial.belief), robot_goal=told)
    state, outcome = state.step(runtime.task.spec, "robot", decision.chosen)  # type: ignore[arg-type]
    _record(db, trial, outcome, decision.to_json())
    return state, outcome


def _awaiting(runtime: StudyRuntime, trial: Trial, state: GridTrial, robot_moved: bool) -> int | None:
    """Nav 2: after each robot move (while the trial goes on) the participant predicts its goal."""
    if runtime.config.predict_robot_goal and robot_moved and not state.done:
        return trial.next_step - 1
    return None


def begin(db: Session, runtime: StudyRuntime, trial: Trial) -> tuple[bool, list[dict[str, Any]]]:
    """Start a trial (the robot moves first if it is the first mover); returns (done, events)."""
    state = GridTrial.begin(runtime.task.spec, trial.goal)  # type: ignore[arg-type]
    events = []
    if state.next_actor == "robot":
        state, outcome = _robot_move(db, runtime, trial, state)
        events.append(_event(outcome))
    _store(trial, state, _awaiting(runtime, trial, state, bool(events)))
    return state.done, events


def awaiting_prediction(trial: Trial) -> int | None:
    return (trial.task_state or {}).get("awaiting_prediction")


def human_move(
    db: Session, runtime: StudyRuntime, trial: Trial, step_index: int, action: str,
    conflict: Any,
) -> tuple[bool, list[dict[str, Any]]]:
    """Validate and apply the participant's move, then the robot's reply; returns (done, events)."""
    if step_index != trial.next_step:
        raise conflict(f"expected step {trial.next_step}, got {step_index}")
    state = _load(trial)
    if state.next_actor != "human":
        raise conflict("it is the robot's turn")
    if awaiting_prediction(trial) is not None:
        raise conflict("first say which goal you think the robot is heading to")
    spec = runtime.task.spec
    if action not in spec.actions:  # type: ignore[union-attr]
        known = ", ".join(spec.actions)  # type: ignore[union-attr]
        raise InvalidRequest(f"unknown action {action!r}; this task's actions are {known}")
    if action not in runtime.task.legal_actions(state.position):  # type: ignore[arg-type]
        raise InvalidRequest(
            f"{action} from ({state.position[0]}, {state.position[1]}) leaves the grid or enters "
            "an obstacle"
        )
    before = state.position
    state, outcome = state.step(spec, "human", action)  # type: ignore[arg-type]
    _record(db, trial, outcome, None)
    events = [_event(outcome)]
    if not runtime.config.agent.robot_knows_goal:
        agent = runtime.agents[trial.condition]
        trial.belief = agent.update_belief(before, state.position, np.array(trial.belief)).tolist()
    robot_moved = False
    if not state.done:
        state, robot_outcome = _robot_move(db, runtime, trial, state)
        events.append(_event(robot_outcome))
        robot_moved = True
    _store(trial, state, _awaiting(runtime, trial, state, robot_moved))
    return state.done, events


def predict(
    db: Session, runtime: StudyRuntime, trial: Trial, *, step_index: int, goal: str, confidence: int,
    conflict: Any,
) -> None:
    """Record the participant's prediction of the robot's goal after the robot's move ``step_index``."""
    waiting = awaiting_prediction(trial)
    if waiting is None:
        raise conflict("no prediction is asked for now")
    if step_index != waiting:
        raise conflict(f"the prediction asked for is about the robot's move at step {waiting}")
    if goal not in runtime.task.goal_names:
        raise InvalidRequest(f"unknown goal {goal!r}; the goals are {', '.join(runtime.task.goal_names)}")
    if not 1 <= confidence <= 5:
        raise InvalidRequest("confidence must be 1 (not at all) to 5 (very)")
    robot_moves = db.scalar(
        select(func.count()).where(Step.session_id == trial.session_id, Step.trial_index == trial.trial_index,
                                   Step.actor == "robot", Step.step_index <= step_index)
    ) or 0
    db.add(Prediction(session_id=trial.session_id, trial_index=trial.trial_index, step_index=step_index,
                      robot_move=int(robot_moves), goal=goal, confidence=confidence,
                      correct=goal == trial.goal, t_ms=now_ms() - (trial.started_ms or 0)))
    trial.task_state = {**(trial.task_state or {}), "awaiting_prediction": None}


def measures(db: Session, trial: Trial) -> None:
    """Fill in a finished trial's measures from its state and its steps."""
    state = _load(trial)
    db.flush()
    moves = [
        (a, b) for a, b in db.execute(
            select(Step.actor, Step.action)
            .where(Step.session_id == trial.session_id, Step.trial_index == trial.trial_index)
            .order_by(Step.step_index)
        ).all()
    ]
    trial.status = "succeeded" if state.terminated else "failed"
    trial.reward = state.reward
    trial.path_length = state.moves
    trial.human_moves = sum(1 for a, _ in moves if a == "human")
    trial.robot_moves = sum(1 for a, _ in moves if a == "robot")
    trial.counter_moves = count_counter_moves(moves)  # type: ignore[arg-type]

