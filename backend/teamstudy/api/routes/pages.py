"""Participant pages: a study's landing page, the start form, the task page."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Form, Request
from fastapi.responses import HTMLResponse, RedirectResponse, Response

from teamstudy.api.deps import CatalogDep, DbDep
from teamstudy.api.templating import templates
from teamstudy.db.models import StudySession
from teamstudy.services import sessions
from teamstudy.services.errors import NotFound

router = APIRouter(tags=["pages"])

ENTRY_PARAMS = ("workerId", "assignmentId", "hitId", "turkSubmitTo", "PROLIFIC_PID", "STUDY_ID", "SESSION_ID")


def _cookie(study_id: str) -> str:
    return f"ts_session_{study_id}"


@router.get("/", response_class=HTMLResponse)
def index(request: Request, catalog: CatalogDep) -> Response:
    return templates.TemplateResponse(request, "index.html", {"studies": catalog.studies.values()})


@router.get("/s/{study_id}", response_class=HTMLResponse)
def landing(request: Request, study_id: str, db: DbDep, catalog: CatalogDep) -> Response:
    study = catalog.studies.get(study_id)
    if study is None:
        raise NotFound(f"There is no study called “{study_id}”. Please check the link you were given.")
    existing = request.cookies.get(_cookie(study_id))
    if existing and db.get(StudySession, existing) is not None:
        return RedirectResponse(f"/play/{existing}", status_code=303)
    condition = request.query_params.get("condition", "")
    params = {k: request.query_params[k] for k in ENTRY_PARAMS if k in request.query_params}
    return templates.TemplateResponse(
        request, "landing.html", {"study": study, "condition": condition, "params": params}
    )


@router.post("/s/{study_id}/start")
def start(
    request: Request,
    study_id: str,
    db: DbDep,
    catalog: CatalogDep,
    condition: Annotated[str, Form()] = "",
    workerId: Annotated[str, Form()] = "",  # noqa: N803 (MTurk's spelling)
    PROLIFIC_PID: Annotated[str, Form()] = "",  # noqa: N803 (Prolific's spelling)
) -> Response:
    participant = workerId or PROLIFIC_PID or None
    view = sessions.create_session(
        db, catalog, study_id, condition=condition or None, participant_id=participant,
        entry_params={k: v for k, v in (("workerId", workerId), ("PROLIFIC_PID", PROLIFIC_PID)) if v},
    )
    response = RedirectResponse(f"/play/{view['session_id']}", status_code=303)
    response.set_cookie(_cookie(study_id), view["session_id"], httponly=True, samesite="lax",
                        max_age=7 * 24 * 3600)
    return response


@router.get("/play/{session_id}", response_class=HTMLResponse)
def play(request: Request, session_id: str, db: DbDep, catalog: CatalogDep) -> Response:
    session = db.get(StudySession, session_id)
    if session is None:
        raise NotFound("This session does not exist. Please open the study link again.")
    runtime = catalog.runtime_for(db, session.config_hash)
    study = runtime.config
    title, instructions = study.title, study.instructions
    page = "play_tower.html" if runtime.is_tower else "play.html"
    return templates.TemplateResponse(
        request, page,
        {"session_id": session_id, "title": title, "instructions": instructions},
    )
