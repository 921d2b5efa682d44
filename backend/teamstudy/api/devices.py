"""Which kind of device a browser is, for studies that declare ``devices: [desktop]``.

A phone is recognised the way the browsers themselves suggest: the ``Sec-CH-UA-Mobile`` client
hint when the browser sends one (Chromium-based browsers do, on every request to a secure or
local origin: ``?1`` on a phone, ``?0`` elsewhere), and otherwise "Mobi" anywhere in the
User-Agent, which MDN recommends and every phone browser includes (Safari and Chrome on iPhone
and Android, Firefox, Samsung Internet). Tablets say neither (an iPad presents itself as a Mac,
an Android tablet leaves out "Mobile"), so they count as computers: their screens are large
enough for the tasks. A browser that hides both can only count as a computer; the check is a
courtesy to the participant, not a barrier.
"""

from __future__ import annotations

from starlette.requests import Request

__all__ = ["device_of", "is_phone"]


def is_phone(request: Request) -> bool:
    hint = request.headers.get("sec-ch-ua-mobile")
    if hint is not None and hint.strip() in ("?0", "?1"):
        return hint.strip() == "?1"
    return "Mobi" in request.headers.get("user-agent", "")


def device_of(request: Request) -> str:
    """``phone`` or ``desktop``, the names a study's ``devices`` uses."""
    return "phone" if is_phone(request) else "desktop"
