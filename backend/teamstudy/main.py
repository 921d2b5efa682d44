"""The FastAPI application factory."""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from sqlalchemy.exc import OperationalError
from starlette.exceptions import HTTPException as StarletteHTTPException

from teamstudy.api.access_log import install_access_log_scrubber
from teamstudy.api.login_throttle import LoginThrottle
from teamstudy.api.openapi import install_openapi
from teamstudy.api.request_limits import RequestLimits
from teamstudy.api.responses import api_errors
from teamstudy.api.routes import pages, researcher, sessions
from teamstudy.api.same_origin import SameOriginPosts
from teamstudy.api.security_headers import SecurityHeadersMiddleware
from teamstudy.api.templating import FRONTEND, templates
from teamstudy.core.settings import Settings, get_settings
from teamstudy.services.catalog import StudyCatalog
from teamstudy.services.errors import ServiceError, TurnedAway

__all__ = ["create_app"]


# Starlette's own words for an unknown address or method, and what a participant reads instead.
GENERIC = {"Not Found", "Method Not Allowed"}
PAGE_MESSAGES = {
    404: "There is no page at this address. Please check the link you were given, or open the "
         "study link again.",
    405: "This page cannot be opened that way. Please open the study link again.",
}


def _wants_html(request: Request) -> bool:
    return not request.url.path.startswith("/api/")


def _error(
    request: Request, status: int, message: str, *, headers: dict[str, str] | None = None,
    state: dict[str, Any] | None = None, page_message: str | None = None,
    template: str = "error.html", heading: str = "",
) -> Response:
    """An error as a page that says what is wrong (page routes) or as ``{"detail": ...}``, with
    the session's ``state`` for a 409 (the API)."""
    if _wants_html(request):
        context = {"message": page_message or message, "heading": heading}
        return templates.TemplateResponse(request, template, context, status_code=status, headers=headers)
    body: dict[str, Any] = {"detail": message}
    if state is not None:
        body["state"] = state
    return JSONResponse(body, status_code=status, headers=headers)


def create_app(settings: Settings | None = None, catalog: StudyCatalog | None = None) -> FastAPI:
    """Build the app. Loading the studies raises StudyError for an invalid one: no start."""
    settings = settings or get_settings()
    catalog = catalog or StudyCatalog.from_directory(settings.studies_dir, settings.cache_dir)
    catalog.warm()
    # No /docs or /redoc: they load script from a CDN, which the Content-Security-Policy refuses;
    # the document itself is /openapi.json.
    app = FastAPI(title="teamstudy", version="0.1.0", docs_url=None, redoc_url=None)
    app.state.catalog = catalog
    app.dependency_overrides[get_settings] = lambda: settings
    app.mount("/static", StaticFiles(directory=str(FRONTEND / "static")), name="static")
    app.include_router(sessions.router)
    app.include_router(pages.router)
    app.include_router(researcher.router)
    app.add_middleware(RequestLimits, max_body_bytes=settings.max_body_bytes)
    app.add_middleware(SameOriginPosts)
    install_openapi(app, catalog)

    # Security headers on every response (outermost, so that the limits' refusals carry them too),
    # a lockout on researcher logins, and pseudonyms for the recruitment and session ids in the
    # access log.
    app.add_middleware(
        SecurityHeadersMiddleware, frame_origins=settings.mturk_frame_origins,
        form_origins=[*settings.mturk_submit_origins, *settings.mturk_frame_origins,
                      *(f"https://{host}" for host in settings.prolific_completion_hosts)],
    )
    app.state.login_throttle = LoginThrottle(settings.login_max_failures, settings.login_window_seconds)
    install_access_log_scrubber(settings.pseudonym_key_bytes())
    # Unset, the simulation key is generated now and kept under data/, where a local simulate
    # finds it (core/settings.py).
    settings.simulation_key_value()

    # On the event loop, not in the thread pool: requests waiting there on a database lock must
    # not make the health check (and so the container) look dead.
    @app.get("/healthz", responses=api_errors())
    async def healthz() -> dict[str, object]:
        return {"ok": True, "studies": sorted(catalog.studies)}

    @app.exception_handler(ServiceError)
    def service_error(request: Request, exc: ServiceError) -> Response:
        if isinstance(exc, TurnedAway):
            return _error(request, exc.status_code, exc.message, template="turned_away.html",
                          heading=exc.heading)
        return _error(request, exc.status_code, exc.message, state=exc.state)

    @app.exception_handler(OperationalError)
    def database_busy(request: Request, exc: OperationalError) -> Response:
        """A lock not granted in time (SQLite's busy timeout) or a database gone away: nothing
        was stored, so the participant can simply try again."""
        return _error(request, 503, "The server is busy and could not save this just now. Please "
                      "try again in a moment.", headers={"Retry-After": "5"})

    @app.exception_handler(StarletteHTTPException)
    def http_error(request: Request, exc: StarletteHTTPException) -> Response:
        """A redirect stays a redirect; otherwise an error like every other."""
        headers = dict(exc.headers or {})
        if 300 <= exc.status_code < 400:
            return Response(status_code=exc.status_code, headers=headers)
        page_message = PAGE_MESSAGES.get(exc.status_code, exc.detail) if exc.detail in GENERIC else exc.detail
        return _error(request, exc.status_code, exc.detail, headers=headers, page_message=page_message)

    @app.exception_handler(RequestValidationError)
    def invalid_body(request: Request, exc: RequestValidationError) -> Response:
        problems = "; ".join(
            f"{'.'.join(str(p) for p in e['loc'][1:]) or 'body'}: {e['msg'].removeprefix('Value error, ')}"
            for e in exc.errors()
        )
        return _error(request, 422, problems, page_message=f"Bad request: {problems}")

    return app
