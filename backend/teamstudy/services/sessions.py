"""Participant sessions: create, start trials, apply the human's move and the robot's reply.

Every function that changes data commits before it returns, so the caller answers only once the
move is stored. A session row is locked for the duration (``FOR UPDATE`` on PostgreSQL; SQLite
transactions begin IMMEDIATE), and (session, trial, step) is unique, so a retried request is never
applied twice.
"""

from __future__ import annotations

import secrets
import time
import uuid
from typing import Any

import numpy as np
from sqlalchemy import func, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from teamstudy.agents.tasc.goal_inference import uniform_belief
from teamstudy.db.models import ConfigSnapshot, Step, StudySession, Trial, utcnow
from teamstudy.services.catalog import StudyCatalog, snapshot_of
from teamstudy.services.errors import Conflict, InvalidRequest, NotFound
from teamstudy.services.session_view import session_view
from teamstudy.study.runtime import StudyRuntime
from teamstudy.tasks.gridworld.rules import GridTrial, StepOutcome, count_counter_moves

__all__ = ["apply_human_action", "create_session", "get_session_view", "start_trial"]


def _now_ms() -> int:
    return time.time_ns() // 1_000_000


def _trial_plan(runtime: StudyRuntime, order: list[str], seed: int) -> list[tuple[str, str]]:
    """(condition, goal) per trial: every goal once per condition, shuffled per condition."""
    rng = np.random.default_rng(seed)
    goals = list(runtime.task.goal_names)
    plan = []
    for condition in order:
        if runtime.config.trials.goal_order == "random":
            sequence = [goals[i] for i in rng.permutation(len(goals))]
        else:
            sequence = list(goals)
        plan.extend((condition, g) for g in sequence)
    return plan


def create_session(
    db: Session,
    catalog: StudyCatalog,
    study_id: str,
    *,
    condition: str | None = None,
    participant_id: str | None = None,
    simulated: bool = False,
    entry_params: dict[str, str] | None = None,
    seed: int | None = None,
) -> dict[str, Any]:
    """Start a participant's session; the configuration is snapshotted now, by hash.

    Until the study manager assigns conditions, ``condition`` picks one (404-free: an unknown name
    is a 422); without it the conditions are used in turn. Within-subjects sessions play every
    condition, starting from the picked one.
    """
    study = catalog.studies.get(study_id)
    if study is None:
        raise NotFound(f"no study {study_id!r}")
    names = [c.name for c in study.conditions]
    if condition is None:
        started = db.scalar(select(func.count()).where(StudySession.study_id == study_id)) or 0
        first = names[started % len(names)]
    elif condition in names:
        first = condition
    else:
        raise InvalidRequest(f"unknown condition {condition!r}; this study has {', '.join(names)}")
    if study.design == "between":
        order = [first]
    else:
        k = names.index(first)
        order = names[k:] + names[:k]
    digest = catalog.hashes[study_id]
    runtime = catalog.runtime_for_loaded(study_id)
    seed = secrets.randbits(48) if seed is None else int(seed)
    if db.get(ConfigSnapshot, digest) is None:
        db.add(ConfigSnapshot(hash=digest, study_id=study_id, config=snapshot_of(study)))
        db.flush()
    session_id = str(uuid.uuid4())
    db.add(
        StudySession(
            id=session_id,
            study_id=study_id,
            participant_id=participant_id or f"anon-{uuid.uuid4().hex[:12]}",
            config_hash=digest,
            simulated=simulated,
            condition_order=order,
            seed=seed,
            completion_code=secrets.token_hex(4).upper(),
            entry_params=entry_params or {},
        )
    )
    db.flush()
    for index, (cond, goal) in enumerate(_trial_plan(runtime, order, seed)):
        db.add(Trial(session_id=session_id, trial_index=index, condition=cond, goal=goal))
    try:
        db.commit()
    except IntegrityError:
        # Another request stored the same snapshot first; it is identical, so retry without it.
        db.rollback()
        return create_session(
            db, catalog, study_id, condition=first, participant_id=participant_id,
            simulated=simulated, entry_params=entry_params, seed=seed,
        )
    return get_session_view(db, catalog, session_id)


