"""Who a worker is: a recruitment platform's id within that platform's namespace, and the other
ids each platform gives an entry.

An MTurk worker id and a Prolific id that happen to be the same string are two people (or an
attack), so every place that counts, excludes or pseudonymizes workers keys them by platform.
A plain lab link has no platform prefix, so its ids (and their pseudonyms) read as they always have.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["PLATFORMS", "Platform", "normalized_id", "platform_of_worker_param", "worker_key"]


@dataclass(frozen=True)
class Platform:
    """What the server relies on about one recruitment platform's study links."""

    name: str
    # The link parameter holding the worker's id.
    worker_param: str
    # Every id parameter of an entry, the worker's first.
    id_params: tuple[str, ...]
    # Besides the worker id, the ids that identify the entry that created a session: presented
    # again, they resume it without the cookie (psiTurk's key on MTurk).
    resume_key: tuple[str, ...]
    # The id the platform gives to one worker only: MTurk's assignment, Prolific's session (a
    # Prolific STUDY_ID is shared by every participant of the study).
    per_worker: str
    # The one spelling of its ids: MTurk's are upper case, Prolific's lower-case hex.
    spelling: Callable[[str], str]


PLATFORMS = {
    "mturk": Platform("mturk", "workerId", ("workerId", "assignmentId", "hitId"),
                      ("assignmentId", "hitId"), "assignmentId", str.upper),
    "prolific": Platform("prolific", "PROLIFIC_PID", ("PROLIFIC_PID", "STUDY_ID", "SESSION_ID"),
                         ("STUDY_ID", "SESSION_ID"), "SESSION_ID", str.lower),
}
# Letters, digits, "_" and "-" in one case, so that "avictim1" or "AVICTIM1 " cannot pass for
# another worker than AVICTIM1.
_ID = re.compile(r"[A-Za-z0-9_-]+")


def platform_of_worker_param(name: str) -> str | None:
    """``mturk`` for ``workerId``, ``prolific`` for ``PROLIFIC_PID`` (any case), else None."""
    return next((p.name for p in PLATFORMS.values() if p.worker_param.lower() == name.lower()), None)


def normalized_id(platform: str, value: str) -> str:
    """A platform id in its one spelling; raises ValueError for characters such an id never has.
    A lab link's ids are left as they are."""
    if platform not in PLATFORMS:
        return value
    if not _ID.fullmatch(value):
        raise ValueError("holds characters that such an id never has")
    return PLATFORMS[platform].spelling(value)


def worker_key(platform: str, worker_id: str) -> str:
    """``mturk:A1B2C3`` or ``prolific:5f…``; a lab link's worker id as it is."""
    return worker_id if platform == "link" else f"{platform}:{worker_id}"
