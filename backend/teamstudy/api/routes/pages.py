"""Participant pages: the study link, the start form, and the page the session is on."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request
from fastapi.responses import HTMLResponse, RedirectResponse, Response
from sqlalchemy import select

from teamstudy.api.deps import CatalogDep, DbDep, SettingsDep
from teamstudy.api.templating import templates
from teamstudy.db.models import StudySession, utcnow
from teamstudy.services import sessions
from teamstudy.services.errors import Conflict, InvalidRequest, NotFound, TurnedAway

router = APIRouter(tags=["pages"])

MTURK_PARAMS = ("workerId", "assignmentId", "hitId", "turkSubmitTo")
PROLIFIC_PARAMS = ("PROLIFIC_PID", "STUDY_ID", "SESSION_ID")
ENTRY_PARAMS = ("condition", *MTURK_PARAMS, *PROLIFIC_PARAMS)
PREVIEW = "ASSIGNMENT_ID_NOT_AVAILABLE"


def _cookie(study_id: str) -> str:
    return f"ts_resume_{study_id}"


@router.get("/", response_class=HTMLResponse)
def index(request: Request, catalog: CatalogDep) -> Response:
    return templates.TemplateResponse(request, "index.html", {"studies": catalog.studies.values()})


@router.get("/s/{study_id}", response_class=HTMLResponse)
def landing(request: Request, study_id: str, db: DbDep, catalog: CatalogDep) -> Response:
    study = catalog.studies.get(study_id)
    if study is None:
        raise NotFound(f"There is no study called “{study_id}”. Please check the link you were given.")
    query = request.query_params
    if query.get("assignmentId") == PREVIEW:
        return templates.TemplateResponse(request, "preview.html", {"study": study})
    token = request.cookies.get(_cookie(study_id))
    if token:
        existing = db.scalar(select(StudySession).where(StudySession.resume_token == token))
        resume = existing.id if existing is not None and existing.study_id == study_id else None
        db.rollback()  # end the read transaction now (on SQLite it holds the write lock)
        if resume:
            return RedirectResponse(f"/play/{resume}", status_code=303)
    params = {k: query[k] for k in ENTRY_PARAMS if k in query}
    return templates.TemplateResponse(request, "landing.html", {"study": study, "params": params})


@router.post("/s/{study_id}/start")
async def start(request: Request, study_id: str, db: DbDep, catalog: CatalogDep,
                settings: SettingsDep) -> Response:
    form = await request.form()
    params = {k: str(form[k]) for k in ENTRY_PARAMS if form.get(k)}
    if not settings.allow_condition_override:
        params.pop("condition", None)
    worker = params.get("workerId") or params.get("PROLIFIC_PID")
    platform = "mturk" if "workerId" in params else "prolific" if "PROLIFIC_PID" in params else "link"
    try:
        view = sessions.create_session(
            db, catalog, study_id, condition=params.pop("condition", None), worker_id=worker,
            platform=platform, entry_params=params,
        )
    except TurnedAway as exc:
        return templates.TemplateResponse(request, "turned_away.html", {"message": exc.message},
                                          status_code=403)
    response = RedirectResponse(f"/play/{view['session_id']}", status_code=303)
    response.set_cookie(_cookie(study_id), view["resume_token"], httponly=True, samesite="lax",
                        max_age=7 * 24 * 3600)
    return response


def _mturk_form(session: StudySession) -> dict[str, str] | None:
    params = session.entry_params or {}
    if session.platform != "mturk" or not params.get("turkSubmitTo") or not params.get("assignmentId"):
        return None
    return {"action": params["turkSubmitTo"].rstrip("/") + "/mturk/externalSubmit",
            "assignment_id": params["assignmentId"]}


def _render_page(request: Request, session: StudySession, runtime: Any, error: str = "",
                 status_code: int = 200) -> Response:
    study = runtime.config
    page = session.pages[session.page_index]
    context: dict[str, Any] = {"study": study, "session_id": session.id, "page_index": session.page_index,
                               "error": error, "title": study.title, "instructions": study.instructions}
    kind = page["kind"]
    if kind == "trials":
        name = "play_tower.html" if runtime.is_tower else "play.html"
        context["predict"] = study.predict_robot_goal
    elif kind == "consent":
        name = "consent.html"
    elif kind == "instructions":
        name = "instructions.html"
        context["practice"] = study.trials.practice_trials > 0
    elif kind == "questionnaire":
        name = "questionnaire.html"
        context.update(q=study.questionnaire, position=page["position"] if study.design == "within" else None)
    elif kind == "post_study":
        name = "post_study.html"
        context["ps"] = study.post_study
    elif kind == "demographics":
        name = "demographics.html"
        context["d"] = study.demographics
    else:
        name = "complete.html"
        context.update(code=session.completion_code, mturk=_mturk_form(session),
                       prolific_url=study.recruitment.prolific_completion_url if session.platform == "prolific" else None)
    return templates.TemplateResponse(request, name, context, status_code=status_code)


def _page_of(request: Request, db: Any, catalog: Any, session_id: str, error: str = "",
             status_code: int = 200) -> Response:
    session = db.get(StudySession, session_id)
    if session is None:
        raise NotFound("This session does not exist. Please open the study link again.")
    if session.status == "active":
        session.last_seen_at = utcnow()  # a page load renews the session's hold on its cell
        db.commit()
    try:
        return _render_page(request, session, catalog.runtime_for(db, session.config_hash), error,
                            status_code)
    finally:
        db.rollback()  # end the read transaction before the reply


@router.get("/play/{session_id}", response_class=HTMLResponse)
def play(request: Request, session_id: str, db: DbDep, catalog: CatalogDep) -> Response:
    return _page_of(request, db, catalog, session_id)


@router.post("/play/{session_id}/pages/{page_index}")
async def submit(request: Request, session_id: str, page_index: int, db: DbDep, catalog: CatalogDep) -> Response:
    form = await request.form()
    answers = {k: str(v) for k, v in form.items()}
    try:
        sessions.submit_page(db, catalog, session_id, page_index, answers)
    except Conflict:
        db.rollback()  # a repeated or stale form: show the page the session is really on
    except InvalidRequest as exc:
        db.rollback()
        return _page_of(request, db, catalog, session_id, error=exc.message, status_code=422)
    session = db.get(StudySession, session_id)
    assert session is not None
    runtime = catalog.runtime_for(db, session.config_hash)
    done, platform = session.status == "completed", session.platform
    db.rollback()
    completion_url = runtime.config.recruitment.prolific_completion_url
    if done and platform == "prolific" and completion_url:
        # Only now that the final save is committed does the participant go back to Prolific.
        return RedirectResponse(completion_url, status_code=303)
    return RedirectResponse(f"/play/{session_id}", status_code=303)
