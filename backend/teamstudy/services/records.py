"""A set of sessions with everything recorded about them, loaded once with filters in SQL.

Both the export and the researcher's progress page need the sessions of a study with their trials,
answers, predictions, configurations and exclusion reasons; this is the one place that loads them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.core.loadtest_sessions import LOADTEST_PREFIX
from teamstudy.db.models import ConfigSnapshot, Prediction, Response, StudySession, Trial
from teamstudy.services.exclusions import exclusion_reasons
from teamstudy.study.schema import StudyConfig

__all__ = ["SessionRecords", "load_records"]


@dataclass
class SessionRecords:
    sessions: dict[str, StudySession]
    snapshots: dict[str, ConfigSnapshot]
    trials: list[Trial]
    responses: list[Response]
    predictions: list[Prediction]

    @cached_property
    def configs(self) -> dict[str, StudyConfig]:
        return {h: StudyConfig.from_snapshot(s.config) for h, s in self.snapshots.items()}

    @cached_property
    def reasons(self) -> dict[str, list[str]]:
        """Exclusion reasons per session id (services.exclusions)."""
        return exclusion_reasons(list(self.sessions.values()), self.configs, self.responses,
                                 self.trials, self.predictions)


def load_records(db: Session, *, study_id: str | None = None, simulated: bool | None = None,
                 loadtest: bool = False, session_id: str | None = None) -> SessionRecords:
    """Sessions of one study (or all), real, simulated (or both), in creation order; a load test's
    sessions (core/loadtest_sessions.py) only with ``loadtest``; only session ``session_id`` when
    given (a participant's page)."""
    filters: list[Any] = []
    if session_id is not None:
        filters.append(StudySession.id == session_id)
    if not loadtest:
        filters.append(~StudySession.participant_id.startswith(LOADTEST_PREFIX, autoescape=True))
    if study_id is not None:
        filters.append(StudySession.study_id == study_id)
    if simulated is not None:
        filters.append(StudySession.simulated.is_(simulated))

    def of_sessions(model: Any, *order: Any) -> list[Any]:
        query = select(model).join(StudySession, model.session_id == StudySession.id).where(*filters)
        return list(db.scalars(query.order_by(*order)))

    sessions = {s.id: s for s in db.scalars(
        select(StudySession).where(*filters).order_by(StudySession.created_at, StudySession.id))}
    hashes = {s.config_hash for s in sessions.values()}
    snapshots = {s.hash: s for s in db.scalars(select(ConfigSnapshot).where(ConfigSnapshot.hash.in_(hashes)))} if hashes else {}
    return SessionRecords(
        sessions=sessions,
        snapshots=snapshots,
        trials=of_sessions(Trial, Trial.session_id, Trial.trial_index),
        responses=of_sessions(Response, Response.session_id, Response.page_index, Response.id),
        predictions=of_sessions(Prediction, Prediction.session_id, Prediction.trial_index, Prediction.step_index),
    )
