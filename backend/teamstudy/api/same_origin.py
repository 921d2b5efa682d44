"""Refuse a state-changing request that another site's page made the browser send (CSRF).

A page elsewhere can post a form to ``/s/<study>/start`` and so plant its own session's resume
cookie in a participant's browser (the participant then plays in, and the other site reads, that
session), or post a researcher's login or logout. Browsers name the page's origin in ``Origin``
on every POST (and in ``Sec-Fetch-Site``); a POST whose origin is not this site's is refused with
403. Clients that are not browsers (the CLI's simulate, curl) send neither header and pass.
"""

from __future__ import annotations

from urllib.parse import urlsplit

from starlette.types import ASGIApp, Receive, Scope, Send

from teamstudy.api.request_limits import refuse

__all__ = ["SameOriginPosts"]

SAFE_METHODS = {"GET", "HEAD", "OPTIONS"}


def _header(scope: Scope, name: bytes) -> str | None:
    for key, value in scope.get("headers", []):
        if key == name:
            return value.decode("latin-1")
    return None


def _from_elsewhere(scope: Scope) -> bool:
    site = _header(scope, b"sec-fetch-site")
    if site in ("cross-site", "same-site"):
        return True
    origin = _header(scope, b"origin")
    if origin is None:
        return False
    if origin == "null":  # a privacy mode or a sandboxed frame: trust the browser's own label
        return site != "same-origin"
    host = (_header(scope, b"host") or "").lower()
    # Behind the proxy the scheme differs (https outside, http here): compare host and port.
    return urlsplit(origin).netloc.lower() != host


class SameOriginPosts:
    """ASGI middleware: 403 for a POST (or other unsafe method) from another site's page."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and scope["method"] not in SAFE_METHODS and _from_elsewhere(scope):
            await refuse(scope, send, 403, "This form was sent from another website, so it was not "
                                           "accepted. Please open the study link again.")
            return
        await self.app(scope, receive, send)
