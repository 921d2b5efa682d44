"""Whether a study takes new participants: open, paused by the researcher, or full.

Paused is stored (``study_states``), set from the dashboard; full is computed from the sessions
each time (services/assignment.py), so that it follows the stored exclusion verdicts and the
leases. Neither ever stops a participant already under way, nor a simulated session.
"""

from __future__ import annotations

from dataclasses import dataclass

from sqlalchemy.orm import Session

from teamstudy.core.clock import utcnow
from teamstudy.db.models import StudyState
from teamstudy.services.assignment import places_taken
from teamstudy.services.errors import StudyUnavailable
from teamstudy.study.assignment import design_cells
from teamstudy.study.level_view import neutral_config
from teamstudy.study.schema import StudyConfig

__all__ = ["STATES", "Availability", "availability", "is_paused", "refuse_if_paused", "set_paused"]

#: What a study's state can be, as the dashboard shows it.
STATES = ("open", "paused", "full", "held")


@dataclass(frozen=True)
class Availability:
    """A study's state now: ``open``, ``paused``, ``full`` (every target met by included
    participants) or ``held`` (the places left are held by participants under way)."""

    state: str
    paused: bool

    @property
    def takes_participants(self) -> bool:
        return self.state == "open"

    def refusal(self, study: StudyConfig) -> StudyUnavailable:
        """The error a new arrival gets (only when not ``open``): the title as shown before a
        level is assigned (level_view.neutral_config)."""
        return {"paused": StudyUnavailable.paused, "full": StudyUnavailable.full,
                "held": StudyUnavailable.held}[self.state](neutral_config(study).title)


def is_paused(db: Session, study_id: str) -> bool:
    """True when the researcher paused the study (no row: open)."""
    row = db.get(StudyState, study_id)
    return row is not None and row.paused


def set_paused(db: Session, study_id: str, paused: bool) -> None:
    """Pause or reopen a study, and commit. Idempotent."""
    row = db.get(StudyState, study_id, with_for_update=True)
    if row is None:
        db.add(StudyState(study_id=study_id, paused=paused, changed_at=utcnow()))
    elif row.paused != paused:
        row.paused, row.changed_at = paused, utcnow()
    db.commit()


def availability(db: Session, study: StudyConfig) -> Availability:
    """The study's state for a real participant arriving now (read only, no lock: the
    assignment checks again under its lock). A pause wins over full."""
    paused = is_paused(db, study.id)
    if paused:
        return Availability("paused", True)
    done, held = places_taken(db, study, simulated=False)
    target = study.assignment.per_cell
    cells = [c.key for c in design_cells(study)]
    if all(done.get(c, 0) >= target for c in cells):
        return Availability("full", False)
    if all(done.get(c, 0) + held.get(c, 0) >= target for c in cells):
        return Availability("held", False)
    return Availability("open", False)


def refuse_if_paused(db: Session, study: StudyConfig) -> None:
    """Raise StudyUnavailable for a new real participant of a paused study."""
    if is_paused(db, study.id):
        raise StudyUnavailable.paused(neutral_config(study).title)
