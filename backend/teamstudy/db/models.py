"""SQLAlchemy 2.0 models. The schema itself is created by the Alembic migrations."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from sqlalchemy import (
    JSON,
    BigInteger,
    Boolean,
    DateTime,
    Float,
    ForeignKey,
    Integer,
    String,
    UniqueConstraint,
)
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column

from teamstudy.core.clock import utcnow

__all__ = [
    "Base", "ConfigSnapshot", "EntryLog", "Payment", "Prediction", "QuizAttempt", "Response", "Step",
    "StudySession", "StudyState", "Trial"]


class Base(DeclarativeBase):
    type_annotation_map = {dict[str, Any]: JSON, list[Any]: JSON}


class ConfigSnapshot(Base):
    """A resolved study configuration, named by its content hash, as a session started with it."""

    __tablename__ = "config_snapshots"

    hash: Mapped[str] = mapped_column(String(64), primary_key=True)
    study_id: Mapped[str] = mapped_column(String(100), index=True)
    config: Mapped[dict[str, Any]]
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class StudySession(Base):
    """One participant's run through a study."""

    __tablename__ = "sessions"

    id: Mapped[str] = mapped_column(String(36), primary_key=True)
    study_id: Mapped[str] = mapped_column(String(100), index=True)
    study_group: Mapped[str] = mapped_column(String(100), index=True)
    participant_id: Mapped[str] = mapped_column(String(200))
    # The recruitment platform's worker id (MTurk workerId, Prolific PROLIFIC_PID), if any.
    worker_id: Mapped[str | None] = mapped_column(String(200), nullable=True, index=True)
    platform: Mapped[str] = mapped_column(String(20), default="link")
    resume_token: Mapped[str] = mapped_column(String(64), unique=True)
    cell: Mapped[str] = mapped_column(String(300), index=True)
    pages: Mapped[list[Any]]
    page_index: Mapped[int] = mapped_column(Integer, default=0)
    last_seen_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    config_hash: Mapped[str] = mapped_column(ForeignKey("config_snapshots.hash"))
    simulated: Mapped[bool] = mapped_column(Boolean, default=False)
    condition_order: Mapped[list[Any]]
    seed: Mapped[int] = mapped_column(BigInteger)
    current_trial: Mapped[int] = mapped_column(Integer, default=0)
    status: Mapped[str] = mapped_column(String(20), default="active")
    completion_code: Mapped[str] = mapped_column(String(32))
    entry_params: Mapped[dict[str, Any]]
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    finished_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    # The exclusion rules' verdict, stored when the session completes (services/exclusions.py,
    # record_exclusions): assignment counts included completions against ``per_cell``. NULL while
    # the session runs, and for sessions completed before the column existed.
    exclusion_reasons: Mapped[list[Any] | None] = mapped_column(JSON, nullable=True)
    included: Mapped[bool | None] = mapped_column(Boolean, nullable=True)


class Trial(Base):
    """One trial of a session: the task state between requests and, when over, its measures."""

    __tablename__ = "trials"
    __table_args__ = (UniqueConstraint("session_id", "trial_index"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    session_id: Mapped[str] = mapped_column(ForeignKey("sessions.id"), index=True)
    trial_index: Mapped[int] = mapped_column(Integer)
    condition: Mapped[str] = mapped_column(String(100))
    goal: Mapped[str] = mapped_column(String(100))
    practice: Mapped[bool] = mapped_column(Boolean, default=False)
    status: Mapped[str] = mapped_column(String(20), default="pending")
    task_state: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    belief: Mapped[list[Any] | None] = mapped_column(JSON, nullable=True)
    next_step: Mapped[int] = mapped_column(Integer, default=0)
    started_ms: Mapped[int | None] = mapped_column(BigInteger, nullable=True)
    started_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    ended_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True), nullable=True)
    reward: Mapped[float | None] = mapped_column(Float, nullable=True)
    path_length: Mapped[int | None] = mapped_column(Integer, nullable=True)
    human_moves: Mapped[int | None] = mapped_column(Integer, nullable=True)
    robot_moves: Mapped[int | None] = mapped_column(Integer, nullable=True)
    counter_moves: Mapped[int | None] = mapped_column(Integer, nullable=True)
    task_time_ms: Mapped[int | None] = mapped_column(BigInteger, nullable=True)
    exhaustion: Mapped[float | None] = mapped_column(Float, nullable=True)
    restarts: Mapped[int | None] = mapped_column(Integer, nullable=True)
    # A task's own measures beyond the columns above (tasks/play.py, PlayAdapter.measures).
    measures: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)


