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
from teamstudy.services.errors import NotFound, ServiceError, StudyUnavailable, TurnedAway
from teamstudy.study.level_view import neutral_config

__all__ = ["create_app"]


# Starlette's own words for an unknown address or method, and what a participant reads instead.
GENERIC = {"Not Found", "Method Not Allowed"}
PAGE_MESSAGES = {
    404: "There is no page at this address. Please check the link you were given, or open the "
         "study link again.",
    405: "This page cannot be opened that way. Please open the study link again.",
}
PAGE_HEADINGS = {404: "This page does not exist", 405: "This page cannot be opened that way",
                 503: "The server is busy"}
API_PAGE_MESSAGE = (
    "This address is where the study's pages talk to the server; there is nothing to read here. "
    "Please go back to your study, or open the study link again from the page that gave it to you."
)
RESEARCHER_CLOSED_PAGE = (
    "This part of the site is for researchers, and it is closed on this server. If you are "
    "taking part in a study, nothing is lost: go back to your study below, or open the study "
    "link again from the page that gave it to you. (Researchers: the server opens this part "
    "when its RESEARCHER_TOKEN setting is set.)"
)


def _wants_html(request: Request) -> bool:
    """A page for a browser, JSON for the API: a browser that opens an API address itself (its
    Accept names HTML, which fetch() from our pages never does) gets a page too."""
    if not request.url.path.startswith("/api/"):
        return True
    return "text/html" in request.headers.get("accept", "")


def back_links(request: Request, *, session_known: bool = True) -> list[dict[str, str]]:
    """Where the participant belongs, as links for an error page: their session's page (an
    address under ``/play/<id>/``, unless that session is the one not found), the study of an
    address under ``/s/<study>``, and every study whose resume cookie the browser holds (its link
    resumes their session); the list of studies when none is known."""
    catalog = request.app.state.catalog
    parts = request.url.path.strip("/").split("/")
    links: list[dict[str, str]] = []
    if len(parts) >= 2 and parts[0] == "play" and session_known:
        links.append({"href": f"/play/{parts[1]}", "label": "Go back to your study"})
    if len(parts) >= 2 and parts[0] == "s" and parts[1] in catalog.studies:
        links.append({"href": f"/s/{parts[1]}", "label": f"Go to “{neutral_config(catalog.studies[parts[1]]).title}”"})
    for study_id, study in catalog.studies.items():
        href = f"/s/{study_id}"
        if request.cookies.get(f"ts_resume_{study_id}") and all(link["href"] != href for link in links):
            links.append({"href": href, "label": f"Go back to “{neutral_config(study).title}”"})
    return links or [{"href": "/", "label": "The studies on this server"}]


def _error(
    request: Request, status: int, message: str, *, headers: dict[str, str] | None = None,
    state: dict[str, Any] | None = None, page_message: str | None = None,
    template: str = "error.html", heading: str = "", session_known: bool = True,
) -> Response:
    """An error as a page that says what is wrong and links back to where the participant
    belongs (page routes, and a browser opening an API address), or as ``{"detail": ...}``, with
    the session's ``state`` for a 409 (the API)."""
    if _wants_html(request):
        if request.url.path.startswith("/api/"):  # the API's words are for programs
            page_message = API_PAGE_MESSAGE
        context = {"message": page_message or message, "heading": heading or PAGE_HEADINGS.get(status, ""),
                   "links": back_links(request, session_known=session_known)}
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
    app.state.settings = settings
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
        if isinstance(exc, StudyUnavailable):  # full or paused: a page that explains, not an error
            headers = {"Cache-Control": "no-store"}  # a 410 is cacheable by default; the study may reopen
            if exc.retry_after:
                headers["Retry-After"] = str(exc.retry_after)
            return _error(request, exc.status_code, exc.message, template="study_unavailable.html",
                          heading=exc.heading, headers=headers)
        # A session not found is no place to go back to.
        return _error(request, exc.status_code, exc.message, state=exc.state,
                      session_known=not isinstance(exc, NotFound))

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
        if exc.detail == researcher.CLOSED:
            return _error(request, exc.status_code, exc.detail, headers=headers,
                          page_message=RESEARCHER_CLOSED_PAGE, heading="The researcher pages are closed")
        page_message = PAGE_MESSAGES.get(exc.status_code, exc.detail) if exc.detail in GENERIC else exc.detail
        return _error(request, exc.status_code, exc.detail, headers=headers, page_message=page_message)

    @app.exception_handler(RequestValidationError)
    def invalid_body(request: Request, exc: RequestValidationError) -> Response:
        problems = "; ".join(
            f"{'.'.join(str(p) for p in e['loc'][1:]) or 'body'}: {e['msg'].removeprefix('Value error, ')}"
            for e in exc.errors()
        )
        # Only a damaged address or a hand-made request reaches this on a page route (the forms
        # send what the routes expect): the page says what to do, the API says what is wrong.
        return _error(request, 422, problems, heading="This link is damaged",
                      page_message="This address or form is not one the study sent. Please go back "
                                   "to your study, or open the study link again from the page "
                                   "that gave it to you.")

    return app
