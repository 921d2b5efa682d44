"""Allow-lists for the URLs we post a participant's completion to, or redirect them to.

MTurk tells the page where to post the finished assignment (``turkSubmitTo``), and the Prolific
completion URL comes from the study file. Both end up in a form action or a redirect, so a value
from outside the lists could run script on our origin (``javascript:``) or carry the completion
code off-site; only exact https origins from settings pass.
"""

from __future__ import annotations

import ipaddress
from urllib.parse import urlsplit

__all__ = ["allowed_completion_url", "allowed_submit_origin", "completion_url_problem", "is_loopback"]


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


def completion_url_problem(url: str, hosts: list[str] | tuple[str, ...]) -> str | None:
    """What is wrong with a Prolific completion URL, or None for an https URL on one of ``hosts``
    (exact host names, no subdomains, no user name, no port but 443)."""
    named = " or ".join(hosts)
    if any(c.isspace() or ord(c) < 32 for c in url):
        return f"must be an https:// link on {named} without spaces or control characters"
    try:
        parts = urlsplit(url)
        port = parts.port
    except ValueError as exc:
        return f"must be an https:// link on {named} ({exc})"
    if parts.scheme != "https":
        return f"must be an https:// link on {named} (got {parts.scheme or 'no'} scheme)"
    if parts.username is not None or parts.password is not None or port not in (None, 443):
        return f"must be a plain https:// link on {named}, without user name or port"
    if parts.hostname not in {h.lower() for h in hosts}:
        return f"must be an https:// link on {named} (got host {parts.hostname!r})"
    return None


def allowed_completion_url(url: str, hosts: list[str]) -> bool:
    """True for a completion URL the server may redirect to (see completion_url_problem)."""
    return completion_url_problem(url, hosts) is None


def is_loopback(url: str) -> bool:
    """Whether the URL names this machine (localhost, 127.0.0.0/8 or ::1)."""
    host = urlsplit(url).hostname or ""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False
