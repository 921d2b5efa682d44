"""Allow-lists for the URLs we post a participant's completion to, or redirect them to.

MTurk tells the page where to post the finished assignment (``turkSubmitTo``), and the Prolific
completion URL comes from the study file. Both end up in a form action or a redirect, so a value
from outside the lists could run script on our origin (``javascript:``) or carry the completion
code off-site; only exact https origins from settings pass.
"""

from __future__ import annotations

from urllib.parse import urlsplit

__all__ = ["allowed_completion_url", "allowed_submit_origin"]


def _origin(url: str) -> str | None:
    """``scheme://host[:port]`` of an absolute https URL without credentials, else None."""
    try:
        parts = urlsplit(url.strip())
        port = parts.port
    except ValueError:
        return None
    if parts.scheme != "https" or not parts.hostname or parts.username or parts.password:
        return None
    if any(ch.isspace() or ord(ch) < 32 for ch in url):
        return None
    host = parts.hostname.lower()
    return f"https://{host}" if port in (None, 443) else f"https://{host}:{port}"


def allowed_submit_origin(turk_submit_to: str, origins: list[str]) -> str | None:
    """The allowed origin ``turkSubmitTo`` names (MTurk sends a bare origin, perhaps with a
    trailing slash), or None if it is anything else: another host, a path, a query, a scheme
    other than https."""
    parts = urlsplit(turk_submit_to.strip())
    if parts.path not in ("", "/") or parts.query or parts.fragment:
        return None
    origin = _origin(turk_submit_to)
    allowed = {o.rstrip("/").lower() for o in origins}
    return origin if origin in allowed else None


def allowed_completion_url(url: str, hosts: list[str]) -> bool:
    """True for an https URL on one of ``hosts`` (exact host names, no subdomains)."""
    origin = _origin(url)
    if origin is None:
        return False
    host = urlsplit(origin).hostname
    return host in {h.lower() for h in hosts}
