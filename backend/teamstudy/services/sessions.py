"""Participant sessions: create, start trials, apply the human's move and the robot's reply.

Every function that changes data commits before it returns, so the caller answers only once the
move is stored. A session row is locked for the duration (``FOR UPDATE`` on PostgreSQL; SQLite
transactions begin IMMEDIATE), and (session, trial, step) is unique, so a retried request is never
applied twice.
"""

from __future__ import annotations

import secrets
import uuid
from typing import Any

import numpy as np
from sqlalchemy import func, select
from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from teamstudy.agents.tasc.goal_inference import uniform_belief
from teamstudy.db.models import ConfigSnapshot, StudySession, Trial, utcnow
from teamstudy.services import gridworld_play, tower_play
from teamstudy.services.catalog import StudyCatalog, snapshot_of
from teamstudy.services.clock import now_ms
from teamstudy.services.errors import Conflict, InvalidRequest, NotFound
from teamstudy.services.session_view import session_view
from teamstudy.study.runtime import StudyRuntime

__all__ = [
    "apply_human_action", "create_session", "drop_block", "get_session_view", "press_block",
    "start_trial",
]


def _trial_plan(runtime: StudyRuntime, order: list[str], seed: int) -> list[tuple[str, str, bool]]:
    """(condition, goal, practice) per trial: practice trials first (first condition, random
    goals), then every goal once per condition, shuffled per condition."""
    rng = np.random.default_rng(seed)
    goals = list(runtime.task.goal_names)
    trials = runtime.config.trials
    plan = [(order[0], goals[int(rng.integers(len(goals)))], True) for _ in range(trials.practice_trials)]
    for condition in order:
        if trials.goal_order == "random":
            sequence = [goals[i] for i in rng.permutation(len(goals))]
        else:
            sequence = list(goals)
        plan.extend((condition, g, False) for g in sequence)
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
    for index, (cond, goal, practice) in enumerate(_trial_plan(runtime, order, seed)):
        db.add(Trial(session_id=session_id, trial_index=index, condition=cond, goal=goal,
                     practice=practice))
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


def _finish_trial(db: Session, session: StudySession, runtime: StudyRuntime, trial: Trial) -> None:
    if runtime.is_tower:
        tower_play.measures(trial)
    else:
        gridworld_play.measures(db, trial)
    trial.ended_at = utcnow()
    trial.task_time_ms = now_ms() - (trial.started_ms or 0)
    session.current_trial = trial.trial_index + 1
    if session.current_trial >= _trial_count(db, session):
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
    trial.status = "active"
    trial.started_ms = now_ms()
    trial.started_at = utcnow()
    n_goals = len(runtime.task.goal_names)
    if runtime.config.agent.robot_knows_goal:
        belief = np.zeros(n_goals)
        belief[runtime.task.goal_names.index(trial.goal)] = 1.0
    else:
        belief = uniform_belief(n_goals)
    trial.belief = belief.tolist()
    events: list[dict[str, Any]] = []
    done = False
    if runtime.is_tower:
        tower_play.begin(trial)
    else:
        done, events = gridworld_play.begin(db, runtime, trial)
    if done:
        _finish_trial(db, session, runtime, trial)
    _commit_or_conflict(db, catalog, session_id, "this trial was started by another request")
    return {**get_session_view(db, catalog, session_id), "events": events}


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
    session, runtime, trial, conflict = _active_trial(db, catalog, session_id)
    if runtime.is_tower:
        raise conflict("this task moves blocks: press and drop them")
    done, events = gridworld_play.human_move(db, runtime, trial, step_index, action, conflict)
    if done:
        _finish_trial(db, session, runtime, trial)
    _commit_or_conflict(db, catalog, session_id, f"step {step_index} was already applied")
    return {**get_session_view(db, catalog, session_id), "events": events}


def _active_trial(db: Session, catalog: StudyCatalog, session_id: str):  # type: ignore[no-untyped-def]
    """Lock the session and return it with its runtime, its running trial and a conflict factory."""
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
    return session, runtime, trial, conflict


def press_block(
    db: Session, catalog: StudyCatalog, session_id: str, *, step_index: int, block: int | None
) -> dict[str, Any]:
    """Tower: a press (or, with no block, the idle timeout) begins a time step; the reply holds the
    robot's planned move, to animate while the participant drags."""
    session, runtime, trial, conflict = _active_trial(db, catalog, session_id)
    if not runtime.is_tower:
        raise conflict("this task has no blocks to press")
    robot = tower_play.press(runtime, trial, step_index, block, conflict)
    _commit_or_conflict(db, catalog, session_id, "this press was already applied")
    return {**get_session_view(db, catalog, session_id), "robot": robot}


def drop_block(
    db: Session, catalog: StudyCatalog, session_id: str, *, step_index: int, block: int | None,
    to: str | None, drag_ms: int | None = None,
) -> dict[str, Any]:
    """Tower: the drop ends the time step; both moves are applied and stored before the reply."""
    session, runtime, trial, conflict = _active_trial(db, catalog, session_id)
    if not runtime.is_tower:
        raise conflict("this task has no blocks to drop")
    done, events = tower_play.drop(
        db, session, runtime, trial, step_index=step_index, block=block, to=to, drag_ms=drag_ms,
        conflict=conflict,
    )
    if done:
        _finish_trial(db, session, runtime, trial)
    _commit_or_conflict(db, catalog, session_id, f"step {step_index} was already applied")
    return {**get_session_view(db, catalog, session_id), "events": events}
