"""SQLAlchemy 2.0 models. The schema itself is created by the Alembic migrations."""

from __future__ import annotations

from datetime import datetime, timezone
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

__all__ = ["Base", "ConfigSnapshot", "StudySession", "Trial", "Step", "utcnow"]


def utcnow() -> datetime:
    return datetime.now(timezone.utc)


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
    participant_id: Mapped[str] = mapped_column(String(200))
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
