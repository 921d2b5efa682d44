"""Security headers on every response: a strict Content-Security-Policy, no sniffing, no referrers
to other sites, and no caching of the researcher side.

Participant pages are shown inside an iframe on MTurk (production workers see HITs on
``worker.mturk.com``, sandbox workers on ``workersandbox.mturk.com``: ``settings.mturk_frame_origins``),
their completion form posts to MTurk's ``externalSubmit`` (``settings.mturk_submit_origins``), which
then redirects to the worker site, and the last form of a Prolific session is answered by a redirect
to the Prolific completion URL. Chromium checks ``form-action`` on redirects too, so it names all
of these; ``frame-ancestors`` names the framing sites. The pages carry no ``X-Frame-Options`` (it cannot name other
origins, and a browser that honoured ``SAMEORIGIN`` over the CSP would blank the HIT). The
researcher pages, API and exports may be framed by no one and are never stored by a cache.

``Referrer-Policy: same-origin``: a study link holds ``workerId``, ``assignmentId`` and the like in
its query, and a session page holds the session id in its path; no other site (MTurk included)
gets either in a ``Referer``. ``no-referrer`` would hide nothing more from other sites, but it makes
the browser send ``Origin: null`` on our own form posts, which would defeat an Origin check.

The templates hold no inline script, ``style`` element or ``style=`` attribute (a test checks), so
the policy needs neither ``'unsafe-inline'`` nor nonces; the page modules set ``element.style``
through the CSSOM, which the policy allows.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from starlette.types import ASGIApp, Message, Receive, Scope, Send

__all__ = ["SecurityHeadersMiddleware", "content_security_policy", "is_researcher_path"]

_ORIGIN = re.compile(r"https?://[A-Za-z0-9.-]+(:[0-9]{1,5})?")


def content_security_policy(*, frame_ancestors: Sequence[str], form_action: Sequence[str]) -> str:
    """The policy: our own scripts, styles and connections only, ``data:`` images (the favicon)."""
    return "; ".join([
        "default-src 'self'", "script-src 'self'", "style-src 'self'", "img-src 'self' data:",
        "connect-src 'self'", "object-src 'none'", "base-uri 'none'",
        "frame-ancestors " + " ".join(frame_ancestors), "form-action " + " ".join(form_action),
    ])


def is_researcher_path(path: str) -> bool:
    """The researcher pages, API and exports: no framing, no caching."""
    return any(path == p or path.startswith(p + "/") for p in ("/researcher", "/api/researcher"))


class SecurityHeadersMiddleware:
    """ASGI middleware that sets the security headers on every HTTP response.

    Parameters
    ----------
    app : ASGI app
        The app to wrap.
    frame_origins : sequence of str
        Origins that may frame participant pages, e.g. ``https://worker.mturk.com``.
    form_origins : sequence of str
        Origins participant forms may post or be redirected to (MTurk, Prolific).

    Raises
    ------
    ValueError
        If an origin is not ``scheme://host[:port]`` (anything else could inject a directive).
    """

    def __init__(self, app: ASGIApp, *, frame_origins: Sequence[str], form_origins: Sequence[str]) -> None:
        bad = [o for o in (*frame_origins, *form_origins) if not _ORIGIN.fullmatch(o)]
        if bad:
            raise ValueError(f"the MTurk and Prolific settings must be origins (https://host[:port]), not {bad}")
        self.app = app
        common = [(b"x-content-type-options", b"nosniff"), (b"referrer-policy", b"same-origin")]
        participant = content_security_policy(frame_ancestors=["'self'", *dict.fromkeys(frame_origins)],
                                              form_action=["'self'", *dict.fromkeys(form_origins)])
        researcher = content_security_policy(frame_ancestors=["'none'"], form_action=["'self'"])
        self._participant = [*common, (b"content-security-policy", participant.encode())]
        self._researcher = [*common, (b"content-security-policy", researcher.encode()),
                            (b"x-frame-options", b"DENY"), (b"cache-control", b"no-store")]

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        path = scope["path"]
        if is_researcher_path(path):
            extra = self._researcher
        elif path.startswith(("/api/", "/play/")):
            # A session's pages and state (its completion code, too) are never kept by a cache.
            extra = [*self._participant, (b"cache-control", b"no-store")]
        else:
            extra = self._participant
        names = {name for name, _ in extra}

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                kept = [(n, v) for n, v in message.get("headers", []) if n.lower() not in names]
                message = {**message, "headers": kept + extra}
            await send(message)

        await self.app(scope, receive, send_with_headers)