def _load(db: Session, session_id: str, *, lock: bool) -> StudySession:
    session = db.get(StudySession, session_id, with_for_update=lock)
    if session is None:
        raise NotFound(f"no session {session_id!r}")
    return session


def _trial(db: Session, session: StudySession, index: int) -> Trial | None:
    return db.scalar(
        select(Trial).where(Trial.session_id == session.id, Trial.trial_index == index)
    )


def _trial_count(db: Session, session: StudySession) -> int:
    return db.scalar(select(func.count()).where(Trial.session_id == session.id)) or 0


def get_session_view(db: Session, catalog: StudyCatalog, session_id: str) -> dict[str, Any]:
    session = _load(db, session_id, lock=False)
    runtime = catalog.runtime_for(db, session.config_hash)
    return session_view(db, session, runtime)


def _grid_state(trial: Trial) -> GridTrial:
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


def _store_grid_state(trial: Trial, state: GridTrial) -> None:
    trial.task_state = {
        "x": state.position[0],
        "y": state.position[1],
        "next_actor": state.next_actor,
        "moves": state.moves,
        "reward": state.reward,
        "terminated": state.terminated,
        "truncated": state.truncated,
    }


def _record(db: Session, trial: Trial, outcome: StepOutcome, decision: dict[str, Any] | None) -> None:
    db.add(
        Step(
            session_id=trial.session_id,
            trial_index=trial.trial_index,
            step_index=trial.next_step,
            actor=outcome.actor,
            state_before={"x": outcome.before[0], "y": outcome.before[1]},
            action=outcome.action,
            state_after={"x": outcome.after[0], "y": outcome.after[1]},
            reward=outcome.reward,
            t_ms=_now_ms() - (trial.started_ms or 0),
            decision=decision,
        )
    )
    trial.next_step += 1


def _robot_move(
    db: Session, runtime: StudyRuntime, trial: Trial, state: GridTrial
) -> tuple[GridTrial, StepOutcome]:
    agent = runtime.agents[trial.condition]
    goal_r = runtime.task.goal_names.index(trial.goal) if runtime.config.agent.robot_knows_goal else None
    decision = agent.decide(state.position, np.array(trial.belief), robot_goal=goal_r)
    state, outcome = state.step(runtime.task.spec, "robot", decision.chosen)
    _record(db, trial, outcome, decision.to_json())
    return state, outcome


def _finish_trial(db: Session, session: StudySession, trial: Trial, state: GridTrial, count: int) -> None:
    db.flush()
    steps = db.execute(
        select(Step.actor, Step.action)
        .where(Step.session_id == session.id, Step.trial_index == trial.trial_index)
        .order_by(Step.step_index)
    ).all()
    moves = [(a, b) for a, b in steps]
    trial.status = "succeeded" if state.terminated else "failed"
    trial.ended_at = utcnow()
    trial.reward = state.reward
    trial.path_length = state.moves
    trial.human_moves = sum(1 for a, _ in moves if a == "human")
    trial.robot_moves = sum(1 for a, _ in moves if a == "robot")
    trial.counter_moves = count_counter_moves(moves)  # type: ignore[arg-type]
    trial.task_time_ms = _now_ms() - (trial.started_ms or 0)
    session.current_trial = trial.trial_index + 1
    if session.current_trial >= count:
        session.status = "completed"
        session.finished_at = utcnow()


def _commit_or_conflict(db: Session, catalog: StudyCatalog, session_id: str, message: str) -> None:
    try:
        db.commit()
    except IntegrityError:
        db.rollback()
        raise Conflict(message, get_session_view(db, catalog, session_id)) from None


