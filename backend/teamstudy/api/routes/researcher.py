"""The researcher side: progress pages and API, and the data download, behind a login.

The token comes from settings (RESEARCHER_TOKEN); without one the researcher side is closed. A
browser logs in with a form and keeps a cookie holding a keyed hash of the token; an API client
sends ``Authorization: Bearer <token>``.
"""

from __future__ import annotations

import hashlib
import hmac
import tempfile
from pathlib import Path
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Form, HTTPException, Request
from fastapi.responses import HTMLResponse, RedirectResponse, Response

from teamstudy.api.deps import CatalogDep, DbDep, SettingsDep
from teamstudy.api.templating import templates
from teamstudy.core.settings import Settings
from teamstudy.services.export import export_zip
from teamstudy.services.progress import study_progress

router = APIRouter(tags=["researcher"])
COOKIE = "ts_researcher"


def _cookie_value(token: str) -> str:
    return hmac.new(token.encode(), b"teamstudy-researcher", hashlib.sha256).hexdigest()


def _authorized(request: Request, settings: Settings) -> bool:
    token = settings.researcher_token
    if not token:
        raise HTTPException(403, "The researcher side is closed: set RESEARCHER_TOKEN to open it.")
    header = request.headers.get("authorization", "")
    if header.startswith("Bearer ") and hmac.compare_digest(header[7:], token):
        return True
    cookie = request.cookies.get(COOKIE, "")
    return hmac.compare_digest(cookie, _cookie_value(token))


def require_api(request: Request, settings: SettingsDep) -> None:
    if not _authorized(request, settings):
        raise HTTPException(401, "log in: send Authorization: Bearer <RESEARCHER_TOKEN>",
                            headers={"WWW-Authenticate": "Bearer"})


def require_page(request: Request, settings: SettingsDep) -> None:
    if not _authorized(request, settings):
        raise HTTPException(303, "log in first", headers={"Location": "/researcher/login"})


ApiAuth = Annotated[None, Depends(require_api)]
PageAuth = Annotated[None, Depends(require_page)]


@router.get("/researcher/login", response_class=HTMLResponse)
def login_form(request: Request, settings: SettingsDep) -> Response:
    if not settings.researcher_token:
        raise HTTPException(403, "The researcher side is closed: set RESEARCHER_TOKEN to open it.")
    return templates.TemplateResponse(request, "researcher_login.html", {"error": ""})


@router.post("/researcher/login")
def login(request: Request, settings: SettingsDep, token: Annotated[str, Form()] = "") -> Response:
    expected = settings.researcher_token
    if not expected:
        raise HTTPException(403, "The researcher side is closed: set RESEARCHER_TOKEN to open it.")
    if not hmac.compare_digest(token, expected):
        return templates.TemplateResponse(request, "researcher_login.html",
                                          {"error": "That token is not right."}, status_code=401)
    response = RedirectResponse("/researcher/", status_code=303)
    response.set_cookie(COOKIE, _cookie_value(expected), httponly=True, samesite="strict", max_age=12 * 3600)
    return response


@router.get("/researcher/", response_class=HTMLResponse)
def dashboard(request: Request, _: PageAuth, db: DbDep, catalog: CatalogDep) -> Response:
    return templates.TemplateResponse(request, "researcher.html", {"studies": study_progress(db, catalog)})


def _zip(db: Any, settings: Settings, study: str | None) -> Response:
    with tempfile.TemporaryDirectory() as tmp:
        data = export_zip(db, Path(tmp) / "export", study_id=study, key=settings.pseudonym_key_bytes())
    db.rollback()
    name = f"teamstudy-{study or 'all'}.zip"
    return Response(data, media_type="application/zip",
                    headers={"Content-Disposition": f'attachment; filename="{name}"'})


@router.get("/researcher/export.zip")
def download(_: PageAuth, db: DbDep, settings: SettingsDep, study: str | None = None) -> Response:
    return _zip(db, settings, study)


@router.get("/api/researcher/studies")
def api_studies(_: ApiAuth, db: DbDep, catalog: CatalogDep, simulated: bool = False) -> list[dict[str, Any]]:
    return study_progress(db, catalog, include_simulated=simulated)


@router.get("/api/researcher/export.zip")
def api_download(_: ApiAuth, db: DbDep, settings: SettingsDep, study: str | None = None) -> Response:
    return _zip(db, settings, study)
