"""Assigning a new participant to the least-filled cell that still has room, safely under
concurrent arrivals.

``assignment.per_cell`` is a target of *included* participants. A cell counts its included
completions (completed, and no exclusion rule applied: the verdict stored at completion, see
services/exclusions.py) plus the participants still active within the lease (default 30 minutes,
psiTurk's cutoff), who hold a place until they finish or their lease lapses. A cell whose count
reached ``per_cell`` takes nobody; when no cell has room the study is full (services/availability.py)
and a new arrival is turned away with StudyUnavailable. An excluded completion frees its place, so
the study runs on until every cell has ``per_cell`` included participants.

Real and simulated participants are balanced separately, so that a simulation run never shifts real
assignment; simulated ones (the simulate command, load tests: any client with the simulation key
that marks its sessions simulated) are never turned away and never fill a target.

The count and the insert happen under a per-study lock: ``pg_advisory_xact_lock`` on PostgreSQL; on
SQLite every write transaction begins IMMEDIATE, which serializes them. Two arrivals racing for the
last place are thus counted one after the other: the second sees the first's lease.

Sessions completed before the verdict was stored (``included`` NULL) count as included, as every
completion counted before.
"""

from __future__ import annotations

from datetime import timedelta

import numpy as np
from sqlalchemy import case, func, or_, select, text
from sqlalchemy.orm import Session

from teamstudy.db.models import StudySession
from teamstudy.core.clock import utcnow
from teamstudy.services.errors import StudyUnavailable
from teamstudy.study.assignment import Cell, design_cells, least_filled
from teamstudy.study.level_view import neutral_config
from teamstudy.study.schema import StudyConfig

__all__ = ["assign_cell", "cell_counts", "lock_study", "places_taken"]


def lock_study(db: Session, study_id: str) -> None:
    """Serialize assignments to ``study_id`` until the transaction ends (PostgreSQL's advisory
    lock; SQLite's write transactions are serialized already)."""
    if db.get_bind().dialect.name == "postgresql":
        db.execute(text("SELECT pg_advisory_xact_lock(hashtext(:key))"), {"key": f"assign:{study_id}"})


def places_taken(db: Session, study: StudyConfig, *, simulated: bool) -> tuple[dict[str, int], dict[str, int]]:
    """Per cell: the included completions, and the active sessions within their lease.

    Returns
    -------
    tuple[dict[str, int], dict[str, int]]
        ``(included, leased)``, each keyed by stored cell key (cells with none are absent).
    """
    cutoff = utcnow() - timedelta(minutes=study.assignment.lease_minutes)
    included = StudySession.status == "completed"
    included = included & or_(StudySession.included.is_(None), StudySession.included.is_(True))
    leased = (StudySession.status == "active") & (StudySession.last_seen_at >= cutoff)
    rows = db.execute(
        select(StudySession.cell, func.sum(case((included, 1), else_=0)), func.sum(case((leased, 1), else_=0)))
        .where(StudySession.study_id == study.id, StudySession.simulated == simulated,
               or_(included, leased))
        .group_by(StudySession.cell)
    ).all()
    done = {cell: int(n) for cell, n, _ in rows if n}
    held = {cell: int(n) for cell, _, n in rows if n}
    return done, held


def cell_counts(db: Session, study: StudyConfig, *, simulated: bool) -> dict[str, int]:
    """Places taken per cell: included completions plus active sessions within the lease."""
    done, held = places_taken(db, study, simulated=simulated)
    return {cell: done.get(cell, 0) + held.get(cell, 0) for cell in {*done, *held}}


def assign_cell(db: Session, study: StudyConfig, rng: np.random.Generator, *, simulated: bool,
                order: tuple[str, ...] | None = None) -> Cell:
    """Lock, count, choose the least-filled cell of the whole design (levels of the
    between_factor included) among those with room; the caller inserts the session in the same
    transaction.

    Parameters
    ----------
    order
        Only the cells with this condition order (a pilot's chosen condition), so that the level
        is still balanced; the pilot's choice is not refused for a full cell.
    simulated
        Simulated sessions are balanced among themselves and never refused.

    Raises
    ------
    StudyUnavailable
        A real participant and no cell with room: ``full`` when the included completions alone
        reach every target, ``held`` when places are still held by participants under way.
    """
    lock_study(db, study.id)
    options = [c for c in design_cells(study) if order is None or c.order == order]
    counts = cell_counts(db, study, simulated=simulated)
    if not simulated and order is None:
        target = study.assignment.per_cell
        room = [c for c in options if counts.get(c.key, 0) < target]
        if not room:
            done, _ = places_taken(db, study, simulated=False)
            full = all(done.get(c.key, 0) >= target for c in options)
            title = neutral_config(study).title  # shown before a level is assigned
            raise StudyUnavailable.full(title) if full else StudyUnavailable.held(title)
        options = room
    return least_filled(counts, options, rng, key=lambda c: c.key)
