"""What every route may answer, as its OpenAPI ``responses``: the error body (``detail`` is a
string, and a 409 carries the participant's current ``state``), redirects, HTML pages and the zip.

Three statuses can come from any route: 413 from the body limit and 422 from a control character
in the address (``api/request_limits.py``), and 503 when the database does not grant a lock in
time; every route lists them. A POST from another website's page gets 403 (``api/same_origin.py``).
"""

from __future__ import annotations

from typing import Any

import pydantic_core
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field

__all__ = ["ErrorBody", "FastJSONResponse", "api_errors", "html_page", "page_errors", "redirect", "zip_file"]


class FastJSONResponse(JSONResponse):
    """A reply built as a plain dict, rendered to JSON by pydantic-core (Rust) in one pass.

    A route that returns its dict instead has FastAPI validate it against the return annotation
    first (for a plain ``def`` route, in a second trip through the thread pool); the participant
    routes build their replies themselves and return this. Infinite and NaN numbers become null,
    as in FastAPI's own serialization.
    """

    def render(self, content: Any) -> bytes:
        return pydantic_core.to_json(content, inf_nan_mode="null")


class ErrorBody(BaseModel):
    """The body of every error the JSON API answers."""

    detail: str = Field(description="what is wrong, in words a participant or researcher can act on")
    state: dict[str, Any] | None = Field(
        None, description="409 only: the session as it is now, so that the page can show it")


WHY = {
    400: "the form could not be read",
    401: "the researcher token is missing or wrong",
    403: "not allowed: a field that belongs to the server, a worker who already took part, a "
         "closed researcher side, or a form posted from another website",
    404: "no such study or session",
    410: "the study is full: every cell has its target of included participants; it takes nobody new",
    409: "the request does not fit the session's state (a retried or stale step); the reply holds "
         "the current state",
    413: "the body is larger than the server accepts",
    422: "invalid input: a field is missing, too long, holds a control character, or is not allowed",
    429: "too many failed logins from this address; try again later",
    503: "the database was busy (a lock not granted in time), or the study is paused or its places "
         "are all held by participants under way (Retry-After says when to try); nothing was stored",
}
HTML = {"text/html": {"schema": {"type": "string"}}}


# Any route may answer these: the body limit, a control character in the address, a busy database.
ALWAYS = {413, 422, 503}


def api_errors(*codes: int) -> dict[int | str, dict[str, Any]]:
    """JSON errors with ErrorBody; the ALWAYS ones are included."""
    return {code: {"model": ErrorBody, "description": WHY[code]} for code in sorted({*codes, *ALWAYS})}


def page_errors(*codes: int) -> dict[int | str, dict[str, Any]]:
    """Errors of an HTML route: a page that says what is wrong; the ALWAYS ones are included."""
    return {code: {"description": WHY[code], "content": HTML} for code in sorted({*codes, *ALWAYS})}


def html_page(description: str) -> dict[int | str, dict[str, Any]]:
    return {200: {"description": description, "content": HTML}}


def redirect(description: str) -> dict[int | str, dict[str, Any]]:
    return {303: {"description": description,
                  "headers": {"Location": {"schema": {"type": "string"}, "description": "where to go"}}}}


def zip_file(description: str) -> dict[int | str, dict[str, Any]]:
    return {200: {"description": description,
                  "content": {"application/zip": {"schema": {"type": "string", "format": "binary"}}}}}
