"""Who a worker is: a recruitment platform's id within that platform's namespace.

An MTurk worker id and a Prolific id that happen to be the same string are two people (or an
attack), so every place that counts, excludes or pseudonymizes workers keys them by platform.
A plain lab link has no platform prefix, so its ids (and their pseudonyms) read as they always have.
"""

from __future__ import annotations

import re

__all__ = ["PLATFORM_OF_PARAM", "PLATFORM_PARAMS", "normalized_id", "worker_key"]

# The link parameter that carries each platform's worker id, and every id parameter of each.
PLATFORM_OF_PARAM = {"workerId": "mturk", "PROLIFIC_PID": "prolific"}
PLATFORM_PARAMS = {"mturk": ("workerId", "assignmentId", "hitId"),
                   "prolific": ("PROLIFIC_PID", "STUDY_ID", "SESSION_ID")}
# MTurk ids are upper-case letters and digits (A1B2C3D4E5F6G7), Prolific's lower-case hex; both
# are held to letters, digits, "_" and "-", in one case, so that "avictim1" or "AVICTIM1 " cannot
# pass for another worker than AVICTIM1.
_ID = re.compile(r"[A-Za-z0-9_-]+")
_CASE = {"mturk": str.upper, "prolific": str.lower}


def normalized_id(platform: str, value: str) -> str:
    """A platform id in its one spelling; raises ValueError for characters such an id never has.
    A lab link's ids are left as they are."""
    if platform not in _CASE:
        return value
    if not _ID.fullmatch(value):
        raise ValueError("holds characters that such an id never has")
    return _CASE[platform](value)


def worker_key(platform: str, worker_id: str) -> str:
    """``mturk:A1B2C3`` or ``prolific:5f…``; a lab link's worker id as it is."""
    return worker_id if platform == "link" else f"{platform}:{worker_id}"
