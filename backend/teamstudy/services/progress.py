"""Live progress of each study for the researcher: cells, active sessions, exclusions."""

from __future__ import annotations

from datetime import timedelta
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from teamstudy.db.models import ConfigSnapshot, Prediction, Response, StudySession, Trial, utcnow
from teamstudy.services.catalog import StudyCatalog
from teamstudy.services.exclusions import exclusion_reasons
from teamstudy.study.assignment import cell_key, cells
from teamstudy.study.schema import StudyConfig

__all__ = ["study_progress"]


def study_progress(db: Session, catalog: StudyCatalog, *, include_simulated: bool = False) -> list[dict[str, Any]]:
    out = []
    for study in catalog.studies.values():
        query = select(StudySession).where(StudySession.study_id == study.id)
        if not include_simulated:
            query = query.where(StudySession.simulated.is_(False))
        sessions = list(db.scalars(query.order_by(StudySession.created_at)))
        ids = {s.id for s in sessions}
        cutoff = utcnow() - timedelta(minutes=study.assignment.lease_minutes)
        configs = {h: StudyConfig.model_validate(db.get(ConfigSnapshot, h).config)  # type: ignore[union-attr]
                   for h in {s.config_hash for s in sessions}}
        reasons = exclusion_reasons(
            sessions, configs,
            [r for r in db.scalars(select(Response)) if r.session_id in ids],
            [t for t in db.scalars(select(Trial)) if t.session_id in ids],
            [p for p in db.scalars(select(Prediction)) if p.session_id in ids],
        ) if sessions else {}

        def seen(s: StudySession) -> bool:
            last = s.last_seen_at if s.last_seen_at.tzinfo else s.last_seen_at.replace(tzinfo=cutoff.tzinfo)
            return last >= cutoff

        rows = []
        for cell in cells(study):
            key = cell_key(cell)
            mine = [s for s in sessions if s.cell == key]
            completed = [s for s in mine if s.status == "completed"]
            rows.append({
                "cell": key,
                "completed": len(completed),
                "active": sum(1 for s in mine if s.status == "active" and seen(s)),
                "included": sum(1 for s in completed if not reasons.get(s.id)),
                "target": study.assignment.per_cell,
            })
        active = [
            {"session_id": s.id, "cell": s.cell, "page": s.pages[s.page_index]["kind"],
             "trial": s.current_trial, "last_seen_at": s.last_seen_at.isoformat()}
            for s in sessions if s.status == "active" and seen(s)
        ]
        excluded: dict[str, int] = {}
        for r in reasons.values():
            for reason in r:
                excluded[reason] = excluded.get(reason, 0) + 1
        out.append({"id": study.id, "title": study.title, "design": study.design, "sessions": len(sessions),
                    "cells": rows, "active": active, "exclusions": excluded})
    db.rollback()
    return out