class Step(Base):
    """One move by one actor; robot rows carry the decision's explanation.

    In turn-based tasks each step has one actor; in simultaneous ones (the tower) a time step is two
    rows with the same step_index, human first, then robot.
    """

    __tablename__ = "steps"
    __table_args__ = (UniqueConstraint("session_id", "trial_index", "step_index", "actor"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    session_id: Mapped[str] = mapped_column(ForeignKey("sessions.id"), index=True)
    trial_index: Mapped[int] = mapped_column(Integer)
    step_index: Mapped[int] = mapped_column(Integer)
    actor: Mapped[str] = mapped_column(String(10))
    state_before: Mapped[dict[str, Any]]
    action: Mapped[str] = mapped_column(String(50))
    state_after: Mapped[dict[str, Any]]
    reward: Mapped[float] = mapped_column(Float)
    t_ms: Mapped[int] = mapped_column(BigInteger)
    decision: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    details: Mapped[dict[str, Any] | None] = mapped_column(JSON, nullable=True)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class Response(Base):
    """One answer on a questionnaire, post-test, post-study or demographics page (a post-test
    page's section is the one the session's page plan names at ``page_index``)."""

    __tablename__ = "responses"
    __table_args__ = (UniqueConstraint("session_id", "page_index", "item_id"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    session_id: Mapped[str] = mapped_column(ForeignKey("sessions.id"), index=True)
    page_index: Mapped[int] = mapped_column(Integer)
    page: Mapped[str] = mapped_column(String(50))
    condition: Mapped[str | None] = mapped_column(String(100), nullable=True)
    item_id: Mapped[str] = mapped_column(String(100))
    value: Mapped[int | None] = mapped_column(Integer, nullable=True)
    text: Mapped[str | None] = mapped_column(String(5000), nullable=True)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class Prediction(Base):
    """Nav 2: after a robot move, the participant's guess of the robot's goal and confidence."""

    __tablename__ = "predictions"
    __table_args__ = (UniqueConstraint("session_id", "trial_index", "step_index"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    session_id: Mapped[str] = mapped_column(ForeignKey("sessions.id"), index=True)
    trial_index: Mapped[int] = mapped_column(Integer)
    step_index: Mapped[int] = mapped_column(Integer)
    robot_move: Mapped[int] = mapped_column(Integer)
    goal: Mapped[str] = mapped_column(String(100))
    confidence: Mapped[int] = mapped_column(Integer)
    correct: Mapped[bool] = mapped_column(Boolean)
    t_ms: Mapped[int] = mapped_column(BigInteger)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class EntryLog(Base):
    """An entry turned away (a worker id that already finished), or another notable entry."""

    __tablename__ = "entry_log"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    study_id: Mapped[str] = mapped_column(String(100), index=True)
    worker_id: Mapped[str | None] = mapped_column(String(200), nullable=True)
    outcome: Mapped[str] = mapped_column(String(50))
    session_id: Mapped[str | None] = mapped_column(String(36), nullable=True)
    params: Mapped[dict[str, Any]]
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class Payment(Base):
    """One action on a recruitment platform: an approval, a rejection or a bonus.

    Written before the platform is called (``status`` ``pending``) and updated after it answers,
    so that a run stopped half-way is seen by the next: ``token`` (unique) names the action once
    per participant, and a bonus whose row exists is never sent a second time
    (recruitment/payments.py).
    """

    __tablename__ = "payments"

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    token: Mapped[str] = mapped_column(String(64), unique=True)
    study_id: Mapped[str] = mapped_column(String(100), index=True)
    session_id: Mapped[str | None] = mapped_column(String(36), nullable=True, index=True)
    platform: Mapped[str] = mapped_column(String(20))
    sandbox: Mapped[bool] = mapped_column(Boolean, default=False)
    action: Mapped[str] = mapped_column(String(20))
    worker_id: Mapped[str] = mapped_column(String(200))
    assignment_id: Mapped[str] = mapped_column(String(200))
    amount: Mapped[str | None] = mapped_column(String(20), nullable=True)
    reason: Mapped[str] = mapped_column(String(1100), default="")
    status: Mapped[str] = mapped_column(String(20), default="pending")
    external_id: Mapped[str | None] = mapped_column(String(100), nullable=True)
    message: Mapped[str | None] = mapped_column(String(1000), nullable=True)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class StudyState(Base):
    """Whether the researcher paused a study (no new participants; those under way go on).

    A study without a row is open. Full is not stored: it is computed from the sessions
    (services/availability.py), so a lapsed lease or an excluded completion reopens a place.
    """

    __tablename__ = "study_states"

    study_id: Mapped[str] = mapped_column(String(100), primary_key=True)
    paused: Mapped[bool] = mapped_column(Boolean, default=False)
    changed_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class QuizAttempt(Base):
    """One submitted attempt at a study's comprehension quiz (study/schema.py, Quiz): the answers
    as stored (a choice's value, a multiple choice's values joined by commas, a number), the ids
    of the questions answered wrong, and whether it passed (no wrong answer)."""

    __tablename__ = "quiz_attempts"
    __table_args__ = (UniqueConstraint("session_id", "attempt"),)

    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    session_id: Mapped[str] = mapped_column(ForeignKey("sessions.id"), index=True)
    attempt: Mapped[int] = mapped_column(Integer)  # 1, 2, ...
    answers: Mapped[dict[str, Any]]
    wrong: Mapped[list[Any]]
    passed: Mapped[bool] = mapped_column(Boolean)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