def start_trial(db: Session, catalog: StudyCatalog, session_id: str, trial_index: int) -> dict[str, Any]:
    """Begin trial ``trial_index`` (the robot makes its first move if it moves first).

    Idempotent: starting the trial that is already running returns the current state.
    """
    session = _load(db, session_id, lock=True)
    runtime = catalog.runtime_for(db, session.config_hash)
    if session.status == "completed":
        raise Conflict("this session is complete", session_view(db, session, runtime))
    if trial_index != session.current_trial:
        raise Conflict(
            f"trial {trial_index} cannot start now: the current trial is {session.current_trial}",
            session_view(db, session, runtime),
        )
    trial = _trial(db, session, trial_index)
    assert trial is not None
    if trial.status != "pending":
        db.rollback()
        return get_session_view(db, catalog, session_id)
    state = GridTrial.begin(runtime.task.spec, trial.goal)
    trial.status = "active"
    trial.started_ms = _now_ms()
    trial.started_at = utcnow()
    n_goals = len(runtime.task.goal_names)
    if runtime.config.agent.robot_knows_goal:
        belief = np.zeros(n_goals)
        belief[runtime.task.goal_names.index(trial.goal)] = 1.0
    else:
        belief = uniform_belief(n_goals)
    trial.belief = belief.tolist()
    events = []
    if state.next_actor == "robot":
        state, outcome = _robot_move(db, runtime, trial, state)
        events.append(outcome)
    _store_grid_state(trial, state)
    if state.done:
        _finish_trial(db, session, trial, state, _trial_count(db, session))
    _commit_or_conflict(db, catalog, session_id, "this trial was started by another request")
    return {**get_session_view(db, catalog, session_id), "events": [_event(e) for e in events]}


def _event(outcome: StepOutcome) -> dict[str, Any]:
    return {
        "actor": outcome.actor,
        "action": outcome.action,
        "from": {"x": outcome.before[0], "y": outcome.before[1]},
        "to": {"x": outcome.after[0], "y": outcome.after[1]},
    }


def apply_human_action(
    db: Session, catalog: StudyCatalog, session_id: str, *, step_index: int, action: str
) -> dict[str, Any]:
    """Validate and apply the participant's move, then the robot's reply; commit; return the state.

    Raises
    ------
    NotFound
        Unknown session.
    Conflict
        ``step_index`` is not the next step (a retry or a stale page), no trial is running, or it
        is not the participant's turn. The current state comes with it.
    InvalidRequest
        An unknown or illegal action. Nothing changes.
    """
    session = _load(db, session_id, lock=True)
    runtime = catalog.runtime_for(db, session.config_hash)

    def conflict(message: str) -> Conflict:
        return Conflict(message, session_view(db, session, runtime))

    if session.status == "completed":
        raise conflict("this session is complete")
    trial = _trial(db, session, session.current_trial)
    assert trial is not None
    if trial.status != "active":
        raise conflict(f"trial {trial.trial_index} has not started")
    if step_index != trial.next_step:
        raise conflict(f"expected step {trial.next_step}, got {step_index}")
    state = _grid_state(trial)
    if state.next_actor != "human":
        raise conflict("it is the robot's turn")
    if action not in runtime.task.spec.actions:
        known = ", ".join(runtime.task.spec.actions)
        raise InvalidRequest(f"unknown action {action!r}; this task's actions are {known}")
    if action not in runtime.task.legal_actions(state.position):
        raise InvalidRequest(
            f"{action} from ({state.position[0]}, {state.position[1]}) leaves the grid or enters "
            "an obstacle"
        )
    before = state.position
    state, outcome = state.step(runtime.task.spec, "human", action)
    _record(db, trial, outcome, None)
    events = [outcome]
    if not runtime.config.agent.robot_knows_goal:
        agent = runtime.agents[trial.condition]
        trial.belief = agent.update_belief(before, state.position, np.array(trial.belief)).tolist()
    if not state.done:
        state, robot_outcome = _robot_move(db, runtime, trial, state)
        events.append(robot_outcome)
    _store_grid_state(trial, state)
    if state.done:
        _finish_trial(db, session, trial, state, _trial_count(db, session))
    _commit_or_conflict(db, catalog, session_id, f"step {step_index} was already applied")
    return {**get_session_view(db, catalog, session_id), "events": [_event(e) for e in events]}
